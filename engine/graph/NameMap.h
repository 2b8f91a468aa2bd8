// NameMap: a flat, open-addressing map from names to indices, for the compiler's one-time name
// resolution. One allocation for the whole table (no node per entry, unlike std::unordered_map),
// FNV-1a hashing, linear probing. The names are views: the strings must outlive the map.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace shroud::graph {

class NameMap {
  public:
    static constexpr uint32_t kMissing = UINT32_MAX;

    // Sizes the table for `count` names (load factor at most 1/2).
    void reserve(size_t count) {
        size_t cap = 16;
        while (cap < count * 2) cap <<= 1;
        slots_.assign(cap, Slot{});
        mask_ = cap - 1;
        size_ = 0;
    }

    // Inserts `name` -> `value`; returns false (and keeps the old value) when the name is present.
    bool insert(std::string_view name, uint32_t value) {
        if ((size_ + 1) * 2 > slots_.size()) grow();
        for (size_t i = hash(name) & mask_;; i = (i + 1) & mask_) {
            Slot& s = slots_[i];
            if (s.value == kMissing) {
                s = {name, value};
                ++size_;
                return true;
            }
            if (s.name == name) return false;
        }
    }

    uint32_t find(std::string_view name) const {
        if (slots_.empty()) return kMissing;
        for (size_t i = hash(name) & mask_;; i = (i + 1) & mask_) {
            const Slot& s = slots_[i];
            if (s.value == kMissing) return kMissing;
            if (s.name == name) return s.value;
        }
    }

  private:
    struct Slot {
        std::string_view name;
        uint32_t value = kMissing;
    };

    static size_t hash(std::string_view s) {
        uint64_t h = 0xcbf29ce484222325ull;
        for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
        return static_cast<size_t>(h ^ (h >> 29));
    }

    void grow() {
        std::vector<Slot> old = std::move(slots_);
        reserve(old.empty() ? 8 : old.size());
        for (const Slot& s : old)
            if (s.value != kMissing) insert(s.name, s.value);
    }

    std::vector<Slot> slots_;
    size_t mask_ = 0;
    size_t size_ = 0;
};

} // namespace shroud::graph
