// shroud-shaderc [-I dir]... [-D NAME[=VALUE]]... [-o out.spv] file...
//
// Compiles each GLSL file with the engine's compiler (no SPIR-V cache) and prints every diagnostic as
// "file:line: error: message". Exits 1 if any file fails, 2 on bad usage (CLI11's message). -o writes
// the SPIR-V of the (single) input file; without it the files are only checked.

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "engine/platform/CommandLine.h"
#include "engine/shader/ShaderCompiler.h"

namespace {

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
    CLI::App app("Compiles GLSL with the engine's compiler and prints every diagnostic as\n"
                 "\"file:line: error: message\". Exit status 1 if any file fails, 2 on bad usage.",
                 "shroud-shaderc");
    shroud::platform::configure_app(app);
    app.set_help_flag("-h,--help", "print this help and exit"); // -h is free here
    app.add_option_function<std::vector<std::string>>(
           "-I",
           [&](const std::vector<std::string>& dirs) {
               options.include_dirs.assign(dirs.begin(), dirs.end());
           },
           "an include folder (repeatable; -Idir too)")
        ->type_name("DIR");
    app.add_option_function<std::vector<std::string>>(
           "-D",
           [&](const std::vector<std::string>& defines) {
               for (const std::string& def : defines) {
                   const size_t eq = def.find('=');
                   options.defines.emplace_back(def.substr(0, eq),
                                                eq == std::string::npos ? "" : def.substr(eq + 1));
               }
           },
           "a preprocessor definition (repeatable; -DNAME too)")
        ->type_name("NAME[=VALUE]");
    CLI::Option* out = app.add_option("-o", output,
                                      "write the SPIR-V of the (single) input file; without it the files are "
                                      "only checked")
                           ->type_name("out.spv");
    CLI::Option* files = app.add_option("file", inputs, "GLSL files")->required();
    // Checked once both are known; the error reads as CLI11's others do.
    app.callback([&] {
        if (out->count() && files->count() != 1)
            throw CLI::ValidationError("-o", "needs exactly one input file");
    });
    if (const std::optional<int> status = shroud::platform::parse_or_exit(app, argc, argv)) return *status;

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
