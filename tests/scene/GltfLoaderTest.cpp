// Round trips: small valid glTF files written by the test, loaded back.
#include "GltfTestUtil.h"

#include "engine/scene/GltfLoader.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace shroud::scene {
namespace {

using namespace test;

// Two meshes and a four-node hierarchy:
//   node 0: translation (10,0,0), children 1, 2
//   node 1: scale 2, mesh 0 "quad" (4 vertices, uvs, uint8 indices, no normals, material 0)
//   node 2: matrix = translate (0,5,0), mesh 1 "tri" (normals, uint32 indices, no material), child 3
//   node 3: rotation 90 degrees about Y, mesh 0
struct Model {
    std::vector<uint8_t> bin;
    std::string json; // buffer 0 without uri; insert one with buffer_uri()
};

Model hierarchy_model() {
    Model m;
    const float quad_pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const float quad_uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    const uint8_t quad_idx[8] = {0, 1, 2, 0, 2, 3, 0, 0}; // 6 used, 2 padding
    const float tri_pos[9] = {0, 0, 0, 0, 0, -1, 1, 0, 0};
    const float tri_nrm[9] = {0, 1, 0, 0, 1, 0, 0, 1, 0};
    const uint32_t tri_idx[3] = {0, 1, 2};
    for (float v : quad_pos) append(m.bin, v);   // 0
    for (float v : quad_uv) append(m.bin, v);    // 48
    for (uint8_t v : quad_idx) append(m.bin, v); // 80
    for (float v : tri_pos) append(m.bin, v);    // 88
    for (float v : tri_nrm) append(m.bin, v);    // 124
    for (uint32_t v : tri_idx) append(m.bin, v); // 160 .. 172
    m.json = R"({
  "asset": {"version": "2.0", "generator": "shroud scene tests"},
  "buffers": [{"byteLength": 172 URI}],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 48},
    {"buffer": 0, "byteOffset": 48, "byteLength": 32},
    {"buffer": 0, "byteOffset": 80, "byteLength": 6},
    {"buffer": 0, "byteOffset": 88, "byteLength": 36},
    {"buffer": 0, "byteOffset": 124, "byteLength": 36},
    {"buffer": 0, "byteOffset": 160, "byteLength": 12}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
    {"bufferView": 2, "componentType": 5121, "count": 6, "type": "SCALAR"},
    {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 4, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 5, "componentType": 5125, "count": 3, "type": "SCALAR"}
  ],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 0.75, 1.0]}}],
  "meshes": [
    {"name": "quad", "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]},
    {"name": "tri", "primitives": [{"attributes": {"POSITION": 3, "NORMAL": 4}, "indices": 5}]}
  ],
  "nodes": [
    {"translation": [10, 0, 0], "children": [1, 2]},
    {"scale": [2, 2, 2], "mesh": 0},
    {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,5,0,1], "mesh": 1, "children": [3]},
    {"rotation": [0, 0.70710678, 0, 0.70710678], "mesh": 0}
  ],
  "scenes": [{"nodes": [0]}],
  "scene": 0
})";
    return m;
}

std::string with_uri(const std::string& json, const std::string& uri) {
    return replace(json, " URI", uri.empty() ? "" : ", \"uri\": \"" + uri + "\"");
}

void expect_mat_near(const glm::mat4& a, const glm::mat4& b) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_NEAR(a[c][r], b[c][r], 1e-5f) << "column " << c << " row " << r;
        }
    }
}

