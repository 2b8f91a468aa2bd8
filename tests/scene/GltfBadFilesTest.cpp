// Adversarial glTF files, written by the tests: each must fail with one message that names the file
// and the problem, leave the scene untouched, never crash and never read out of bounds (run these
// under AddressSanitizer too). Nothing in a uri may be executed or expanded.
#include "GltfTestUtil.h"

#include "engine/scene/GltfLoader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <unistd.h>

namespace shroud::scene {
namespace {

using namespace test;

// Loads `path` into a scene that already holds one mesh and expects failure with a message that
// starts with "<path>: error: " (or "<path>:<line>:<column>: error: " for a problem in the JSON) and
// contains every one of `needles`.
void expect_fails(const std::string& path, std::initializer_list<std::string> needles) {
    SceneData s;
    s.add_mesh("existing", {Vertex{}, Vertex{}, Vertex{}}, {0, 1, 2});
    s.instances.push_back({});
    std::string error;
    const bool ok = load_gltf(path, s, &error);
    EXPECT_FALSE(ok) << path << " loaded";
    ASSERT_EQ(error.rfind(path, 0), 0u) << error;
    EXPECT_TRUE(
        std::regex_search(error.substr(path.size()), std::regex("^(:[1-9][0-9]*:[1-9][0-9]*)?: error: ")))
        << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
    for (const std::string& needle : needles) {
        EXPECT_NE(error.find(needle), std::string::npos) << "'" << needle << "' not in: " << error;
    }
    EXPECT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.vertices.size(), 3u);
    EXPECT_EQ(s.instances.size(), 1u);
    std::cout << "  " << error << "\n";
}

// Writes triangle_gltf() with its buffer as a data: URI after `edit`, and expects failure.
template <class Edit>
void expect_gltf_fails(const TempDir& dir, const std::string& name, std::vector<uint8_t> bin, Edit edit,
                       std::initializer_list<std::string> needles) {
    const std::string path = dir.file(name);
    write_file(path, edit(triangle_gltf(data_uri(bin), bin.size())));
    expect_fails(path, needles);
}

// The same for triangle_gltf() with `from` replaced by `to`.
void expect_gltf_fails(const TempDir& dir, const std::string& name, const std::string& from,
                       const std::string& to, std::initializer_list<std::string> needles) {
    expect_gltf_fails(
        dir, name, triangle_bytes(), [&](const std::string& json) { return replace(json, from, to); },
        needles);
}

// triangle_gltf()'s node list, which many tests replace.
const std::string kNodes = R"("nodes": [{"mesh": 0}])";

std::string same(std::string json) {
    return json;
}

TEST(GltfBadFiles, ValidBaselineLoads) {
    TempDir dir;
    const std::vector<uint8_t> bin = triangle_bytes();
    const std::string path = dir.file("ok.gltf");
    write_file(path, triangle_gltf(data_uri(bin)));
    SceneData s;
    ASSERT_TRUE(loads(path, s));
    EXPECT_EQ(s.instances.size(), 1u);
    EXPECT_EQ(s.instances[0].base_color, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
}

TEST(GltfBadFiles, IndexOutOfRange) {
    TempDir dir;
    expect_gltf_fails(
        dir, "index.gltf", triangle_bytes(0.0f, 7), same,
        {"index.gltf", "accessor 1 (indices of mesh 'rock')", "index 7", "out of range", "3 vertices"});
}

TEST(GltfBadFiles, AccessorPastItsBufferView) {
    TempDir dir;
    expect_gltf_fails(dir, "count.gltf", R"("componentType": 5126, "count": 3)",
                      R"("componentType": 5126, "count": 4)",
                      {"accessor 0 (POSITION of mesh 'rock') reads past the end of buffer view 0"});
    expect_gltf_fails(dir, "offset.gltf", R"({"bufferView": 0, )", R"({"bufferView": 0, "byteOffset": 4, )",
                      {"accessor 0 (POSITION of mesh 'rock') reads past the end of buffer view 0"});
    expect_gltf_fails(dir, "huge.gltf", R"("componentType": 5126, "count": 3)",
                      R"("componentType": 5126, "count": 4611686018427387904)", {"huge.gltf"});
}

TEST(GltfBadFiles, BufferViewPastItsBuffer) {
    TempDir dir;
    expect_gltf_fails(dir, "view.gltf", R"("byteOffset": 36, "byteLength": 6)",
                      R"("byteOffset": 36, "byteLength": 600)",
                      {"buffer view 1", "reads past the end of buffer 0"});
    expect_gltf_fails(dir, "view-offset.gltf", R"("byteOffset": 36, "byteLength": 6)",
                      R"("byteOffset": 18446744073709551610, "byteLength": 6)", {"view-offset.gltf"});
    expect_gltf_fails(dir, "no-view.gltf", R"({"bufferView": 0, )", R"({"bufferView": 9, )",
                      {"buffer view 9", "does not exist"});
    expect_gltf_fails(dir, "stride.gltf", R"("byteOffset": 0, "byteLength": 36})",
                      R"("byteOffset": 0, "byteLength": 36, "byteStride": 16})",
                      {"accessor 0 (POSITION of mesh 'rock') reads past the end of buffer view 0"});
}

TEST(GltfBadFiles, WrongTypes) {
    TempDir dir;
    expect_gltf_fails(
        dir, "ushort-positions.gltf", R"("componentType": 5126, "count": 3, "type": "VEC3")",
        R"("componentType": 5123, "count": 3, "type": "VEC3")",
        {"accessor 0 (POSITION of mesh 'rock')", "component type unsigned short", "expected float"});
    expect_gltf_fails(dir, "vec2-positions.gltf", R"("count": 3, "type": "VEC3")",
                      R"("count": 3, "type": "VEC2")",
                      {"accessor 0 (POSITION of mesh 'rock') has type VEC2, expected VEC3"});
    expect_gltf_fails(dir, "float-indices.gltf", R"("componentType": 5123, "count": 3, "type": "SCALAR")",
                      R"("componentType": 5126, "count": 1, "type": "SCALAR")",
                      {"indices of mesh 'rock'", "component type float"});
    expect_gltf_fails(dir, "no-position.gltf", R"("POSITION": 0)", R"("NORMAL": 0)",
                      {"primitive 0 of mesh 'rock' has no POSITION attribute"});
    expect_gltf_fails(dir, "two-indices.gltf", R"("componentType": 5123, "count": 3)",
                      R"("componentType": 5123, "count": 2)", {"not a multiple of 3"});
    expect_gltf_fails(dir, "material.gltf", R"("material": 0)", R"("material": 5)",
                      {"material 5 does not exist"});
}

// COLOR_0 as the loader reads it: VEC3 or VEC4, float or normalised integers, one per vertex.
TEST(GltfBadFiles, VertexColours) {
    TempDir dir;
    // triangle_bytes() then 3 VEC4 unsigned-byte colours at offset 44.
    std::vector<uint8_t> bin = triangle_bytes();
    for (uint8_t v : {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255}) append(bin, v);
    const auto with_colors = [](std::string accessor) {
        return [accessor](const std::string& json) {
            std::string out = replace(json, R"({"buffer": 0, "byteOffset": 36, "byteLength": 6})",
                                      R"({"buffer": 0, "byteOffset": 36, "byteLength": 6}, {"buffer": 0, "byteOffset": 44, "byteLength": 12})");
            out = replace(out, R"({"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"})",
                          R"({"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}, )" + accessor);
            return replace(out, R"("POSITION": 0})", R"("POSITION": 0, "COLOR_0": 2})");
        };
    };
    expect_gltf_fails(dir, "colour-not-normalized.gltf", bin,
                      with_colors(R"({"bufferView": 2, "componentType": 5121, "count": 3, "type": "VEC4"})"),
                      {"accessor 2 (COLOR_0 of mesh 'rock') has integer components that are not normalized"});
    expect_gltf_fails(dir, "colour-count.gltf", bin,
                      with_colors(R"({"bufferView": 2, "componentType": 5121, "normalized": true, "count": 2, "type": "VEC4"})"),
                      {"accessor 2 (COLOR_0 of mesh 'rock') has 2 elements but POSITION has 3"});
    expect_gltf_fails(dir, "colour-vec2.gltf", bin,
                      with_colors(R"({"bufferView": 2, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC2"})"),
                      {"accessor 2 (COLOR_0 of mesh 'rock') has type VEC2, expected VEC3 or VEC4"});
    // The same accessor, valid, loads red, green and blue vertices.
    const std::string path = dir.file("colours.gltf");
    write_file(path, with_colors(R"({"bufferView": 2, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC4"})")(
                         triangle_gltf(data_uri(bin), bin.size())));
    SceneData s;
    ASSERT_TRUE(loads(path, s));
    ASSERT_EQ(s.vertices.size(), 3u);
    EXPECT_EQ(s.vertices[0].color, glm::u8vec4(255, 0, 0, 255));
    EXPECT_EQ(s.vertices[1].color, glm::u8vec4(0, 255, 0, 255));
    EXPECT_EQ(s.vertices[2].color, glm::u8vec4(0, 0, 255, 255));
}

