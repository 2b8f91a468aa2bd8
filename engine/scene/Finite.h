// Checks that numbers from a file or a computation are finite (no NaN or infinity) before they are used.
#pragma once

#include <glm/matrix.hpp>

#include <cmath>
#include <vector>

namespace shroud::scene {

// True when every element of the glm matrix `m` (any size and scalar type) is finite.
template <glm::length_t C, glm::length_t R, class T, glm::qualifier Q>
bool all_finite(const glm::mat<C, R, T, Q>& m) {
    for (glm::length_t c = 0; c < C; ++c) {
        for (glm::length_t r = 0; r < R; ++r) {
            if (!std::isfinite(m[c][r])) {
                return false;
            }
        }
    }
    return true;
}

// True when every component of the glm vector `v` is finite.
template <glm::length_t L, class T, glm::qualifier Q>
bool all_finite(const glm::vec<L, T, Q>& v) {
    for (glm::length_t i = 0; i < L; ++i) {
        if (!std::isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

// True when every value is finite (true for none).
inline bool all_finite(const std::vector<double>& values) {
    for (double v : values) {
        if (!std::isfinite(v)) {
            return false;
        }
    }
    return true;
}

} // namespace shroud::scene
