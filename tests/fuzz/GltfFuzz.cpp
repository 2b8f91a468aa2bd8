// Fuzz target: glTF loading. Part 0 is the model (model.glb when it starts with the binary magic
// "glTF", else model.gltf); part 1 is buffer.bin, which the model may name as a uri.
#include "tests/fuzz/FuzzFiles.h"

#include "engine/scene/GltfLoader.h"

#include <cstring>

using namespace shroud;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static fuzz::FuzzFolder folder;
    const std::vector<std::string_view> parts = fuzz::split_parts(data, size, 2);
    const bool binary = parts[0].size() >= 4 && std::memcmp(parts[0].data(), "glTF", 4) == 0;
    const std::vector<std::string> names = {binary ? "model.glb" : "model.gltf", "buffer.bin"};
    if (!folder.write(names, parts)) return 0;
    scene::SceneData scene;
    std::string error;
    scene::load_gltf(folder.path() + "/" + names[0], scene, &error);
    return 0;
}