TEST(GltfBadFiles, NonFinitePositions) {
    TempDir dir;
    expect_gltf_fails(dir, "inf.gltf", triangle_bytes(std::numeric_limits<float>::infinity()), same,
                      {"accessor 0 (POSITION of mesh 'rock') has a non-finite position at element 0"});
    expect_gltf_fails(dir, "nan.gltf", triangle_bytes(std::numeric_limits<float>::quiet_NaN()), same,
                      {"non-finite position"});
}

TEST(GltfBadFiles, NonFiniteOrHugeTransforms) {
    TempDir dir;
    expect_gltf_fails(dir, "matrix.gltf", kNodes,
                      R"("nodes": [{"mesh": 0, "matrix": [1e39,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}])",
                      {"node 0 has a matrix out of float range"});
    expect_gltf_fails(dir, "short-matrix.gltf", kNodes, R"("nodes": [{"mesh": 0, "matrix": [1,0,0]}])",
                      {"nodes[0].matrix: expected an array of 16 numbers, found an array of 3"});
    expect_gltf_fails(dir, "quat.gltf", kNodes, R"("nodes": [{"mesh": 0, "rotation": [0,0,0,0]}])",
                      {"node 0 has a zero-length rotation quaternion"});
    // Each scale is finite, their product overflows float.
    expect_gltf_fails(
        dir, "product.gltf", kNodes,
        R"("nodes": [{"scale": [1e20, 1e20, 1e20], "children": [1]}, {"mesh": 0, "scale": [1e20, 1e20, 1e20]}])",
        {"node 1 has a world transform out of float range"});
}

