// shroud-shaderc [-I dir]... [-D NAME[=VALUE]]... [-o out.spv] file...
//
// Compiles each GLSL file with the engine's compiler (no SPIR-V cache) and prints every diagnostic as
// "file:line: error: message". Exits 1 if any file fails, 2 on bad usage. -o writes the SPIR-V of
// the (single) input file; without it the files are only checked.

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "engine/shader/ShaderCompiler.h"

namespace {

int usage(const char* message) {
    if (message) std::fprintf(stderr, "shroud-shaderc: %s\n", message);
    std::fprintf(stderr, "usage: shroud-shaderc [-I dir]... [-D NAME[=VALUE]]... [-o out.spv] file...\n");
    return 2;
}

bool write_spirv(const std::string& path, const std::vector<uint32_t>& spirv) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) return false;
        out.write(reinterpret_cast<const char*>(spirv.data()),
                  std::streamsize(spirv.size() * sizeof(uint32_t)));
        if (!out) return false;
    }
    return std::rename(tmp.c_str(), path.c_str()) == 0;
}

} // namespace

int main(int argc, char** argv) {
    namespace sh = shroud::shader;
    sh::CompileOptions options;
    options.cache_dir.clear(); // a build step must not depend on a user cache
    std::string output;
    std::vector<std::string> inputs;

    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&](const char* flag) -> const char* {
            if (arg.size() > 2) return argv[i] + 2; // -Idir
            if (i + 1 >= argc) {
                std::fprintf(stderr, "shroud-shaderc: %s needs a value\n", flag);
                return nullptr;
            }
            return argv[++i];
        };
        if (arg.rfind("-I", 0) == 0) {
            const char* v = value("-I");
            if (!v) return usage(nullptr);
            options.include_dirs.emplace_back(v);
        } else if (arg.rfind("-D", 0) == 0) {
            const char* v = value("-D");
            if (!v) return usage(nullptr);
            const std::string def = v;
            const size_t eq = def.find('=');
            options.defines.emplace_back(def.substr(0, eq),
                                         eq == std::string::npos ? "" : def.substr(eq + 1));
        } else if (arg.rfind("-o", 0) == 0) {
            const char* v = value("-o");
            if (!v) return usage(nullptr);
            output = v;
        } else if (arg == "-h" || arg == "--help") {
            usage(nullptr);
            return 0;
        } else if (!arg.empty() && arg[0] == '-') {
            return usage(("unknown option " + arg).c_str());
        } else {
            inputs.push_back(arg);
        }
    }
    if (inputs.empty()) return usage("no input files");
    if (!output.empty() && inputs.size() != 1) return usage("-o needs exactly one input file");

    bool failed = false;
    for (const std::string& input : inputs) {
        const sh::CompileResult result = sh::compile_file(input, options);
        for (const std::string& w : result.warnings) std::fprintf(stderr, "%s\n", w.c_str());
        for (const std::string& e : result.errors) std::fprintf(stderr, "%s\n", e.c_str());
        if (!result.ok) {
            failed = true;
            continue;
        }
        if (!output.empty() && !write_spirv(output, result.spirv)) {
            std::fprintf(stderr, "%s: error: cannot write %s\n", input.c_str(), output.c_str());
            failed = true;
        }
    }
    return failed ? 1 : 0;
}
