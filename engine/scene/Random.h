// splitmix64 (Steele, Lea and Flood 2014): small, fast, and the same on every platform (std's
// distributions are not), for sample kernels, procedural placement and the reference tracer's rays.
#pragma once

#include <cstdint>

namespace shroud {

// The splitmix64 finalizer: a well-mixed 64-bit hash of z.
inline uint64_t mix64(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

struct Random {
    uint64_t state;
    uint64_t next() { return mix64(state += 0x9e3779b97f4a7c15ull); }
    float uniform() { return static_cast<float>(next() >> 40) / static_cast<float>(1ull << 24); } // [0, 1)
    double uniform_double() { return static_cast<double>(next() >> 11) / static_cast<double>(1ull << 53); }
    float signed_unit() { return uniform() * 2.0f - 1.0f; }           // [-1, 1)
    float range(float a, float b) { return a + (b - a) * uniform(); } // [a, b)
};

} // namespace shroud
