// A main() for the fuzz targets where libFuzzer is not linked (GCC builds, ctest): runs the target once
// on every file named on the command line, or in the folders named. Each crash the fuzzer found is kept
// as a file under tests/fuzz/regressions/<target>/ and replayed this way by the test suite.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
    namespace fs = std::filesystem;
    size_t runs = 0;
    const auto run = [&](const fs::path& file) {
        std::ifstream in(file, std::ios::binary);
        if (!in) {
            std::fprintf(stderr, "%s: error: cannot read the file\n", file.c_str());
            return false;
        }
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
        ++runs;
        return true;
    };
    for (int i = 1; i < argc; ++i) {
        std::error_code ec;
        if (fs::is_directory(argv[i], ec)) {
            std::vector<fs::path> files;
            for (const auto& e : fs::recursive_directory_iterator(argv[i], ec))
                if (e.is_regular_file()) files.push_back(e.path());
            std::sort(files.begin(), files.end());
            for (const fs::path& f : files)
                if (!run(f)) return 1;
        } else if (!run(argv[i])) {
            return 1;
        }
    }
    std::printf("replayed %zu input(s)\n", runs);
    return runs > 0 ? 0 : 1;
}