void expect_hierarchy(const SceneData& s) {
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[0].name, "quad");
    EXPECT_EQ(s.meshes[1].name, "tri");
    EXPECT_EQ(s.meshes[0].index_count, 6u);
    EXPECT_EQ(s.meshes[1].index_count, 3u);
    ASSERT_EQ(s.vertices.size(), 7u);
    ASSERT_EQ(s.indices.size(), 9u);
    // Positions and indices, re-based per mesh.
    EXPECT_EQ(s.vertices[2].position, glm::vec3(1, 1, 0));
    EXPECT_EQ(s.vertices[2].uv, glm::vec2(1, 0));
    EXPECT_EQ(s.vertices[4 + 1].position, glm::vec3(0, 0, -1));
    const std::vector<uint32_t> expected_indices = {0, 1, 2, 0, 2, 3, 0, 1, 2};
    EXPECT_EQ(s.indices, expected_indices);
    EXPECT_EQ(s.meshes[1].first_index, 6u);
    EXPECT_EQ(s.meshes[1].vertex_offset, 4);
    // Computed normals of the counter-clockwise quad face +Z; the file's normals are kept.
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(s.vertices[i].normal.z, 1.0f, 1e-6f);
    }
    EXPECT_EQ(s.vertices[4].normal, glm::vec3(0, 1, 0));
    // One instance per node with a mesh, in depth-first order, with world transforms.
    ASSERT_EQ(s.instances.size(), 3u);
    const glm::mat4 root = glm::translate(glm::mat4(1.0f), {10, 0, 0});
    EXPECT_EQ(s.instances[0].mesh, 0u);
    expect_mat_near(s.instances[0].model, glm::scale(root, glm::vec3(2.0f)));
    EXPECT_EQ(s.instances[1].mesh, 1u);
    const glm::mat4 node2 = glm::translate(root, {0, 5, 0});
    expect_mat_near(s.instances[1].model, node2);
    EXPECT_EQ(s.instances[2].mesh, 0u);
    expect_mat_near(s.instances[2].model, glm::rotate(node2, glm::radians(90.0f), glm::vec3(0, 1, 0)));
    // Base colour from the material; the default where a primitive has none.
    EXPECT_EQ(s.instances[0].base_color, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    EXPECT_EQ(s.instances[1].base_color, Instance{}.base_color);
}

// Writes `bytes` (a .gltf's text or a .glb's bytes) to `path`, loads it into an empty scene and
// expects hierarchy_model()'s contents.
template <class Bytes>
void expect_hierarchy_loads(const std::string& path, const Bytes& bytes) {
    write_file(path, bytes);
    SceneData s;
    ASSERT_TRUE(loads(path, s));
    expect_hierarchy(s);
}

TEST(GltfLoader, GltfWithDataUri) {
    TempDir dir;
    const Model m = hierarchy_model();
    expect_hierarchy_loads(dir.file("model.gltf"), with_uri(m.json, data_uri(m.bin)));
}

TEST(GltfLoader, Glb) {
    TempDir dir;
    const Model m = hierarchy_model();
    expect_hierarchy_loads(dir.file("model.glb"), make_glb(with_uri(m.json, ""), m.bin));
}

TEST(GltfLoader, ExternalBufferInsideTheFolder) {
    TempDir dir;
    const Model m = hierarchy_model();
    std::filesystem::create_directories(dir.path() / "data");
    write_file(dir.file("data/model.bin"), m.bin);
    for (const char* uri : {"data/model.bin", "./data/../data/model.bin", "data%2Fmodel.bin"}) {
        SCOPED_TRACE(uri);
        expect_hierarchy_loads(dir.file("model.gltf"), with_uri(m.json, uri));
    }
}

TEST(GltfLoader, AppendsToExistingScene) {
    TempDir dir;
    const Model m = hierarchy_model();
    const std::string path = dir.file("model.glb");
    write_file(path, make_glb(with_uri(m.json, ""), m.bin));
    SceneData s;
    s.camera.position = {1, 2, 3};
    ASSERT_TRUE(loads(path, s));
    ASSERT_TRUE(loads(path, s));
    ASSERT_EQ(s.meshes.size(), 4u);
    EXPECT_EQ(s.meshes[2].first_index, 9u);
    EXPECT_EQ(s.meshes[2].vertex_offset, 7);
    ASSERT_EQ(s.instances.size(), 6u);
    EXPECT_EQ(s.instances[3].mesh, 2u);
    EXPECT_EQ(s.instances[4].mesh, 3u);
    EXPECT_EQ(s.camera.position, glm::dvec3(1, 2, 3)); // untouched
}

// triangle_gltf() with a second float VEC3 attribute of the triangle, 3 elements at byte 44 of the
// buffer (accessor 2).
std::string with_vec3_attribute(std::string json, const std::string& attribute) {
    json = replace(
        json, R"({"buffer": 0, "byteOffset": 36, "byteLength": 6})",
        R"({"buffer": 0, "byteOffset": 36, "byteLength": 6}, {"buffer": 0, "byteOffset": 44, "byteLength": 36})");
    json = replace(
        json, R"({"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"})",
        R"({"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}, {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3"})");
    return replace(json, R"("POSITION": 0})", R"("POSITION": 0, ")" + attribute + R"(": 2})");
}

