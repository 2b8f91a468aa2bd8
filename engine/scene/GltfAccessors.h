// Reading a mesh primitive of a glTF model: every accessor it uses is validated against its buffer
// view and buffer, and the types its attribute allows, before one byte is read. Internal to the glTF
// loader (GltfLoader.cpp), with the base of both files' readers.
#pragma once

#include "engine/scene/Scene.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tinygltf {
class Model;
}

namespace shroud::scene::gltf {

// What the readers of a model (here and in GltfLoader.cpp) share: the model, and the message of the
// problem they stop at, which `return fail("...");` sets.
struct ModelReader {
    explicit ModelReader(const tinygltf::Model& m) : model(m) {}

    const tinygltf::Model& model;
    std::string message; // set by fail()

    bool fail(std::string what) {
        message = std::move(what);
        return false;
    }
};

// Primitive `prim_index` of mesh `mesh_index` into vertices + indices (normals computed when the file
// has none); `skip` is set for non-triangle primitives. On failure returns false and sets `message`.
bool read_primitive(const tinygltf::Model& model, size_t mesh_index, size_t prim_index,
                    std::vector<Vertex>& vertices, std::vector<uint32_t>& indices, bool& skip,
                    std::string& message);

} // namespace shroud::scene::gltf