TEST(GltfBadFiles, NodeCycles) {
    TempDir dir;
    // Node 0 child of 1 and 1 child of 0, no scene: neither is a root.
    expect_gltf_fails(dir, "cycle.gltf", triangle_bytes(),
                      [](std::string j) {
                          j = replace(j, kNodes,
                                      R"("nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}])");
                          return replace(j, R"("scenes": [{"nodes": [0]}],
  "scene": 0)",
                                         R"("extras": {})");
                      },
                      {"cycle.gltf", "part of a cycle", "0 -> 1", "1 -> 0"});
    // The same with a scene that lists node 0.
    expect_gltf_fails(dir, "cycle-scene.gltf", kNodes,
                      R"("nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}])", {"cycle"});
    expect_gltf_fails(dir, "self.gltf", kNodes, R"("nodes": [{"mesh": 0, "children": [0]}])",
                      {"node 0 is its own child"});
    expect_gltf_fails(
        dir, "two-parents.gltf", triangle_bytes(),
        [](std::string j) {
            j = replace(j, kNodes, R"("nodes": [{"children": [2]}, {"children": [2]}, {"mesh": 0}])");
            return replace(j, R"("scenes": [{"nodes": [0]}])", R"("scenes": [{"nodes": [0, 1]}])");
        },
        {"node 2 has more than one parent"});
    expect_gltf_fails(dir, "child-range.gltf", kNodes, R"("nodes": [{"mesh": 0, "children": [42]}])",
                      {"node 0 has child 42, which does not exist"});
    expect_gltf_fails(dir, "scene-range.gltf", R"("scenes": [{"nodes": [0]}])",
                      R"("scenes": [{"nodes": [3]}])", {"scene 0 lists node 3, which does not exist"});
    expect_gltf_fails(dir, "mesh-range.gltf", kNodes, R"("nodes": [{"mesh": 7}])",
                      {"node 0 refers to mesh 7, which does not exist"});
}