TEST(GltfLoader, NonFiniteNormalsAreKept) {
    TempDir dir;
    std::vector<uint8_t> bin = triangle_bytes();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (float v : {nan, 0.0f, 0.0f, 0.0f, inf, 0.0f, 0.0f, 0.0f, 0.0f}) {
        append(bin, v); // 44 .. 80
    }
    std::string json = triangle_gltf(data_uri(bin), bin.size());
    json = with_vec3_attribute(json, "NORMAL");
    const std::string path = dir.file("normals.gltf");
    write_file(path, json);
    SceneData s;
    ASSERT_TRUE(loads(path, s));
    ASSERT_EQ(s.vertices.size(), 3u);
    EXPECT_TRUE(std::isnan(s.vertices[0].normal.x));
    EXPECT_TRUE(std::isinf(s.vertices[1].normal.y));
    EXPECT_EQ(s.vertices[2].normal, glm::vec3(0.0f));
}

// COLOR_0 as floats (VEC3: alpha 1), linear and clamped, and KHR_materials_specular's factor per
// material; without either, white vertices and a specular weight of 1.
TEST(GltfLoader, VertexColoursAndSpecularFactor) {
    TempDir dir;
    std::vector<uint8_t> bin = triangle_bytes();
    for (float v : {0.5f, 0.25f, 1.0f, 2.0f, -1.0f, 0.0f, 0.0f, 0.0f, 0.0f}) append(bin, v); // 44 .. 80
    std::string json = triangle_gltf(data_uri(bin), bin.size());
    json = with_vec3_attribute(json, "COLOR_0");
    json = replace(json, R"("baseColorFactor": [0.25, 0.5, 0.75, 1.0]})",
                   R"("baseColorFactor": [0.25, 0.5, 0.75, 1.0]}, "extensions": {"KHR_materials_specular": {"specularFactor": 0.125}})");
    const std::string path = dir.file("coloured.gltf");
    write_file(path, json);
    SceneData s;
    ASSERT_TRUE(loads(path, s));
    ASSERT_EQ(s.vertices.size(), 3u);
    EXPECT_EQ(s.vertices[0].color, glm::u8vec4(128, 64, 255, 255));
    EXPECT_EQ(s.vertices[1].color, glm::u8vec4(255, 0, 0, 255)); // 2 and -1 clamped
    EXPECT_EQ(s.vertices[2].color, glm::u8vec4(0, 0, 0, 255));
    ASSERT_EQ(s.instances.size(), 1u);
    EXPECT_FLOAT_EQ(s.instances[0].specular, 0.125f);
    EXPECT_EQ(s.instances[0].base_color, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));

    const std::string plain = dir.file("plain.gltf");
    write_file(plain, triangle_gltf(data_uri(triangle_bytes()), 44));
    SceneData p;
    ASSERT_TRUE(loads(plain, p));
    for (const Vertex& v : p.vertices) EXPECT_EQ(v.color, glm::u8vec4(255));
    EXPECT_FLOAT_EQ(p.instances[0].specular, 1.0f);
}

TEST(GltfLoader, SkipsNonTrianglePrimitivesAndLoadsRootsWithoutScenes) {
    TempDir dir;
    const std::vector<uint8_t> bin = triangle_bytes();
    std::string json = triangle_gltf(data_uri(bin));
    json = replace(json, R"("indices": 1, "material": 0}]})",
                   R"("indices": 1, "material": 0}, {"attributes": {"POSITION": 0}, "mode": 1}]})");
    json = replace(json, R"("nodes": [{"mesh": 0}],)",
                   R"("nodes": [{"mesh": 0}, {"mesh": 0, "translation": [0, 3, 0]}],)");
    json = replace(json, R"("scenes": [{"nodes": [0]}],
  "scene": 0)",
                   R"("extras": {})");
    const std::string path = dir.file("lines.gltf");
    write_file(path, json);
    SceneData s;
    ASSERT_TRUE(loads(path, s));
    ASSERT_EQ(s.meshes.size(), 1u); // the line primitive is skipped
    EXPECT_EQ(s.meshes[0].name, "rock#0");
    ASSERT_EQ(s.instances.size(), 2u); // both root nodes
    EXPECT_EQ(s.instances[1].model[3], glm::vec4(0, 3, 0, 1));
}

} // namespace
} // namespace shroud::scene
