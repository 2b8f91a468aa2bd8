// Adversarial glTF files, written by the tests: each must fail with one message that names the file
// and the problem, leave the scene untouched, never crash and never read out of bounds (run these
// under AddressSanitizer too). Nothing in a uri may be executed or expanded.
#include "GltfTestUtil.h"

#include "engine/scene/GltfLoader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <unistd.h>

namespace shroud::scene {
namespace {

using namespace test;

// Loads `path` into a scene that already holds one mesh and expects failure with a message that
// starts with "<path>: error: " and contains every one of `needles`.
void expect_fails(const std::string& path, std::initializer_list<std::string> needles) {
    SceneData s;
    s.add_mesh("existing", {Vertex{}, Vertex{}, Vertex{}}, {0, 1, 2});
    s.instances.push_back({});
    std::string error;
    const bool ok = load_gltf(path, s, &error);
    EXPECT_FALSE(ok) << path << " loaded";
    EXPECT_EQ(error.rfind(path + ": error: ", 0), 0u) << error;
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

std::string same(std::string json) {
    return json;
}

TEST(GltfBadFiles, ValidBaselineLoads) {
    TempDir dir;
    const std::vector<uint8_t> bin = triangle_bytes();
    const std::string path = dir.file("ok.gltf");
    write_file(path, triangle_gltf(data_uri(bin)));
    SceneData s;
    std::string error;
    ASSERT_TRUE(load_gltf(path, s, &error)) << error;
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
    expect_gltf_fails(dir, "count.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("componentType": 5126, "count": 3)",
                                         R"("componentType": 5126, "count": 4)");
                      },
                      {"accessor 0 (POSITION of mesh 'rock') reads past the end of buffer view 0"});
    expect_gltf_fails(dir, "offset.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"({"bufferView": 0, )",
                                         R"({"bufferView": 0, "byteOffset": 4, )");
                      },
                      {"accessor 0 (POSITION of mesh 'rock') reads past the end of buffer view 0"});
    expect_gltf_fails(dir, "huge.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("componentType": 5126, "count": 3)",
                                         R"("componentType": 5126, "count": 4611686018427387904)");
                      },
                      {"huge.gltf: error:"});
}

TEST(GltfBadFiles, BufferViewPastItsBuffer) {
    TempDir dir;
    expect_gltf_fails(dir, "view.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("byteOffset": 36, "byteLength": 6)",
                                         R"("byteOffset": 36, "byteLength": 600)");
                      },
                      {"buffer view 1", "reads past the end of buffer 0"});
    expect_gltf_fails(dir, "view-offset.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("byteOffset": 36, "byteLength": 6)",
                                         R"("byteOffset": 18446744073709551610, "byteLength": 6)");
                      },
                      {"view-offset.gltf: error:"});
    expect_gltf_fails(
        dir, "no-view.gltf", triangle_bytes(),
        [](std::string j) { return replace(j, R"({"bufferView": 0, )", R"({"bufferView": 9, )"); },
        {"buffer view 9", "does not exist"});
    expect_gltf_fails(dir, "stride.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("byteOffset": 0, "byteLength": 36})",
                                         R"("byteOffset": 0, "byteLength": 36, "byteStride": 16})");
                      },
                      {"accessor 0 (POSITION of mesh 'rock') reads past the end of buffer view 0"});
}

