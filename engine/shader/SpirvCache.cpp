#include "engine/shader/SpirvCache.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "engine/platform/File.h"
#include "engine/shader/ShaderCompiler.h"

namespace shroud::shader {

namespace fs = std::filesystem;

namespace {

constexpr uint32_t kMagic = 0x43524853; // "SHRC" little-endian
constexpr uint32_t kSpirvMagic = 0x07230203;
constexpr uintmax_t kMaxEntryBytes = uintmax_t(64) << 20; // the sample shaders' SPIR-V is < 100 KiB

struct Header {
    uint32_t magic;
    uint32_t version;
    uint64_t key;
    uint32_t word_count;
    uint32_t check; // the second hash of the sources and compiler
    uint64_t checksum;
};
static_assert(sizeof(Header) == 32);

uint64_t checksum(const std::vector<uint32_t>& words) {
    return fnv1a64(words.data(), words.size() * sizeof(uint32_t));
}

} // namespace

fs::path SpirvCache::path_for(uint64_t key) const {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.spv", static_cast<unsigned long long>(key));
    return dir_ / name;
}

bool SpirvCache::load(uint64_t key, uint32_t check, std::vector<uint32_t>& spirv) const {
    if (!enabled()) return false;
    // Regular files of a sane size only (a FIFO or a huge file planted in the cache is a miss).
    const platform::InputFile file = platform::read_input_file(path_for(key), {.max_bytes = kMaxEntryBytes});
    const std::string& bytes = file.bytes;
    if (!file.ok() || bytes.size() < sizeof(Header) + sizeof(uint32_t)) return false;
    Header header{};
    std::memcpy(&header, bytes.data(), sizeof header);
    if (header.magic != kMagic || header.version != kSpirvCacheFormatVersion || header.key != key ||
        header.check != check)
        return false;
    if (bytes.size() != sizeof(Header) + uint64_t(header.word_count) * sizeof(uint32_t)) return false;
    std::vector<uint32_t> words(header.word_count);
    std::memcpy(words.data(), bytes.data() + sizeof header, words.size() * sizeof(uint32_t));
    if (words[0] != kSpirvMagic || checksum(words) != header.checksum) return false;
    spirv = std::move(words);
    return true;
}

bool SpirvCache::store(uint64_t key, uint32_t check, const std::vector<uint32_t>& spirv) const {
    if (!enabled() || spirv.empty()) return false;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) return false;
    Header header{kMagic, kSpirvCacheFormatVersion, key, static_cast<uint32_t>(spirv.size()),
                  check,  checksum(spirv)};
    std::string bytes(sizeof header + spirv.size() * sizeof(uint32_t), '\0');
    std::memcpy(bytes.data(), &header, sizeof header);
    std::memcpy(bytes.data() + sizeof header, spirv.data(), spirv.size() * sizeof(uint32_t));
    // Through a temporary unique to this process and call: readers only ever see complete files.
    return platform::write_file_atomic(path_for(key).string(), bytes, nullptr);
}

bool spirv_has_entry_point(const std::vector<uint32_t>& words, uint32_t execution_model) {
    constexpr uint32_t kOpEntryPoint = 15;
    constexpr size_t kHeaderWords = 5;
    for (size_t i = kHeaderWords; i < words.size();) {
        const uint32_t count = words[i] >> 16, opcode = words[i] & 0xffffu;
        if (count == 0 || count > words.size() - i) return false;
        // OpEntryPoint: execution model, function id, name (a nul-terminated string), interface ids.
        if (opcode == kOpEntryPoint && count >= 5 && words[i + 1] == execution_model) {
            char name[4];
            std::memcpy(name, &words[i + 3], sizeof name);
            if (std::string_view(name, 4) == "main" && (words[i + 4] & 0xffu) == 0) return true;
        }
        i += count;
    }
    return false;
}

} // namespace shroud::shader