TEST(GltfBadFiles, DeepHierarchy) {
    TempDir dir;
    std::string nodes;
    for (int i = 0; i < 70; ++i) {
        nodes += (i ? ", " : "") +
                 std::string(i < 69 ? R"({"mesh": 0, "children": [)" + std::to_string(i + 1) + "]}"
                                    : R"({"mesh": 0})");
    }
    expect_gltf_fails(dir, "deep.gltf", triangle_bytes(),
                      [&](std::string j) { return replace(j, kNodes, R"("nodes": [)" + nodes + "]"); },
                      {"nested 65 levels deep", "at most 64"});
    // 64 levels load.
    nodes.clear();
    for (int i = 0; i < 64; ++i) {
        nodes += (i ? ", " : "") +
                 std::string(i < 63 ? R"({"mesh": 0, "children": [)" + std::to_string(i + 1) + "]}"
                                    : R"({"mesh": 0})");
    }
    const std::vector<uint8_t> bin = triangle_bytes();
    const std::string path = dir.file("deep64.gltf");
    write_file(path, replace(triangle_gltf(data_uri(bin)), kNodes, R"("nodes": [)" + nodes + "]"));
    SceneData s;
    EXPECT_TRUE(loads(path, s));
    EXPECT_EQ(s.instances.size(), 64u);
}

TEST(GltfBadFiles, MissingBufferFile) {
    TempDir dir;
    const std::string path = dir.file("missing.gltf");
    write_file(path, triangle_gltf("missing.bin"));
    expect_fails(path, {"buffer uri 'missing.bin' names no file in the model's folder"});
}

TEST(GltfBadFiles, BufferFileOfTheWrongSize) {
    TempDir dir;
    write_file(dir.file("short.bin"), std::vector<uint8_t>(10, 0));
    const std::string path = dir.file("short.gltf");
    write_file(path, triangle_gltf("short.bin"));
    expect_fails(path, {"short.gltf", "short.bin"});
    // A data: URI whose length disagrees with byteLength.
    const std::string path2 = dir.file("short-data.gltf");
    write_file(path2, triangle_gltf(data_uri(std::vector<uint8_t>(10, 0)), 44));
    expect_fails(path2, {"short-data.gltf"});
}

TEST(GltfBadFiles, AbsoluteUri) {
    TempDir dir;
    // A real file of the right size elsewhere: it must not be read.
    const std::string outside = (dir.path() / "elsewhere.bin").string();
    write_file(outside, triangle_bytes());
    std::filesystem::create_directories(dir.path() / "model");
    const std::string path = dir.file("model/absolute.gltf");
    write_file(path, triangle_gltf(outside));
    expect_fails(path, {"absolute path"});
    const std::string path2 = dir.file("model/file-scheme.gltf");
    write_file(path2, triangle_gltf("file://" + outside));
    expect_fails(path2, {"file-scheme.gltf"});
}

TEST(GltfBadFiles, UriEscapingTheFolder) {
    TempDir dir;
    write_file(dir.file("outside.bin"), triangle_bytes());
    std::filesystem::create_directories(dir.path() / "model" / "sub");
    for (const char* uri :
         {"../outside.bin", "sub/../../outside.bin", "%2E%2E/outside.bin", "./../outside.bin"}) {
        SCOPED_TRACE(uri);
        const std::string path = dir.file("model/escape.gltf");
        write_file(path, triangle_gltf(uri));
        expect_fails(path, {"leaves the model's folder"});
    }
    // A symbolic link inside the folder that points outside it.
    std::filesystem::create_symlink(dir.path() / "outside.bin", dir.path() / "model" / "link.bin");
    const std::string path = dir.file("model/link.gltf");
    write_file(path, triangle_gltf("link.bin"));
    expect_fails(path, {"resolves to a file outside the model's folder"});
}