TEST(GltfBadFiles, WrongTypes) {
    TempDir dir;
    expect_gltf_fails(
        dir, "ushort-positions.gltf", triangle_bytes(),
        [](std::string j) {
            return replace(j, R"("componentType": 5126, "count": 3, "type": "VEC3")",
                           R"("componentType": 5123, "count": 3, "type": "VEC3")");
        },
        {"accessor 0 (POSITION of mesh 'rock')", "component type unsigned short", "expected float"});
    expect_gltf_fails(dir, "vec2-positions.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("count": 3, "type": "VEC3")", R"("count": 3, "type": "VEC2")");
                      },
                      {"accessor 0 (POSITION of mesh 'rock') has type VEC2, expected VEC3"});
    expect_gltf_fails(dir, "float-indices.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("componentType": 5123, "count": 3, "type": "SCALAR")",
                                         R"("componentType": 5126, "count": 1, "type": "SCALAR")");
                      },
                      {"indices of mesh 'rock'", "component type float"});
    expect_gltf_fails(dir, "no-position.gltf", triangle_bytes(),
                      [](std::string j) { return replace(j, R"("POSITION": 0)", R"("NORMAL": 0)"); },
                      {"primitive 0 of mesh 'rock' has no POSITION attribute"});
    expect_gltf_fails(dir, "two-indices.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("componentType": 5123, "count": 3)",
                                         R"("componentType": 5123, "count": 2)");
                      },
                      {"not a multiple of 3"});
    expect_gltf_fails(dir, "material.gltf", triangle_bytes(),
                      [](std::string j) { return replace(j, R"("material": 0)", R"("material": 5)"); },
                      {"material 5 does not exist"});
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
    expect_gltf_fails(dir, "matrix.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(
                              j, R"("nodes": [{"mesh": 0}])",
                              R"("nodes": [{"mesh": 0, "matrix": [1e39,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}])");
                      },
                      {"node 0 has a matrix out of float range"});
    expect_gltf_fails(dir, "short-matrix.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("nodes": [{"mesh": 0}])",
                                         R"("nodes": [{"mesh": 0, "matrix": [1,0,0]}])");
                      },
                      {"node 0"});
    expect_gltf_fails(dir, "quat.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("nodes": [{"mesh": 0}])",
                                         R"("nodes": [{"mesh": 0, "rotation": [0,0,0,0]}])");
                      },
                      {"node 0 has a zero-length rotation quaternion"});
    // Each scale is finite, their product overflows float.
    expect_gltf_fails(
        dir, "product.gltf", triangle_bytes(),
        [](std::string j) {
            return replace(
                j, R"("nodes": [{"mesh": 0}])",
                R"("nodes": [{"scale": [1e20, 1e20, 1e20], "children": [1]}, {"mesh": 0, "scale": [1e20, 1e20, 1e20]}])");
        },
        {"node 1 has a world transform out of float range"});
}

TEST(GltfBadFiles, NodeCycles) {
    TempDir dir;
    // Node 0 child of 1 and 1 child of 0, no scene: neither is a root.
    expect_gltf_fails(dir, "cycle.gltf", triangle_bytes(),
                      [](std::string j) {
                          j = replace(j, R"("nodes": [{"mesh": 0}])",
                                      R"("nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}])");
                          return replace(j, R"("scenes": [{"nodes": [0]}],
  "scene": 0)",
                                         R"("extras": {})");
                      },
                      {"cycle.gltf: error:", "part of a cycle", "0 -> 1", "1 -> 0"});
    // The same with a scene that lists node 0.
    expect_gltf_fails(dir, "cycle-scene.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("nodes": [{"mesh": 0}])",
                                         R"("nodes": [{"mesh": 0, "children": [1]}, {"children": [0]}])");
                      },
                      {"cycle"});
    expect_gltf_fails(dir, "self.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("nodes": [{"mesh": 0}])",
                                         R"("nodes": [{"mesh": 0, "children": [0]}])");
                      },
                      {"node 0 is its own child"});
    expect_gltf_fails(dir, "two-parents.gltf", triangle_bytes(),
                      [](std::string j) {
                          j = replace(j, R"("nodes": [{"mesh": 0}])",
                                      R"("nodes": [{"children": [2]}, {"children": [2]}, {"mesh": 0}])");
                          return replace(j, R"("scenes": [{"nodes": [0]}])",
                                         R"("scenes": [{"nodes": [0, 1]}])");
                      },
                      {"node 2 has more than one parent"});
    expect_gltf_fails(dir, "child-range.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("nodes": [{"mesh": 0}])",
                                         R"("nodes": [{"mesh": 0, "children": [42]}])");
                      },
                      {"node 0 has child 42, which does not exist"});
    expect_gltf_fails(dir, "scene-range.gltf", triangle_bytes(),
                      [](std::string j) {
                          return replace(j, R"("scenes": [{"nodes": [0]}])", R"("scenes": [{"nodes": [3]}])");
                      },
                      {"scene 0 lists node 3, which does not exist"});
    expect_gltf_fails(
        dir, "mesh-range.gltf", triangle_bytes(),
        [](std::string j) { return replace(j, R"("nodes": [{"mesh": 0}])", R"("nodes": [{"mesh": 7}])"); },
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
    expect_gltf_fails(
        dir, "deep.gltf", triangle_bytes(),
        [&](std::string j) { return replace(j, R"("nodes": [{"mesh": 0}])", R"("nodes": [)" + nodes + "]"); },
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
    write_file(path, replace(triangle_gltf(data_uri(bin)), R"("nodes": [{"mesh": 0}])",
                             R"("nodes": [)" + nodes + "]"));
    SceneData s;
    std::string error;
    EXPECT_TRUE(load_gltf(path, s, &error)) << error;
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
    expect_fails(path, {"short.gltf: error:", "short.bin"});
    // A data: URI whose length disagrees with byteLength.
    const std::string path2 = dir.file("short-data.gltf");
    write_file(path2, triangle_gltf(data_uri(std::vector<uint8_t>(10, 0)), 44));
    expect_fails(path2, {"short-data.gltf: error:"});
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
    expect_fails(path2, {"file-scheme.gltf: error:"});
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
        EXPECT_EQ(error.rfind(path + ": error: ", 0), 0u) << error;
        EXPECT_FALSE(std::filesystem::exists(dir.path() / "pwned"));
        EXPECT_FALSE(std::filesystem::exists(dir.path() / "model" / "pwned"));
    }
    // A file literally named like the command is read as data, nothing more.
    write_file((dir.path() / "model" / "$(touch pwned).bin").string(), triangle_bytes());
    const std::string path = (dir.path() / "model" / "literal.gltf").string();
    write_file(path, triangle_gltf("$(touch pwned).bin"));
    SceneData s;
    std::string error;
    EXPECT_TRUE(load_gltf(path, s, &error)) << error;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "pwned"));
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "model" / "pwned"));
    std::filesystem::current_path(old_cwd);
}

