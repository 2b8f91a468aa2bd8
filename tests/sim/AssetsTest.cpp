// The committed models: every file in assets/models loads with scene::load_gltf, and the generator
// (tools/assetgen) reproduces them byte for byte.
#include "engine/scene/GltfLoader.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <string>

namespace shroud::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = fs::path(SHROUD_ASSETS_DIR) / "models";

std::string read(const fs::path& path) {
    std::ifstream file(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

std::set<std::string> files_in(const fs::path& folder) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) {
        if (entry.is_regular_file()) names.insert(entry.path().filename().string());
    }
    return names;
}

TEST(Assets, EveryModelLoads) {
    const std::set<std::string> expected = {"terrain.glb", "worker.gltf",        "marine.gltf",
                                            "tank.glb",    "command_center.glb", "barracks.gltf",
                                            "rock.glb",    "crystal.gltf",       "wall.glb"};
    int models = 0;
    for (const std::string& name : files_in(kModels)) {
        const std::string ext = fs::path(name).extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        ++models;
        scene::SceneData scene;
        std::string error;
        ASSERT_TRUE(scene::load_gltf((kModels / name).string(), scene, &error)) << error;
        EXPECT_FALSE(scene.meshes.empty()) << name;
        EXPECT_FALSE(scene.instances.empty()) << name;
        const scene::Aabb bounds = scene.bounds();
        ASSERT_TRUE(bounds.valid()) << name;
        for (const scene::Vertex& v : scene.vertices) EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-3f) << name;
        if (name == "terrain.glb") continue;
        // Models stand on their origin: feet at y = 0 (props sink in a little), a few units across.
        EXPECT_GT(bounds.max.y, 0.3f) << name;
        EXPECT_LT(bounds.min.y, 0.05f) << name;
        EXPECT_GT(bounds.min.y, -0.7f) << name;
        EXPECT_LT(glm::length(bounds.max - bounds.min), 16.0f) << name;
        for (const scene::Instance& instance : scene.instances)
            EXPECT_LT(instance.base_color.a, 1.01f) << name;
        EXPECT_TRUE(expected.count(name)) << "unexpected model " << name;
    }
    EXPECT_EQ(models, static_cast<int>(expected.size()));
}

TEST(Assets, UnitModelsAreOnePrimitiveEach) {
    for (const char* name : {"worker.gltf", "marine.gltf", "tank.glb"}) {
        scene::SceneData scene;
        std::string error;
        ASSERT_TRUE(scene::load_gltf((kModels / name).string(), scene, &error)) << error;
        EXPECT_EQ(scene.meshes.size(), 1u) << name;
        EXPECT_EQ(scene.instances.size(), 1u) << name;
        const scene::Aabb b = scene.bounds();
        EXPECT_GT(b.max.z, -b.min.z - 0.01f)
            << name << " faces +Z: its front is at least as long as its back";
    }
}

TEST(Assets, GeneratorReproducesTheCommittedFiles) {
    std::mt19937_64 random(std::random_device{}());
    const fs::path dir = fs::temp_directory_path() / ("shroud-assetgen-" + std::to_string(random()));
    const std::string command = std::string("\"") + SHROUD_ASSETGEN_PATH + "\" \"" + dir.string() + "\"";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const std::set<std::string> generated = files_in(dir), committed = files_in(kModels);
    EXPECT_EQ(generated, committed);
    for (const std::string& name : generated) {
        EXPECT_TRUE(read(dir / name) == read(kModels / name))
            << name << " differs from assets/models/" << name
            << ": run shroud-assetgen assets/models and commit the result";
    }
    // A second run gives the same bytes again.
    ASSERT_EQ(std::system(command.c_str()), 0);
    for (const std::string& name : generated) EXPECT_TRUE(read(dir / name) == read(kModels / name)) << name;
    std::error_code ec;
    fs::remove_all(dir, ec);
}

} // namespace
} // namespace shroud::sim