TEST(GltfBadFiles, UrisAreNeverExecuted) {
    TempDir dir;
    const std::filesystem::path old_cwd = std::filesystem::current_path();
    std::filesystem::current_path(dir.path()); // a command would create "pwned" here or in the model's folder
    std::filesystem::create_directories(dir.path() / "model");
    for (const char* uri :
         {"$(touch pwned).bin", "`touch pwned`.bin", "$(touch ${HOME}/pwned).bin", "~/x.bin; touch pwned"}) {
        SCOPED_TRACE(uri);
        const std::string path = (dir.path() / "model" / "shell.gltf").string();
        write_file(path, triangle_gltf(uri));
        SceneData s;
        std::string error;
        EXPECT_FALSE(load_gltf(path, s, &error));
        ASSERT_EQ(error.rfind(path, 0), 0u) << error;
        EXPECT_TRUE(
            std::regex_search(error.substr(path.size()), std::regex("^(:[1-9][0-9]*:[1-9][0-9]*)?: error: ")))
            << error;
        EXPECT_FALSE(std::filesystem::exists(dir.path() / "pwned"));
        EXPECT_FALSE(std::filesystem::exists(dir.path() / "model" / "pwned"));
    }
    // A file literally named like the command is read as data, nothing more.
    write_file((dir.path() / "model" / "$(touch pwned).bin").string(), triangle_bytes());
    const std::string path = (dir.path() / "model" / "literal.gltf").string();
    write_file(path, triangle_gltf("$(touch pwned).bin"));
    SceneData s;
    EXPECT_TRUE(loads(path, s));
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "pwned"));
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "model" / "pwned"));
    std::filesystem::current_path(old_cwd);
}

TEST(GltfBadFiles, NotGltfAtAll) {
    TempDir dir;
    write_file(dir.file("empty.gltf"), std::string());
    expect_fails(dir.file("empty.gltf"), {"empty"});
    write_file(dir.file("text.gltf"), std::string("hello, I am not JSON"));
    expect_fails(dir.file("text.gltf"), {"text.gltf"});
    write_file(dir.file("broken.gltf"), std::string("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {"));
    expect_fails(dir.file("broken.gltf"), {"broken.gltf"});
    write_file(dir.file("array.gltf"), std::string("[1, 2, 3]"));
    expect_fails(dir.file("array.gltf"), {"array.gltf"});
    write_file(dir.file("binary.gltf"), std::string("\x00\x01\x02\xff\xfe", 5));
    expect_fails(dir.file("binary.gltf"), {"binary.gltf"});
    expect_fails(dir.file("does-not-exist.gltf"), {"file not found"});
    expect_fails(dir.path().string(), {"not a regular file"});
}

TEST(GltfBadFiles, DeeplyNestedJson) {
    TempDir dir;
    // Deep enough to exhaust a recursive parser's stack: refused before any parsing.
    write_file(dir.file("deep-array.gltf"), std::string(1000000, '[') + std::string(1000000, ']'));
    expect_fails(dir.file("deep-array.gltf"), {"nested more than 128 levels"});
    const std::vector<uint8_t> bin = triangle_bytes();
    std::string extras;
    for (int i = 0; i < 200; ++i) {
        extras += "{\"a\": ";
    }
    extras += "1" + std::string(200, '}');
    const std::string json =
        replace(triangle_gltf(data_uri(bin)), R"("scene": 0)", R"("scene": 0, "extras": )" + extras);
    write_file(dir.file("deep-extras.gltf"), json);
    expect_fails(dir.file("deep-extras.gltf"), {"nested more than 128 levels"});
    write_file(
        dir.file("deep.glb"),
        make_glb(replace(triangle_gltf(""), R"("scene": 0)", R"("scene": 0, "extras": )" + extras), bin));
    expect_fails(dir.file("deep.glb"), {"deep.glb", "nested more than 128 levels"});
    // Brackets inside strings do not count.
    const std::string quoted = replace(
        triangle_gltf(data_uri(bin)), R"("name": "rock")",
        R"("name": "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\\\"[[[")");
    write_file(dir.file("quoted.gltf"), quoted);
    SceneData s;
    EXPECT_TRUE(loads(dir.file("quoted.gltf"), s));
}

