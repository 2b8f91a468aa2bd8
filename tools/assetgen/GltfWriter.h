// A minimal glTF 2.0 writer: meshes of triangle-list primitives (POSITION, NORMAL, indices) with
// pbrMetallicRoughness materials, one node per mesh, written as .glb, as .gltf with an embedded
// data: URI buffer, or as .gltf with a .bin file next to it. The JSON is written by hand with fixed
// number formatting, so the same document always gives the same bytes.
#pragma once

#include "Mesh.h"

#include <string>
#include <vector>

namespace shroud::assetgen {

struct Material {
    std::string name;
    glm::dvec4 base_color{0.8, 0.8, 0.8, 1.0}; // linear RGBA
    double metallic = 0.0;
    double roughness = 0.8;
    double specular = 1.0; // KHR_materials_specular specularFactor, written when not 1
};

struct Primitive {
    MeshBuf mesh;
    int material = 0; // index into Document::materials
};

struct MeshDesc {
    std::string name;
    std::vector<Primitive> primitives;
};

struct Document {
    std::vector<Material> materials;
    std::vector<MeshDesc> meshes; // each gets one root node of the same name, identity transform
};

enum class Container { glb, gltf_embedded, gltf_external_bin };

// Writes `doc` to `folder`/`stem`.glb or .gltf (and `stem`.bin). Positions are rounded to 1/4096
// of a unit so that the bytes do not depend on the last bit of the platform's sin/cos.
bool write_gltf(const Document& doc, const std::string& folder, const std::string& stem, Container container,
                std::string* error);

} // namespace shroud::assetgen
