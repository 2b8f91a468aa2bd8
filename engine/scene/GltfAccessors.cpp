#include "engine/scene/GltfAccessors.h"

#include "engine/platform/LookupTable.h"
#include "engine/scene/GltfLoader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <utility>

namespace shroud::scene::gltf {
namespace {

// An accessor's componentType (glTF 2.0, "Accessor Data Types"; tinygltf's codes).
struct ComponentType {
    int key; // TINYGLTF_COMPONENT_TYPE_*
    const char* name;
    uint32_t bytes;
};
constexpr ComponentType kComponentTypes[] = {
    {TINYGLTF_COMPONENT_TYPE_BYTE, "byte", 1},
    {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, "unsigned byte", 1},
    {TINYGLTF_COMPONENT_TYPE_SHORT, "short", 2},
    {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, "unsigned short", 2},
    {TINYGLTF_COMPONENT_TYPE_INT, "int", 4},
    {TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, "unsigned int", 4},
    {TINYGLTF_COMPONENT_TYPE_FLOAT, "float", 4},
    {TINYGLTF_COMPONENT_TYPE_DOUBLE, "double", 8},
};

// The row of a componentType; for a code glTF does not define, one named "unknown" of 0 bytes.
ComponentType component_type(int code) {
    return platform::find_row_or(kComponentTypes, code, {code, "unknown", 0});
}

// An accessor's type: how many components an element has.
struct ElementType {
    int key; // TINYGLTF_TYPE_*
    const char* name;
    uint32_t components;
};
constexpr ElementType kElementTypes[] = {
    {TINYGLTF_TYPE_SCALAR, "SCALAR", 1}, {TINYGLTF_TYPE_VEC2, "VEC2", 2}, {TINYGLTF_TYPE_VEC3, "VEC3", 3},
    {TINYGLTF_TYPE_VEC4, "VEC4", 4},     {TINYGLTF_TYPE_MAT2, "MAT2", 4}, {TINYGLTF_TYPE_MAT3, "MAT3", 9},
    {TINYGLTF_TYPE_MAT4, "MAT4", 16},
};

// The row of a type; for a code glTF does not define, one named "unknown" of 0 components.
ElementType element_type(int code) {
    return platform::find_row_or(kElementTypes, code, {code, "unknown", 0});
}

// A validated accessor: `count` elements of `components` components, `stride` bytes apart.
struct View {
    const unsigned char* data = nullptr;
    size_t count = 0;
    size_t stride = 0;
    uint32_t components = 0;
    int component_type = 0;
    uint32_t component_bytes = 0;
    bool normalized = false;

    // Component c of element i, converted to float (normalised integers to [0,1]).
    float get(size_t i, uint32_t c) const {
        const unsigned char* p = data + i * stride + c * component_bytes;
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

struct AccessorReader : ModelReader {
    using ModelReader::ModelReader;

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
            return fail(what + " has type " + element_type(acc.type).name + ", expected " +
                        element_type(type).name);
        }
        bool allowed = false;
        std::string expected;
        for (int t : component_types) {
            allowed = allowed || acc.componentType == t;
            expected += (expected.empty() ? "" : " or ") + std::string(component_type(t).name);
        }
        if (!allowed) {
            return fail(what + " has component type " + component_type(acc.componentType).name + " (" +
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
        const size_t element =
            size_t{element_type(type).components} * component_type(acc.componentType).bytes;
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
        out.components = element_type(type).components;
        out.component_type = acc.componentType;
        out.component_bytes = component_type(acc.componentType).bytes;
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
        vertices.assign(n, Vertex{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec2(0.0f)}); // white COLOR_0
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

        const auto color = prim.attributes.find("COLOR_0");
        if (color != prim.attributes.end()) {
            const std::string role = "COLOR_0 of " + label;
            const int index = color->second;
            const bool rgba = index >= 0 && static_cast<size_t>(index) < model.accessors.size() &&
                              model.accessors[static_cast<size_t>(index)].type == TINYGLTF_TYPE_VEC4;
            if (index >= 0 && static_cast<size_t>(index) < model.accessors.size() && !rgba &&
                model.accessors[static_cast<size_t>(index)].type != TINYGLTF_TYPE_VEC3) {
                return fail("accessor " + std::to_string(index) + " (" + role + ") has type " +
                            element_type(model.accessors[static_cast<size_t>(index)].type).name +
                            ", expected VEC3 or VEC4");
            }
            View colors;
            if (!view(index, role, rgba ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                      true, colors)) {
                return false;
            }
            const std::string what = "accessor " + std::to_string(index) + " (" + role + ")";
            if (colors.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !colors.normalized) {
                return fail(what + " has integer components that are not normalized");
            }
            if (colors.count != n) {
                return fail(what + " has " + std::to_string(colors.count) + " elements but POSITION has " +
                            std::to_string(n));
            }
            for (size_t i = 0; i < n; ++i) {
                for (uint32_t c = 0; c < 4; ++c) {
                    const float v = c < colors.components ? colors.get(i, c) : 1.0f;
                    if (!std::isfinite(v)) {
                        return fail(what + " has a non-finite colour at element " + std::to_string(i));
                    }
                    // Linear, as glTF stores it; clamped as the base colour is.
                    vertices[i].color[static_cast<int>(c)] =
                        static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
                }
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
};

} // namespace

bool read_primitive(const tinygltf::Model& model, size_t mesh_index, size_t prim_index,
                    std::vector<Vertex>& vertices, std::vector<uint32_t>& indices, bool& skip,
                    std::string& message) {
    AccessorReader reader(model);
    const bool ok = reader.primitive(mesh_index, prim_index, vertices, indices, skip);
    if (!ok) message = std::move(reader.message);
    return ok;
}

} // namespace shroud::scene::gltf
