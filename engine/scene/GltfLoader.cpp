// glTF parsing is tinygltf's (Debian's compiled libtinygltf); everything it hands back is validated
// here before one byte of a buffer is read. tinygltf reaches the file system only through the
// callbacks below, which confine it to the model's folder.
#include "engine/scene/GltfLoader.h"

#include "engine/platform/File.h"
#include "engine/scene/GltfJson.h"

#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

namespace shroud::scene {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------
// File access

// Reads a whole regular file of at most kGltfMaxFileBytes. On failure returns false and a reason.
bool read_file(const fs::path& path, std::vector<unsigned char>& out, std::string& why) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec || !fs::exists(status)) {
        why = "file not found";
        return false;
    }
    if (!fs::is_regular_file(status)) {
        why = "not a regular file";
        return false;
    }
    const uintmax_t size = fs::file_size(path, ec);
    if (ec) {
        why = "cannot read its size: " + ec.message();
        return false;
    }
    if (size > kGltfMaxFileBytes) {
        why = "file is larger than " + std::to_string(kGltfMaxFileBytes) + " bytes";
        return false;
    }
    std::ifstream file(path, std::ios::binary);
    if (!file) {
        why = "cannot open the file";
        return false;
    }
    out.resize(static_cast<size_t>(size));
    if (size > 0 && !file.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size))) {
        why = "read error";
        return false;
    }
    return true;
}

// State of the file-system callbacks for one load.
struct FsState {
    std::string base;                            // canonical folder of the model, as passed to tinygltf
    fs::path root;                               // the same, as a path
    std::map<std::string, std::string> approved; // paths that ExpandFilePath let through -> their uri
    std::vector<std::string> refused;            // why uris were refused, for the error message
};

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

// tinygltf's messages end with newlines; make them one line.
std::string one_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) {
        text.pop_back();
    }
    for (char& c : text) {
        if (c == '\n') {
            c = ';';
        }
    }
    return text;
}

// ---------------------------------------------------------------------------------------------------
// Conversion

const char* component_name(int type) {
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
        return "byte";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return "unsigned byte";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
        return "short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return "unsigned short";
    case TINYGLTF_COMPONENT_TYPE_INT:
        return "int";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return "unsigned int";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return "float";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
        return "double";
    default:
        return "unknown";
    }
}

uint32_t component_size(int type) {
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return 4;
    default:
        return 0;
    }
}

const char* type_name(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR:
        return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
        return "VEC2";
    case TINYGLTF_TYPE_VEC3:
        return "VEC3";
    case TINYGLTF_TYPE_VEC4:
        return "VEC4";
    case TINYGLTF_TYPE_MAT2:
        return "MAT2";
    case TINYGLTF_TYPE_MAT3:
        return "MAT3";
    case TINYGLTF_TYPE_MAT4:
        return "MAT4";
    default:
        return "unknown";
    }
}

uint32_t type_components(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR:
        return 1;
    case TINYGLTF_TYPE_VEC2:
        return 2;
    case TINYGLTF_TYPE_VEC3:
        return 3;
    case TINYGLTF_TYPE_VEC4:
        return 4;
    default:
        return 0;
    }
}

bool all_finite(const std::vector<double>& values) {
    for (double v : values) {
        if (!std::isfinite(v)) {
            return false;
        }
    }
    return true;
}

bool all_finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) {
                return false;
            }
        }
    }
    return true;
}

// A validated accessor: `count` elements of `components` components, `stride` bytes apart.
struct View {
    const unsigned char* data = nullptr;
    size_t count = 0;
    size_t stride = 0;
    uint32_t components = 0;
    int component_type = 0;
    bool normalized = false;

    // Component c of element i, converted to float (normalised integers to [0,1]).
    float get(size_t i, uint32_t c) const {
        const unsigned char* p = data + i * stride + c * component_size(component_type);
        switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? p[0] / 255.0f : p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0f : v;
        }
        default:
            return 0.0f;
        }
    }
    uint32_t index(size_t i) const {
        const unsigned char* p = data + i * stride;
        switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return v;
        }
        default: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return v;
        }
        }
    }
};

