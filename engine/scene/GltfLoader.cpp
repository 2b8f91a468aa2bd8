// glTF parsing is tinygltf's (Debian's compiled libtinygltf); everything it hands back is validated
// before one byte of a buffer is read. This file loads a model and builds the scene from it: the node
// hierarchy, transforms, materials and instances. tinygltf reaches the file system only through the
// callbacks of GltfFiles.cpp, which confine it to the model's folder; GltfAccessors.cpp reads the
// meshes' primitives.
#include "engine/scene/GltfLoader.h"

#include "engine/scene/Finite.h"
#include "engine/scene/GltfAccessors.h"
#include "engine/scene/GltfFiles.h"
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
#include <utility>
#include <vector>

namespace shroud::scene {
namespace {

namespace fs = std::filesystem;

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

struct Converter : gltf::ModelReader {
    using ModelReader::ModelReader;

    // The material's base colour and specular weight into `out` (Instance's defaults without one).
    bool material(int material, Instance& out) {
        if (material < 0) {
            return true; // keep Instance's defaults
        }
        if (static_cast<size_t>(material) >= model.materials.size()) {
            return fail("material " + std::to_string(material) + " does not exist (the file has " +
                        std::to_string(model.materials.size()) + ")");
        }
        const tinygltf::Material& m = model.materials[static_cast<size_t>(material)];
        const std::vector<double>& f = m.pbrMetallicRoughness.baseColorFactor;
        if (f.size() != 4 || !all_finite(f)) {
            return fail("material " + std::to_string(material) +
                        " has a baseColorFactor that is not 4 finite numbers");
        }
        out.base_color = glm::clamp(glm::vec4(static_cast<float>(f[0]), static_cast<float>(f[1]),
                                              static_cast<float>(f[2]), static_cast<float>(f[3])),
                                    0.0f, 1.0f);
        const auto specular = m.extensions.find("KHR_materials_specular");
        if (specular != m.extensions.end() && specular->second.Has("specularFactor")) {
            const tinygltf::Value& factor = specular->second.Get("specularFactor");
            const double v = factor.IsNumber() ? factor.GetNumberAsDouble() : -1.0;
            if (!std::isfinite(v) || v < 0.0 || v > 1.0) {
                return fail("material " + std::to_string(material) +
                            " has a KHR_materials_specular specularFactor that is not a number from 0 to 1");
            }
            out.specular = static_cast<float>(v);
        }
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
                if (!gltf::read_primitive(model, m, p, vertices, indices, skip, message)) {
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
                    name += '#'; // not "#" + std::to_string(p), on which GCC 12 misfires -Wrestrict
                    name += std::to_string(p);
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
                    if (!material(mesh.primitives[p].material, instance)) {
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

// On failure sets `message`, and `location` (":line:column") when the problem has one in the JSON.
bool load(const std::string& path, SceneData& out, std::string& message, std::string& location) {
    std::vector<unsigned char> bytes;
    std::string why;
    if (!gltf::read_file(path, bytes, why)) {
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
    gltf::FsState state;
    state.root = folder;
    state.base = folder.string();

    tinygltf::TinyGLTF loader;
    gltf::install_file_callbacks(loader, state);
    tinygltf::Model model;
    std::string err;
    std::string warn;
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    // The JSON text: the whole file, or a .glb's first chunk.
    std::string_view json(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (binary && !gltf::glb_json_chunk(bytes, json, message)) {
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
    Converter converter(model);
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