TEST(GltfBadFiles, NotGltfAtAll) {
    TempDir dir;
    write_file(dir.file("empty.gltf"), std::string());
    expect_fails(dir.file("empty.gltf"), {"empty"});
    write_file(dir.file("text.gltf"), std::string("hello, I am not JSON"));
    expect_fails(dir.file("text.gltf"), {"text.gltf: error:"});
    write_file(dir.file("broken.gltf"), std::string("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {"));
    expect_fails(dir.file("broken.gltf"), {"broken.gltf: error:"});
    write_file(dir.file("array.gltf"), std::string("[1, 2, 3]"));
    expect_fails(dir.file("array.gltf"), {"array.gltf: error:"});
    write_file(dir.file("binary.gltf"), std::string("\x00\x01\x02\xff\xfe", 5));
    expect_fails(dir.file("binary.gltf"), {"binary.gltf: error:"});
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
    expect_fails(dir.file("deep.glb"), {"deep.glb: error:", "nested more than 128 levels"});
    // Brackets inside strings do not count.
    const std::string quoted = replace(
        triangle_gltf(data_uri(bin)), R"("name": "rock")",
        R"("name": "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\\\"[[[")");
    write_file(dir.file("quoted.gltf"), quoted);
    SceneData s;
    std::string error;
    EXPECT_TRUE(load_gltf(dir.file("quoted.gltf"), s, &error)) << error;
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
        expect_fails(path, {"truncated.glb: error:"});
    }
    // Header lengths that lie.
    std::vector<uint8_t> lying = glb;
    lying[8] = 0xff; // total length
    lying[9] = 0xff;
    write_file(dir.file("lying-total.glb"), lying);
    expect_fails(dir.file("lying-total.glb"), {"lying-total.glb: error:"});
    lying = glb;
    lying[12] = 0xf0; // JSON chunk length
    lying[13] = 0xff;
    lying[14] = 0xff;
    write_file(dir.file("lying-chunk.glb"), lying);
    expect_fails(dir.file("lying-chunk.glb"), {"lying-chunk.glb: error:"});
    // A BIN chunk shorter than buffer 0's byteLength.
    write_file(dir.file("short-bin.glb"), make_glb(triangle_gltf("", 400), bin));
    expect_fails(dir.file("short-bin.glb"), {"short-bin.glb: error:"});
    // No BIN chunk at all.
    write_file(dir.file("no-bin.glb"), make_glb(triangle_gltf(""), {}));
    expect_fails(dir.file("no-bin.glb"), {"no-bin.glb: error:"});
}

TEST(GltfBadFiles, NoErrorPointerIsFine) {
    TempDir dir;
    write_file(dir.file("empty.glb"), std::string());
    SceneData s;
    EXPECT_FALSE(load_gltf(dir.file("empty.glb"), s, nullptr));
}

} // namespace
} // namespace shroud::scene
