// The files a glTF load reads: the model file, bounded in size, and its buffers, which tinygltf
// reaches only through the callbacks installed here, confined to the model's folder; and the JSON
// chunk of a .glb container. Internal to the glTF loader (GltfLoader.cpp).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace tinygltf {
class TinyGLTF;
}

namespace shroud::scene::gltf {

// Reads a whole regular file of at most kGltfMaxFileBytes. On failure returns false and a reason.
bool read_file(const std::filesystem::path& path, std::vector<unsigned char>& out, std::string& why);

// State of the file-system callbacks for one load.
struct FsState {
    std::string base;                            // canonical folder of the model, as passed to tinygltf
    std::filesystem::path root;                  // the same, as a path
    std::map<std::string, std::string> approved; // paths that ExpandFilePath let through -> their uri
    std::vector<std::string> refused;            // why uris were refused, for the error message
};

// Makes `loader` read buffer uris only through `state` (data: URIs aside): files inside state.root,
// never written, images never decoded.
void install_file_callbacks(tinygltf::TinyGLTF& loader, FsState& state);

// The JSON chunk of a .glb, after checking the container's header and the chunk's length.
bool glb_json_chunk(const std::vector<unsigned char>& bytes, std::string_view& json, std::string& message);

} // namespace shroud::scene::gltf
