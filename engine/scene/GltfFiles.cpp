#include "engine/scene/GltfFiles.h"

#include "engine/platform/File.h"
#include "engine/scene/GltfLoader.h"

#include <tiny_gltf.h>

#include <cstring>
#include <fstream>
#include <sstream>

namespace shroud::scene::gltf {
namespace {

namespace fs = std::filesystem;

// tinygltf passes JoinPath(folder, uri) for the model's folder and then for "."; only the first is
// ever accepted. Returns the resolved path, or "" (which FileExists rejects) with the reason noted.
std::string expand_file_path(const std::string& joined, void* user) {
    FsState& state = *static_cast<FsState*>(user);
    std::string prefix = state.base;
    if (prefix.empty() || prefix.back() != '/') {
        prefix += '/';
    }
    if (joined.compare(0, prefix.size(), prefix) != 0) {
        return {}; // the "." fallback: never look in the current directory
    }
    const std::string uri = joined.substr(prefix.size());
    auto refuse = [&](const std::string& why) {
        state.refused.push_back("buffer uri '" + uri + "' " + why);
        return std::string();
    };
    if (uri.empty()) {
        return refuse("is empty");
    }
    if (uri.front() == '/') {
        return refuse("is an absolute path; uris must be relative to the model's folder");
    }
    if (uri.find('\0') != std::string::npos || uri.find('\\') != std::string::npos) {
        return refuse("contains a NUL or backslash character");
    }
    // Lexically: no component may climb above the folder.
    int depth = 0;
    std::stringstream parts(uri);
    std::string part;
    while (std::getline(parts, part, '/')) {
        if (part == "..") {
            if (--depth < 0) {
                return refuse("leaves the model's folder ('..' above it)");
            }
        } else if (!part.empty() && part != ".") {
            ++depth;
        }
    }
    // Physically: symbolic links must not lead out of it either.
    std::error_code ec;
    const fs::path resolved = fs::weakly_canonical(state.root / fs::path(uri), ec);
    if (ec) {
        return refuse("cannot be resolved: " + ec.message());
    }
    if (!platform::is_within(resolved, state.root)) {
        return refuse("resolves to a file outside the model's folder");
    }
    state.approved[resolved.string()] = uri;
    return resolved.string();
}

bool file_exists(const std::string& path, void* user) {
    FsState& state = *static_cast<FsState*>(user);
    const auto it = state.approved.find(path);
    if (path.empty() || it == state.approved.end()) {
        return false;
    }
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        state.refused.push_back("buffer uri '" + it->second + "' names no file in the model's folder");
        return false;
    }
    return true;
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    const FsState& state = *static_cast<const FsState*>(user);
    std::string why = "not inside the model's folder";
    if (state.approved.count(path) != 0 && read_file(path, *out, why)) {
        return true;
    }
    if (err) {
        *err += why;
    }
    return false;
}

bool write_whole_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) {
        *err += "the glTF loader never writes files";
    }
    return false;
}

// Images are not decoded: the renderer uses base colour factors only.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                void*) {
    return true;
}

uint32_t read_u32(const std::vector<unsigned char>& bytes, size_t at) {
    uint32_t value = 0;
    std::memcpy(&value, bytes.data() + at, 4);
    return value; // glb is little-endian, like every target of this engine
}

} // namespace

bool read_file(const fs::path& path, std::vector<unsigned char>& out, std::string& why) {
    platform::InputFile file = platform::read_input_file(path, {.max_bytes = kGltfMaxFileBytes});
    switch (file.refusal) {
    case platform::InputRefusal::none:
        out.assign(file.bytes.begin(), file.bytes.end());
        return true;
    case platform::InputRefusal::not_found: why = "file not found"; break;
    case platform::InputRefusal::not_regular: why = "it " + file.reason; break;
    case platform::InputRefusal::too_large:
        why = "file is larger than " + std::to_string(kGltfMaxFileBytes) + " bytes";
        break;
    default: why = "it " + file.reason; break;
    }
    return false;
}

void install_file_callbacks(tinygltf::TinyGLTF& loader, FsState& state) {
    loader.SetFsCallbacks({&file_exists, &expand_file_path, &read_whole_file, &write_whole_file, &state});
    loader.SetImageLoader(&skip_image, nullptr);
}

// The JSON chunk of a .glb, after checking the container's header and the chunk's length.
bool glb_json_chunk(const std::vector<unsigned char>& bytes, std::string_view& json, std::string& message) {
    if (bytes.size() < 20) {
        message = "a .glb needs at least 20 bytes (header and first chunk header), the file has " +
                  std::to_string(bytes.size());
        return false;
    }
    if (read_u32(bytes, 4) != 2) {
        message = "the .glb container is version " + std::to_string(read_u32(bytes, 4)) + ", not 2";
        return false;
    }
    if (read_u32(bytes, 8) != bytes.size()) {
        message = "the .glb header says the file has " + std::to_string(read_u32(bytes, 8)) +
                  " bytes, but it has " + std::to_string(bytes.size());
        return false;
    }
    const uint32_t length = read_u32(bytes, 12);
    if (read_u32(bytes, 16) != 0x4E4F534Au) { // "JSON"
        message = "the first chunk of a .glb must be its JSON";
        return false;
    }
    if (length > bytes.size() - 20) {
        message = "the .glb's JSON chunk says it has " + std::to_string(length) + " bytes, but only " +
                  std::to_string(bytes.size() - 20) + " follow";
        return false;
    }
    json = std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, length);
    return true;
}
} // namespace shroud::scene::gltf
