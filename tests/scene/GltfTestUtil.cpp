#include "GltfTestUtil.h"

#include <cstring>
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <unistd.h>

namespace shroud::scene::test {

TempDir::TempDir() {
    static std::atomic<uint32_t> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "shroud-scene-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    if (info) {
        name += std::string("-") + info->name();
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    ASSERT_TRUE(f.good()) << path;
}

void write_file(const std::string& path, const std::vector<uint8_t>& bytes) {
    write_file(path, std::string(bytes.begin(), bytes.end()));
}

std::string base64(const std::vector<uint8_t>& bytes) {
    static const char* kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const uint32_t b0 = bytes[i];
        const uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
        const uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
        const uint32_t v = (b0 << 16) | (b1 << 8) | b2;
        out += kTable[(v >> 18) & 63];
        out += kTable[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? kTable[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? kTable[v & 63] : '=';
    }
    return out;
}

std::string data_uri(const std::vector<uint8_t>& bytes) {
    return "data:application/octet-stream;base64," + base64(bytes);
}

std::vector<uint8_t> make_glb(const std::string& json, const std::vector<uint8_t>& bin) {
    std::string j = json;
    while (j.size() % 4) {
        j += ' ';
    }
    std::vector<uint8_t> b = bin;
    while (b.size() % 4) {
        b.push_back(0);
    }
    const uint32_t total =
        12 + 8 + static_cast<uint32_t>(j.size()) + (b.empty() ? 0 : 8 + static_cast<uint32_t>(b.size()));
    std::vector<uint8_t> out(4);
    std::memcpy(out.data(), "glTF", 4);
    out.reserve(total);
    append(out, uint32_t{2});
    append(out, total);
    append(out, static_cast<uint32_t>(j.size()));
    append(out, uint32_t{0x4E4F534A}); // JSON
    out.insert(out.end(), j.begin(), j.end());
    if (!b.empty()) {
        append(out, static_cast<uint32_t>(b.size()));
        append(out, uint32_t{0x004E4942}); // BIN
        out.insert(out.end(), b.begin(), b.end());
    }
    return out;
}

std::vector<uint8_t> triangle_bytes(float x0, uint16_t i2) {
    std::vector<uint8_t> out;
    const float positions[9] = {x0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (float p : positions) {
        append(out, p);
    }
    for (uint16_t i : {uint16_t{0}, uint16_t{1}, i2}) {
        append(out, i);
    }
    append(out, uint16_t{0});
    return out;
}

std::string triangle_gltf(const std::string& uri, size_t byte_length) {
    std::string uri_field = uri.empty() ? "" : ", \"uri\": \"" + uri + "\"";
    return R"({
  "asset": {"version": "2.0"},
  "buffers": [{"byteLength": )" +
           std::to_string(byte_length) + uri_field + R"(}],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 36},
    {"buffer": 0, "byteOffset": 36, "byteLength": 6}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
  ],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 0.75, 1.0]}}],
  "meshes": [{"name": "rock", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
  "nodes": [{"mesh": 0}],
  "scenes": [{"nodes": [0]}],
  "scene": 0
})";
}

::testing::AssertionResult loads(const std::string& path, SceneData& scene) {
    std::string error;
    if (load_gltf(path, scene, &error)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << error;
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the template";
    if (at != std::string::npos) {
        text.replace(at, from.size(), to);
    }
    return text;
}

} // namespace shroud::scene::test
