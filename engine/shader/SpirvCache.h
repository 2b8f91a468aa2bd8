#pragma once
// On-disk SPIR-V cache used by compile_file(): one file per 64-bit content key, "<key as 16 hex
// digits>.spv" in the cache directory. The file holds a small header (magic, format version, key, word
// count, a second 32-bit hash of the same sources and compiler from another basis, FNV-1a of the
// words) followed by the SPIR-V words. Files are written to a temporary name and renamed into place, so
// readers never see a partial file; any file that fails validation (wrong size, magic, version, key,
// second hash or checksum) is treated as a miss and overwritten by store(). compile_file() also checks
// that what comes back is an entry point `main` of the stage it asked for.

#include <cstdint>
#include <filesystem>
#include <utility>
#include <vector>

namespace shroud::shader {

inline constexpr uint32_t kSpirvCacheFormatVersion = 2; // 2: the second hash

class SpirvCache {
  public:
    // An empty directory disables the cache (load() misses, store() does nothing).
    explicit SpirvCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

    bool enabled() const { return !dir_.empty(); }
    std::filesystem::path path_for(uint64_t key) const;

    // True and fills `spirv` when a valid entry for `key` whose second hash is `check` exists.
    bool load(uint64_t key, uint32_t check, std::vector<uint32_t>& spirv) const;
    // Best effort: returns false (and leaves no temporary file) when the entry cannot be written.
    bool store(uint64_t key, uint32_t check, const std::vector<uint32_t>& spirv) const;

  private:
    std::filesystem::path dir_;
};

// True when `words` (a SPIR-V module) declares an entry point "main" of the execution model
// `execution_model` (SPIR-V's numbering: Vertex 0 ... GLCompute 5, Stage's order). Reads only inside
// `words`, whatever they hold.
bool spirv_has_entry_point(const std::vector<uint32_t>& words, uint32_t execution_model);

} // namespace shroud::shader
