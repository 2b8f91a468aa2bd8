// Fuzz target: the SPIR-V cache reader. The input is a cache entry; the reader is asked for the key and
// second hash the entry's own header names (bytes 8-15 and 20-23), so mutations reach the size, word
// count and checksum checks behind them. The entry-point check compile_file() applies to what comes
// back runs on what load() accepts and on the raw input read as words.
#include "tests/fuzz/FuzzFiles.h"

#include "engine/shader/SpirvCache.h"

#include <cstring>

#include <unistd.h>

using namespace shroud;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::FuzzFolder folder;
    static const shader::SpirvCache cache(folder.path());
    uint64_t key = 0x5eed5eed0123abcdull;
    uint32_t check = 0;
    if (size >= 16) std::memcpy(&key, data + 8, 8);
    if (size >= 24) std::memcpy(&check, data + 20, 4);
    const std::string name = cache.path_for(key).filename().string();
    if (!folder.write({name}, {std::string_view(reinterpret_cast<const char*>(data), size)})) return 0;
    std::vector<uint32_t> words;
    if (cache.load(key, check, words))
        for (uint32_t model = 0; model < 6; ++model) shader::spirv_has_entry_point(words, model);
    ::unlink((folder.path() + "/" + name).c_str()); // one entry at a time
    std::vector<uint32_t> raw(size / 4);
    if (!raw.empty()) std::memcpy(raw.data(), data, raw.size() * 4);
    shader::spirv_has_entry_point(raw, size ? data[0] % 6 : 0);
    return 0;
}
