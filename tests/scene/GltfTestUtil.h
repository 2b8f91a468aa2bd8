#pragma once
// Helpers of the glTF tests: a fresh temporary folder per test, raw file writing, base64, a small
// glTF writer for one-triangle files that tests then break in one place, and loading with the error.

#include "engine/scene/GltfLoader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace shroud::scene::test {

// A new, empty folder under the system temp directory, removed (with its contents) on destruction.
class TempDir {
  public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

  private:
    std::filesystem::path path_;
};

void write_file(const std::string& path, const std::string& bytes);
void write_file(const std::string& path, const std::vector<uint8_t>& bytes);
std::string base64(const std::vector<uint8_t>& bytes);
std::string data_uri(const std::vector<uint8_t>& bytes);

// Appends the bytes of trivially copyable values.
template <class T>
void append(std::vector<uint8_t>& out, const T& value) {
    const auto* p = reinterpret_cast<const uint8_t*>(&value);
    out.insert(out.end(), p, p + sizeof(T));
}

// A .glb container around `json` and an optional BIN chunk (both padded as the spec says).
std::vector<uint8_t> make_glb(const std::string& json, const std::vector<uint8_t>& bin);

// The bytes of one triangle: 3 float VEC3 positions (36 bytes) then 3 uint16 indices (6 bytes) and 2
// bytes of padding: 44 bytes.
std::vector<uint8_t> triangle_bytes(float x0 = 0.0f, uint16_t i2 = 2);

// A valid one-triangle .gltf ("mesh 'rock'", node 0 in scene 0), buffer 0 at `uri` of
// `byte_length` bytes. Tests break it with replace().
std::string triangle_gltf(const std::string& uri, size_t byte_length = 44);

// load_gltf(path, scene) as an assertion: ASSERT_TRUE(loads(path, s)) fails with the loader's error.
::testing::AssertionResult loads(const std::string& path, SceneData& scene);

// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string replace(std::string text, const std::string& from, const std::string& to);

} // namespace shroud::scene::test