struct Converter {
    const tinygltf::Model& model;
    std::string message; // set by fail()

    bool fail(std::string what) {
        message = std::move(what);
        return false;
    }

    static std::string mesh_label(const tinygltf::Model& m, size_t mesh) {
        const std::string& name = m.meshes[mesh].name;
        return name.empty() ? "mesh " + std::to_string(mesh) : "mesh '" + name + "'";
    }

    // Validates accessor `index`, used as `role` (e.g. "POSITION of mesh 'rock'"), against its buffer
    // view and buffer, and the allowed types.
    bool view(int index, const std::string& role, int type, std::initializer_list<int> component_types,
              bool allow_normalized, View& out) {
        const std::string what = "accessor " + std::to_string(index) + " (" + role + ")";
        if (index < 0 || static_cast<size_t>(index) >= model.accessors.size()) {
            return fail(what + " does not exist: the file has " + std::to_string(model.accessors.size()) +
                        " accessors");
        }
        const tinygltf::Accessor& acc = model.accessors[static_cast<size_t>(index)];
        if (acc.sparse.isSparse) {
            return fail(what + " is sparse, which is not supported");
        }
        if (acc.type != type) {
            return fail(what + " has type " + type_name(acc.type) + ", expected " + type_name(type));
        }
        bool allowed = false;
        std::string expected;
        for (int t : component_types) {
            allowed = allowed || acc.componentType == t;
            expected += (expected.empty() ? "" : " or ") + std::string(component_name(t));
        }
        if (!allowed) {
            return fail(what + " has component type " + component_name(acc.componentType) + " (" +
                        std::to_string(acc.componentType) + "), expected " + expected);
        }
        if (acc.normalized && !allow_normalized) {
            return fail(what + " is normalized, which this attribute does not allow");
        }
        if (acc.bufferView < 0 || static_cast<size_t>(acc.bufferView) >= model.bufferViews.size()) {
            return fail(what + " refers to buffer view " + std::to_string(acc.bufferView) +
                        ", which does not exist (the file has " + std::to_string(model.bufferViews.size()) +
                        ")");
        }
        const tinygltf::BufferView& bv = model.bufferViews[static_cast<size_t>(acc.bufferView)];
        const std::string view_name = "buffer view " + std::to_string(acc.bufferView);
        if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model.buffers.size()) {
            return fail(view_name + " (used by " + what + ") refers to buffer " + std::to_string(bv.buffer) +
                        ", which does not exist");
        }
        const size_t buffer_size = model.buffers[static_cast<size_t>(bv.buffer)].data.size();
        if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset) {
            return fail(view_name + " (used by " + what + ") reads past the end of buffer " +
                        std::to_string(bv.buffer) + ": offset " + std::to_string(bv.byteOffset) +
                        " + length " + std::to_string(bv.byteLength) + " > " + std::to_string(buffer_size) +
                        " bytes");
        }
        const size_t element = size_t{type_components(type)} * component_size(acc.componentType);
        const size_t stride = bv.byteStride != 0 ? bv.byteStride : element;
        if (stride < element) {
            return fail(view_name + " (used by " + what + ") has byteStride " + std::to_string(stride) +
                        ", smaller than one element (" + std::to_string(element) + " bytes)");
        }
        if (acc.count > 0) {
            const bool fits = acc.byteOffset <= bv.byteLength && bv.byteLength - acc.byteOffset >= element &&
                              (acc.count - 1) <= (bv.byteLength - acc.byteOffset - element) / stride;
            if (!fits) {
                return fail(what + " reads past the end of " + view_name + ": " + std::to_string(acc.count) +
                            " elements from offset " + std::to_string(acc.byteOffset) +
                            " do not fit in its " + std::to_string(bv.byteLength) + " bytes");
            }
        }
        out.data = model.buffers[static_cast<size_t>(bv.buffer)].data.data() + bv.byteOffset + acc.byteOffset;
        out.count = acc.count;
        out.stride = stride;
        out.components = type_components(type);
        out.component_type = acc.componentType;
        out.normalized = acc.normalized;
        return true;
    }

    // One primitive into vertices + indices; `skip` is set for non-triangle primitives.
    bool primitive(size_t mesh_index, size_t prim_index, std::vector<Vertex>& vertices,
                   std::vector<uint32_t>& indices, bool& skip) {
        const tinygltf::Primitive& prim = model.meshes[mesh_index].primitives[prim_index];
        const std::string label = mesh_label(model, mesh_index);
        const std::string prim_label = "primitive " + std::to_string(prim_index) + " of " + label;
        skip = prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1;
        if (skip) {
            return true;
        }
        const auto position = prim.attributes.find("POSITION");
        if (position == prim.attributes.end()) {
            return fail(prim_label + " has no POSITION attribute");
        }
        View positions;
        if (!view(position->second, "POSITION of " + label, TINYGLTF_TYPE_VEC3,
                  {TINYGLTF_COMPONENT_TYPE_FLOAT}, false, positions)) {
            return false;
        }
        const size_t n = positions.count;
        vertices.assign(n, Vertex{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec2(0.0f)});
        for (size_t i = 0; i < n; ++i) {
            const glm::vec3 p{positions.get(i, 0), positions.get(i, 1), positions.get(i, 2)};
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
                return fail("accessor " + std::to_string(position->second) + " (POSITION of " + label +
                            ") has a non-finite position at element " + std::to_string(i));
            }
            vertices[i].position = p;
        }

        const auto normal = prim.attributes.find("NORMAL");
        const bool has_normals = normal != prim.attributes.end();
        if (has_normals) {
            View normals;
            if (!view(normal->second, "NORMAL of " + label, TINYGLTF_TYPE_VEC3,
                      {TINYGLTF_COMPONENT_TYPE_FLOAT}, false, normals)) {
                return false;
            }
            if (normals.count != n) {
                return fail("accessor " + std::to_string(normal->second) + " (NORMAL of " + label + ") has " +
                            std::to_string(normals.count) + " elements but POSITION has " +
                            std::to_string(n));
            }
            for (size_t i = 0; i < n; ++i) {
                vertices[i].normal = {normals.get(i, 0), normals.get(i, 1), normals.get(i, 2)}; // kept as is
            }
        }
        const auto texcoord = prim.attributes.find("TEXCOORD_0");
        if (texcoord != prim.attributes.end()) {
            View uvs;
            if (!view(texcoord->second, "TEXCOORD_0 of " + label, TINYGLTF_TYPE_VEC2,
                      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                      true, uvs)) {
                return false;
            }
            if (uvs.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !uvs.normalized) {
                return fail("accessor " + std::to_string(texcoord->second) + " (TEXCOORD_0 of " + label +
                            ") has integer components that are not normalized");
            }
            if (uvs.count != n) {
                return fail("accessor " + std::to_string(texcoord->second) + " (TEXCOORD_0 of " + label +
                            ") has " + std::to_string(uvs.count) + " elements but POSITION has " +
                            std::to_string(n));
            }
            for (size_t i = 0; i < n; ++i) {
                vertices[i].uv = {uvs.get(i, 0), uvs.get(i, 1)};
            }
        }

        if (prim.indices >= 0) {
            View idx;
            if (!view(prim.indices, "indices of " + label, TINYGLTF_TYPE_SCALAR,
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                      false, idx)) {
                return false;
            }
            if (idx.count > kGltfMaxIndices) {
                return fail("accessor " + std::to_string(prim.indices) + " (indices of " + label +
                            ") has more than " + std::to_string(kGltfMaxIndices) + " indices");
            }
            if (idx.count % 3 != 0) {
                return fail("accessor " + std::to_string(prim.indices) + " (indices of " + label + ") has " +
                            std::to_string(idx.count) + " indices, not a multiple of 3 (a triangle list)");
            }
            indices.resize(idx.count);
            for (size_t i = 0; i < idx.count; ++i) {
                const uint32_t v = idx.index(i);
                if (v >= n) {
                    return fail("accessor " + std::to_string(prim.indices) + " (indices of " + label +
                                ") has index " + std::to_string(v) + " at element " + std::to_string(i) +
                                ", out of range: POSITION has " + std::to_string(n) + " vertices");
                }
                indices[i] = v;
            }
        } else {
            if (n % 3 != 0) {
                return fail(prim_label + " has no indices and " + std::to_string(n) +
                            " vertices, not a multiple of 3 (a triangle list)");
            }
            indices.resize(n);
            for (size_t i = 0; i < n; ++i) {
                indices[i] = static_cast<uint32_t>(i);
            }
        }

        if (!has_normals) {
            // Area-weighted face normals summed at shared vertices: smooth where the file shares
            // vertices, flat where it does not. Degenerate triangles add nothing; a vertex with no
            // area around it keeps a zero normal (shaders cope).
            for (size_t t = 0; t + 2 < indices.size(); t += 3) {
                Vertex& a = vertices[indices[t]];
                Vertex& b = vertices[indices[t + 1]];
                Vertex& c = vertices[indices[t + 2]];
                const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
                if (std::isfinite(face.x) && std::isfinite(face.y) && std::isfinite(face.z)) {
                    a.normal += face;
                    b.normal += face;
                    c.normal += face;
                }
            }
            for (Vertex& v : vertices) {
                const float len = glm::length(v.normal);
                v.normal = len > 0.0f && std::isfinite(len) ? v.normal / len : glm::vec3(0.0f);
            }
        }
        return true;
    }

    bool color(int material, glm::vec4& out) {
        if (material < 0) {
            return true; // keep Instance's default
        }
        if (static_cast<size_t>(material) >= model.materials.size()) {
            return fail("material " + std::to_string(material) + " does not exist (the file has " +
                        std::to_string(model.materials.size()) + ")");
        }
        const std::vector<double>& f =
            model.materials[static_cast<size_t>(material)].pbrMetallicRoughness.baseColorFactor;
        if (f.size() != 4 || !all_finite(f)) {
            return fail("material " + std::to_string(material) +
                        " has a baseColorFactor that is not 4 finite numbers");
        }
        out = glm::clamp(glm::vec4(static_cast<float>(f[0]), static_cast<float>(f[1]),
                                   static_cast<float>(f[2]), static_cast<float>(f[3])),
                         0.0f, 1.0f);
        return true;
    }

    bool local_transform(size_t index, glm::mat4& out) {
        const tinygltf::Node& node = model.nodes[index];
        const std::string what = "node " + std::to_string(index);
        if (!node.matrix.empty()) {
            if (node.matrix.size() != 16 || !all_finite(node.matrix)) {
                return fail(what + " has a matrix that is not 16 finite numbers");
            }
            float m[16];
            for (int i = 0; i < 16; ++i) {
                m[i] = static_cast<float>(node.matrix[static_cast<size_t>(i)]);
            }
            out = glm::make_mat4(m); // glTF matrices are column-major, like glm
            if (!all_finite(out)) {
                return fail(what + " has a matrix out of float range");
            }
            return true;
        }
        glm::vec3 t(0.0f);
        glm::quat r(1.0f, 0.0f, 0.0f, 0.0f);
        glm::vec3 s(1.0f);
        if (!node.translation.empty()) {
            if (node.translation.size() != 3 || !all_finite(node.translation)) {
                return fail(what + " has a translation that is not 3 finite numbers");
            }
            t = {node.translation[0], node.translation[1], node.translation[2]};
        }
        if (!node.rotation.empty()) {
            if (node.rotation.size() != 4 || !all_finite(node.rotation)) {
                return fail(what + " has a rotation that is not 4 finite numbers");
            }
            r = glm::quat(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                          static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
            const float len = glm::length(r);
            if (!(len > 1e-6f) || !std::isfinite(len)) {
                return fail(what + " has a zero-length rotation quaternion");
            }
            r = r / len;
        }
        if (!node.scale.empty()) {
            if (node.scale.size() != 3 || !all_finite(node.scale)) {
                return fail(what + " has a scale that is not 3 finite numbers");
            }
            s = {node.scale[0], node.scale[1], node.scale[2]};
        }
        out = glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), s);
        if (!all_finite(out)) {
            return fail(what + " has a transform out of float range");
        }
        return true;
    }

    // Node graph: children in range, at most one parent each, no cycles, depth <= kGltfMaxNodeDepth.
    bool check_hierarchy(std::vector<int>& parent) {
        const size_t count = model.nodes.size();
        parent.assign(count, -1);
        for (size_t i = 0; i < count; ++i) {
            for (int child : model.nodes[i].children) {
                if (child < 0 || static_cast<size_t>(child) >= count) {
                    return fail("node " + std::to_string(i) + " has child " + std::to_string(child) +
                                ", which does not exist (the file has " + std::to_string(count) + " nodes)");
                }
                if (static_cast<size_t>(child) == i) {
                    return fail("node " + std::to_string(i) + " is its own child");
                }
                if (parent[static_cast<size_t>(child)] >= 0) {
                    return fail("node " + std::to_string(child) +
                                " has more than one parent (listed as a child of nodes " +
                                std::to_string(parent[static_cast<size_t>(child)]) + " and " +
                                std::to_string(i) + "); glTF node hierarchies must be trees");
                }
                parent[static_cast<size_t>(child)] = static_cast<int>(i);
            }
        }
        // With one parent each, a walk down from the roots visits every node not on a cycle exactly once.
        std::vector<uint8_t> reached(count, 0);
        std::vector<std::pair<size_t, uint32_t>> stack; // node, depth
        for (size_t i = 0; i < count; ++i) {
            if (parent[i] < 0) {
                stack.push_back({i, 1});
            }
        }
        while (!stack.empty()) {
            const auto [node, depth] = stack.back();
            stack.pop_back();
            reached[node] = 1;
            if (depth > kGltfMaxNodeDepth) {
                return fail("node " + std::to_string(node) + " is nested " + std::to_string(depth) +
                            " levels deep; at most " + std::to_string(kGltfMaxNodeDepth) + " are supported");
            }
            for (int child : model.nodes[node].children) {
                stack.push_back({static_cast<size_t>(child), depth + 1});
            }
        }
        for (size_t i = 0; i < count; ++i) {
            if (!reached[i]) {
                // Every unreached node has a parent; following parents from it must enter a cycle.
                std::vector<uint8_t> seen(count, 0);
                size_t n = i;
                while (!seen[n]) {
                    seen[n] = 1;
                    n = static_cast<size_t>(parent[n]);
                }
                std::string cycle = std::to_string(n);
                size_t shown = 0;
                for (size_t m = static_cast<size_t>(parent[n]); shown < 8;
                     m = static_cast<size_t>(parent[m]), ++shown) {
                    cycle = std::to_string(m) + " -> " + cycle;
                    if (m == n) {
                        break;
                    }
                }
                if (shown == 8) {
                    cycle = "... -> " + cycle;
                }
                return fail("node " + std::to_string(n) + " is part of a cycle in the node hierarchy (" +
                            cycle + ", parent -> child)");
            }
        }
        return true;
    }

    bool convert(SceneData& staged) {
        // Meshes: one scene::Mesh per triangle primitive; prim_mesh[mesh][primitive] or UINT32_MAX.
        std::vector<std::vector<uint32_t>> prim_mesh(model.meshes.size());
        uint64_t total_vertices = 0;
        uint64_t total_indices = 0;
        std::vector<Vertex> vertices;
        std::vector<uint32_t> indices;
        for (size_t m = 0; m < model.meshes.size(); ++m) {
            const tinygltf::Mesh& mesh = model.meshes[m];
            for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                bool skip = false;
                vertices.clear();
                indices.clear();
                if (!primitive(m, p, vertices, indices, skip)) {
                    return false;
                }
                if (skip) {
                    prim_mesh[m].push_back(UINT32_MAX);
                    continue;
                }
                total_vertices += vertices.size();
                total_indices += indices.size();
                if (total_vertices > kGltfMaxVertices) {
                    return fail("the file has more than " + std::to_string(kGltfMaxVertices) + " vertices");
                }
                if (total_indices > kGltfMaxIndices) {
                    return fail("the file has more than " + std::to_string(kGltfMaxIndices) + " indices");
                }
                std::string name = mesh.name.empty() ? "mesh " + std::to_string(m) : mesh.name;
                if (mesh.primitives.size() > 1) {
                    name += "#" + std::to_string(p);
                }
                prim_mesh[m].push_back(staged.add_mesh(std::move(name), vertices, indices));
            }
        }

        std::vector<int> parent;
        if (!check_hierarchy(parent)) {
            return false;
        }
        std::vector<int> roots;
        if (!model.scenes.empty()) {
            int scene = model.defaultScene;
            if (scene < 0) {
                scene = 0;
            }
            if (static_cast<size_t>(scene) >= model.scenes.size()) {
                return fail("the default scene " + std::to_string(scene) + " does not exist (the file has " +
                            std::to_string(model.scenes.size()) + " scenes)");
            }
            std::vector<uint8_t> listed(model.nodes.size(), 0);
            for (int node : model.scenes[static_cast<size_t>(scene)].nodes) {
                if (node < 0 || static_cast<size_t>(node) >= model.nodes.size()) {
                    return fail("scene " + std::to_string(scene) + " lists node " + std::to_string(node) +
                                ", which does not exist");
                }
                if (parent[static_cast<size_t>(node)] >= 0) {
                    return fail("scene " + std::to_string(scene) + " lists node " + std::to_string(node) +
                                ", which is a child of node " +
                                std::to_string(parent[static_cast<size_t>(node)]) +
                                "; scenes list root nodes only");
                }
                if (listed[static_cast<size_t>(node)]++) {
                    return fail("scene " + std::to_string(scene) + " lists node " + std::to_string(node) +
                                " twice");
                }
                roots.push_back(node);
            }
        } else {
            for (size_t i = 0; i < model.nodes.size(); ++i) {
                if (parent[i] < 0) {
                    roots.push_back(static_cast<int>(i));
                }
            }
        }

        struct Item {
            size_t node;
            glm::mat4 parent_world;
        };
        std::vector<Item> stack;
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
            stack.push_back({static_cast<size_t>(*it), glm::mat4(1.0f)});
        }
        while (!stack.empty()) {
            const Item item = stack.back();
            stack.pop_back();
            const tinygltf::Node& node = model.nodes[item.node];
            glm::mat4 local;
            if (!local_transform(item.node, local)) {
                return false;
            }
            const glm::mat4 world = item.parent_world * local;
            if (!all_finite(world)) {
                return fail("node " + std::to_string(item.node) +
                            " has a world transform out of float range");
            }
            if (node.mesh >= 0) {
                if (static_cast<size_t>(node.mesh) >= model.meshes.size()) {
                    return fail("node " + std::to_string(item.node) + " refers to mesh " +
                                std::to_string(node.mesh) + ", which does not exist (the file has " +
                                std::to_string(model.meshes.size()) + ")");
                }
                const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(node.mesh)];
                for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                    const uint32_t scene_mesh = prim_mesh[static_cast<size_t>(node.mesh)][p];
                    if (scene_mesh == UINT32_MAX) {
                        continue;
                    }
                    Instance instance;
                    instance.mesh = scene_mesh;
                    instance.model = world;
                    if (!color(mesh.primitives[p].material, instance.base_color)) {
                        return false;
                    }
                    if (staged.instances.size() >= kGltfMaxInstances) {
                        return fail("the scene has more than " + std::to_string(kGltfMaxInstances) +
                                    " node/primitive instances");
                    }
                    staged.instances.push_back(instance);
                }
            }
            for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
                stack.push_back({static_cast<size_t>(*it), world});
            }
        }
        return true;
    }
};