TEST(GltfBadFiles, TruncatedGlb) {
    TempDir dir;
    const std::vector<uint8_t> bin = triangle_bytes();
    const std::vector<uint8_t> glb = make_glb(triangle_gltf(""), bin);
    for (size_t size :
         {size_t{4}, size_t{8}, size_t{12}, size_t{19}, size_t{20}, size_t{40}, glb.size() - 1}) {
        SCOPED_TRACE(size);
        const std::string path = dir.file("truncated.glb");
        write_file(path, std::vector<uint8_t>(glb.begin(), glb.begin() + static_cast<std::ptrdiff_t>(size)));
        expect_fails(path, {"truncated.glb"});
    }
    // Header lengths that lie.
    std::vector<uint8_t> lying = glb;
    lying[8] = 0xff; // total length
    lying[9] = 0xff;
    write_file(dir.file("lying-total.glb"), lying);
    expect_fails(dir.file("lying-total.glb"), {"lying-total.glb"});
    lying = glb;
    lying[12] = 0xf0; // JSON chunk length
    lying[13] = 0xff;
    lying[14] = 0xff;
    write_file(dir.file("lying-chunk.glb"), lying);
    expect_fails(dir.file("lying-chunk.glb"), {"lying-chunk.glb"});
    // A BIN chunk shorter than buffer 0's byteLength.
    write_file(dir.file("short-bin.glb"), make_glb(triangle_gltf("", 400), bin));
    expect_fails(dir.file("short-bin.glb"), {"short-bin.glb"});
    // No BIN chunk at all.
    write_file(dir.file("no-bin.glb"), make_glb(triangle_gltf(""), {}));
    expect_fails(dir.file("no-bin.glb"), {"no-bin.glb"});
}

