// Fuzz target: the shader include resolver (scan_file: glslang's preprocessor with Shroud's
// includer). Part 0 is main.frag; parts 1-3 are lib.glsl beside it, inc/a.h in the include folder and
// inc/sub/b.h, which may include each other with "..." or <...>, in cycles or not at all.
#include "tests/fuzz/FuzzFiles.h"

#include "engine/shader/ShaderCompiler.h"

using namespace shroud;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::FuzzFiles files({"main.frag", "lib.glsl", "inc/a.h", "inc/sub/b.h"});
    if (!files.write(data, size)) return 0;
    shader::CompileOptions options;
    options.include_dirs = {files.folder() + "/inc"};
    options.cache_dir.clear();
    options.defines = {{"FUZZ", "1"}};
    shader::scan_file(files.path(0), options);
    return 0;
}