uint32_t read_u32(const std::vector<unsigned char>& bytes, size_t at) {
    uint32_t value = 0;
    std::memcpy(&value, bytes.data() + at, 4);
    return value; // glb is little-endian, like every target of this engine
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

// On failure sets `message`, and `location` (":line:column") when the problem has one in the JSON.
bool load(const std::string& path, SceneData& out, std::string& message, std::string& location) {
    std::vector<unsigned char> bytes;
    std::string why;
    if (!read_file(path, bytes, why)) {
        message = why;
        return false;
    }
    if (bytes.empty()) {
        message = "the file is empty";
        return false;
    }
    std::error_code ec;
    const fs::path folder = fs::weakly_canonical(fs::absolute(fs::path(path), ec).parent_path(), ec);
    if (ec) {
        message = "cannot resolve the model's folder: " + ec.message();
        return false;
    }
    FsState state;
    state.root = folder;
    state.base = folder.string();

    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({&file_exists, &expand_file_path, &read_whole_file, &write_whole_file, &state});
    loader.SetImageLoader(&skip_image, nullptr);
    tinygltf::Model model;
    std::string err;
    std::string warn;
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    // The JSON text: the whole file, or a .glb's first chunk.
    std::string_view json(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (binary && !glb_json_chunk(bytes, json, message)) {
        return false;
    }
    // Before tinygltf, which would default a field of the wrong type and whose JSON library recurses
    // without a limit.
    if (const std::optional<JsonProblem> problem = check_gltf_json(json, kGltfMaxJsonDepth)) {
        location = ":" + std::to_string(problem->line) + ":" + std::to_string(problem->column);
        message = problem->message;
        if (!binary && problem->line == 1 && problem->column == 1) {
            message = "not a glTF file (neither JSON nor a binary .glb): " + message;
        }
        return false;
    }
    bool ok = false;
    if (binary) {
        ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                         static_cast<unsigned int>(bytes.size()), state.base);
    } else {
        ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                        static_cast<unsigned int>(bytes.size()), state.base);
    }
    if (!ok) {
        // Our own reasons for refusing a uri say more than tinygltf's "File not found" that follows.
        std::string text;
        for (const std::string& refused : state.refused) {
            text += (text.empty() ? "" : "; ") + refused;
        }
        const std::string detail = one_line(err.empty() ? warn : err);
        if (text.empty() || detail.rfind("File not found", 0) != 0) {
            text += (text.empty() || detail.empty() ? "" : "; ") + detail;
        }
        message = text.empty() ? "not a valid glTF file" : text;
        return false;
    }

    SceneData staged;
    Converter converter{model, {}};
    if (!converter.convert(staged)) {
        message = converter.message;
        return false;
    }
    if (out.vertices.size() + staged.vertices.size() > kGltfMaxVertices ||
        out.indices.size() + staged.indices.size() > kGltfMaxIndices) {
        message = "the scene would have more than " + std::to_string(kGltfMaxVertices) + " vertices or " +
                  std::to_string(kGltfMaxIndices) + " indices";
        return false;
    }
    out.append(staged);
    return true;
}

} // namespace

bool load_gltf(const std::string& path, SceneData& out, std::string* error) {
    std::string message;
    std::string location;
    bool ok = false;
    try {
        ok = load(path, out, message, location);
    } catch (const std::exception& e) {
        // tinygltf and the standard library may throw (e.g. bad_alloc on absurd sizes).
        message = std::string("unexpected failure: ") + e.what();
        ok = false;
    }
    if (!ok && error) {
        *error = path + location + ": error: " + message;
    }
    return ok;
}

} // namespace shroud::scene