// tinygltf would read each of these as the field's default, or wrap it: an error here instead, at the
// line and column of the value.
TEST(GltfBadFiles, NumbersAFieldCannotHoldAreErrorsAtTheirPlace) {
    TempDir dir;
    const std::vector<uint8_t> bin = triangle_bytes();
    struct Case {
        std::string from, to, value; // `value` is where the error must point, inside `to`
        std::vector<std::string> needles;
    };
    const std::vector<Case> cases = {
        {kNodes,
         R"("nodes": [{"mesh": 4294967296}])",
         "4294967296",
         {"nodes[0].mesh: expected a whole number from 0 to 2^31-1, found 4294967296"}},
        {kNodes, R"("nodes": [{"mesh": -1}])", "-1", {"nodes[0].mesh", "found -1"}},
        {kNodes, R"("nodes": [{"mesh": 0.5}])", "0.5", {"nodes[0].mesh", "found 0.5"}},
        {kNodes,
         R"("nodes": [{"mesh": 0.0}])",
         "0.0",
         {"nodes[0].mesh", "write a whole number without a decimal point or exponent"}},
        {kNodes,
         R"("nodes": [{"mesh": 0, "mesh": 2}])",
         "\"mesh\": 2",
         {"the key \"mesh\" appears twice in one object"}},
        {kNodes, R"("nodes": [{"mesh": "x"}])", "\"x\"", {"nodes[0].mesh", "found the string \"x\""}},
        {kNodes, R"("nodes": [{"mesh": NaN}])", "NaN", {"not a JSON value"}},
        {kNodes,
         R"("nodes": [{"mesh": 0, "scale": [1, 1e999, 1]}])",
         "1e999",
         {"the number 1e999 is out of range"}},
        {kNodes,
         R"("nodes": [{"mesh": 0, "rotation": [0, 0, 2, 1]}])",
         "2, 1]",
         {"nodes[0].rotation[2]: expected a number from -1 to 1, found 2"}},
        {R"("count": 3, "type": "VEC3")",
         R"("count": "3", "type": "VEC3")",
         "\"3\"",
         {"accessors[0].count: expected a whole number from 1 to 2^53-1"}},
        {R"("count": 3, "type": "VEC3")",
         R"("count": 0, "type": "VEC3")",
         "0, \"type\"",
         {"accessors[0].count", "found 0"}},
        {R"("componentType": 5126, "count": 3)",
         R"("componentType": 5124, "count": 3)",
         "5124",
         {"accessors[0].componentType: expected one of 5120, 5121, 5122, 5123, 5125, 5126, found 5124"}},
        {R"("type": "SCALAR")", R"("type": "scalar")", "\"scalar\"", {"accessors[1].type: expected one of"}},
        {R"({"bufferView": 1, )",
         R"({"bufferView": 1, "normalized": 1, )",
         "1, \"componentType",
         {"accessors[1].normalized: expected true or false, found 1"}},
        {R"("baseColorFactor": [0.25, 0.5, 0.75, 1.0])",
         R"("baseColorFactor": [2, 0.5, 0.75, 1.0])",
         "2, 0.5",
         {"materials[0].pbrMetallicRoughness.baseColorFactor[0]: expected a number from 0 to 1, found 2"}},
        {R"("baseColorFactor": [0.25, 0.5, 0.75, 1.0])",
         R"("baseColorFactor": [0.25, 0.5])",
         "[0.25, 0.5]",
         {"baseColorFactor: expected an array of 4 numbers, found an array of 2"}},
        {R"("indices": 1, "material": 0})",
         R"("indices": 1, "material": 0, "mode": 7})",
         "7}",
         {"meshes[0].primitives[0].mode: expected one of 0, 1, 2, 3, 4, 5, 6, found 7"}},
        {R"("attributes": {"POSITION": 0})",
         R"("attributes": {"POSITION": true})",
         "true",
         {"meshes[0].primitives[0].attributes.POSITION", "found true"}},
        {R"("scenes": [{"nodes": [0]}])",
         R"("scenes": [{"nodes": [0, 2147483648]}])",
         "2147483648",
         {"scenes[0].nodes[1]: expected a whole number from 0 to 2^31-1"}},
        {R"("scene": 0)",
         R"("scene": [0])",
         "[0]",
         {"scene: expected a whole number", "found an array of 1"}},
        {R"("baseColorFactor": [0.25, 0.5, 0.75, 1.0]})",
         R"("baseColorFactor": [0.25, 0.5, 0.75, 1.0]}, "extensions": {"KHR_materials_specular": {"specularFactor": 1.5}})",
         "1.5",
         {"materials[0].extensions.KHR_materials_specular.specularFactor: expected a number from 0 to 1, found 1.5"}},
        {R"({"buffer": 0, "byteOffset": 36, "byteLength": 6})",
         R"({"buffer": 0, "byteOffset": 36})",
         "{\"buffer\": 0, \"byteOffset\": 36}",
         {"bufferViews[1].byteLength is missing"}},
        {R"({"buffer": 0, "byteOffset": 0, "byteLength": 36})",
         R"({"buffer": 0, "byteOffset": 0, "byteLength": 36, "byteStride": 2})",
         "2}",
         {"bufferViews[0].byteStride: expected a whole number from 4 to 252, found 2"}},
    };
    int n = 0;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.to);
        const std::string json = replace(triangle_gltf(data_uri(bin), bin.size()), c.from, c.to);
        const size_t at = json.find(c.value, json.find(c.to));
        ASSERT_NE(at, std::string::npos) << "test bug: '" << c.value << "' not in '" << c.to << "'";
        const size_t line_start = json.rfind('\n', at) == std::string::npos ? 0 : json.rfind('\n', at) + 1;
        const size_t line = 1 + size_t(std::count(json.begin(), json.begin() + std::ptrdiff_t(at), '\n'));
        const std::string path = dir.file("typed" + std::to_string(n++) + ".gltf");
        write_file(path, json);
        std::vector<std::string> needles = c.needles;
        needles.push_back(path + ":" + std::to_string(line) + ":" + std::to_string(at - line_start + 1) +
                          ": error: ");
        SceneData s;
        std::string error;
        EXPECT_FALSE(load_gltf(path, s, &error));
        for (const std::string& needle : needles)
            EXPECT_NE(error.find(needle), std::string::npos) << "'" << needle << "' not in: " << error;
        EXPECT_TRUE(s.meshes.empty());
    }
}

TEST(GltfBadFiles, StringsEscapesAndUnusedFieldsStillLoad) {
    TempDir dir;
    const std::vector<uint8_t> bin = triangle_bytes();
    // Escapes in names, fields the loader never reads with any type, and extras are all fine.
    const std::string json = replace(
        replace(triangle_gltf(data_uri(bin), bin.size()), R"("name": "rock")",
                R"("name": "r\u00f6ck \"\ud83e\udea8\"\n", "extras": {"x": [null, true, "y", -0.5e-3]})"),
        R"("asset": {"version": "2.0"})", R"("asset": {"version": "2.0", "generator": 7})");
    const std::string path = dir.file("escapes.gltf");
    write_file(path, json);
    SceneData s;
    ASSERT_TRUE(loads(path, s));
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].name, "r\xc3\xb6"
                                "ck \"\xf0\x9f\xaa\xa8\"\n");
}

TEST(GltfBadFiles, NoErrorPointerIsFine) {
    TempDir dir;
    write_file(dir.file("empty.glb"), std::string());
    SceneData s;
    EXPECT_FALSE(load_gltf(dir.file("empty.glb"), s, nullptr));
}

} // namespace
} // namespace shroud::scene
