#include "engine/scene/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace shroud::scene {
namespace {

glm::vec3 project(const Camera& camera, float aspect, glm::dvec3 world) {
    const glm::vec4 clip = camera.projection(aspect) * camera.view() * glm::vec4(glm::vec3(world), 1.0f);
    return glm::vec3(clip) / clip.w;
}

TEST(Camera, TargetProjectsToTheCentreWithDepthInside) {
    Camera camera;
    camera.position = {3.0f, 4.0f, 12.0f};
    camera.target = {-1.0f, 0.5f, 2.0f};
    const glm::vec3 ndc = project(camera, 16.0f / 9.0f, camera.target);
    EXPECT_NEAR(ndc.x, 0.0f, 1e-5f);
    EXPECT_NEAR(ndc.y, 0.0f, 1e-5f);
    EXPECT_GT(ndc.z, 0.0f);
    EXPECT_LT(ndc.z, 1.0f);
}

// An RTS camera looking straight down (up parallel to the view direction): the view is still defined
// and the target is still in the centre.
TEST(Camera, StraightDownStaysDefined) {
    Camera camera;
    camera.position = {0.0f, 10.0f, 0.0f};
    camera.target = {0.0f, 0.0f, 0.0f};
    const glm::mat4 v = camera.view();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) ASSERT_TRUE(std::isfinite(v[c][r])) << c << "," << r;
    const glm::vec3 ndc = project(camera, 1.0f, camera.target);
    EXPECT_NEAR(ndc.x, 0.0f, 1e-5f);
    EXPECT_NEAR(ndc.y, 0.0f, 1e-5f);
    EXPECT_GT(ndc.z, 0.0f);
    EXPECT_LT(ndc.z, 1.0f);
    EXPECT_EQ(camera.view_up(), glm::vec3(0, 0, -1));
    camera.position = {0.0f, 10.0f, 3.0f}; // not parallel: up is kept
    EXPECT_EQ(camera.view_up(), camera.up);
}

TEST(Camera, ParseAcceptsOnlyWhatMakesAView) {
    Camera c;
    std::string error;
    ASSERT_TRUE(parse_camera("6,4,8,0,0.5,0", c, &error)) << error;
    EXPECT_EQ(c.position, glm::dvec3(6, 4, 8));
    EXPECT_EQ(c.target, glm::dvec3(0, 0.5, 0));
    ASSERT_TRUE(parse_camera("1,2,3,0,0,0,45", c, &error)) << error;
    EXPECT_NEAR(c.fov_y, glm::radians(45.0f), 1e-6f);
    const Camera before = c;
    for (const char* bad :
         {"nan,0,0,0,0,0", "inf,0,0,0,0,0", "1,1,1,1,1,1", "a,b,c,d,e,f", "1,2,3,4,5", "1,2,3,4,5,6,7,8",
          "1,2,3,0,0,0,0", "1,2,3,0,0,0,180", "1,2,3,0,0,0,nan", "1,2,3,0,0,0x", "1,,3,0,0,0", ""}) {
        EXPECT_FALSE(parse_camera(bad, c, &error)) << bad;
        EXPECT_NE(error.find(std::string("'") + bad + "'"), std::string::npos) << error;
        EXPECT_EQ(c.position, before.position) << bad;
        EXPECT_EQ(c.fov_y, before.fov_y) << bad;
    }
}

// A camera placed close to a model keeps it between its planes (the framed camera's near plane was 22
// units for a 40-unit scene, so a close camera saw only sky).
TEST(Camera, FitDepthRangeContainsTheScene) {
    Aabb box;
    box.extend({-20, 0, -20});
    box.extend({20, 5, 20});
    Camera c;
    c.position = {6, 4, 8};
    c.target = {0, 0.5f, 0};
    c.near = 22.0f;
    c.far = 80.0f;
    c.fit_depth_range(box);
    EXPECT_LT(c.near, 0.01f);
    EXPECT_GT(c.near, 0.0f);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner{(i & 1) ? 20.f : -20.f, (i & 2) ? 5.f : 0.f, (i & 4) ? 20.f : -20.f};
        EXPECT_LT(glm::length(glm::dvec3(corner) - c.position), c.far);
    }
    const glm::vec3 ndc = project(c, 1.0f, c.target);
    EXPECT_GT(ndc.z, 0.0f);
    EXPECT_LT(ndc.z, 1.0f);
}

// Reverse Z: the near plane maps to depth 1 (kDepthNear), the far plane to 0 (kDepthFar), and depth
// falls monotonically in between, from a tiny near plane to a far plane kilometres away.
TEST(Camera, NearMapsToOneAndFarToZero) {
    for (const auto& [near, far] : {std::pair{0.25f, 300.0f}, std::pair{1e-3f, 30000.0f}}) {
        Camera camera;
        camera.position = {0.0, 0.0, 0.0}; // points in front of it are exact in float
        camera.target = {0.0, 0.0, -5.0};  // looking down -Z
        camera.near = near;
        camera.far = far;
        const glm::dvec3 forward{0.0, 0.0, -1.0};
        EXPECT_NEAR(project(camera, 1.5f, camera.position + forward * double(near)).z, kDepthNear, 1e-5f);
        EXPECT_NEAR(project(camera, 1.5f, camera.position + forward * double(far)).z, kDepthFar, 1e-5f);
        float previous = 2.0f;
        for (double d = near; d <= far; d *= 1.5) {
            const float z = project(camera, 1.5f, camera.position + forward * d).z;
            EXPECT_LT(z, previous) << "distance " << d << ", near " << near << ", far " << far;
            EXPECT_GE(z, 0.0f);
            EXPECT_LE(z, 1.0f + 1e-6f);
            previous = z;
        }
    }
}

// A camera 0.05 above a 20 km ground plane, looking slightly down: the near plane fitted to the scene
// is small enough that the ground at the bottom of the view (about 0.13 away) is not clipped. The
// forward-Z fit (near = far / 1e4) put it at 1.5.
TEST(Camera, FitDepthRangeOnAHugeGroundKeepsTheNearGround) {
    Aabb ground;
    ground.extend({-10000, 0, -10000});
    ground.extend({10000, 0, 10000});
    Camera c;
    c.position = {0.0, 0.05, 0.0};
    c.target = {0.0, 0.0, -30.0};
    c.fit_depth_range(ground);
    EXPECT_GT(c.near, 0.0f);
    EXPECT_LE(c.near, 0.01f);
    EXPECT_GT(c.far, 14142.0f); // the far corners
    // The ground under the bottom edge of the view is between the planes.
    const double below = std::atan(0.05 / 30.0) + 0.5 * double(c.fov_y);
    const glm::dvec3 bottom{0.0, 0.0, -0.05 / std::tan(below)};
    const glm::vec3 ndc = project(c, 16.0f / 9.0f, bottom);
    EXPECT_LT(ndc.z, kDepthNear);
    EXPECT_GT(ndc.z, kDepthFar);
}

// --camera reads doubles: a camera 100,000 units from the origin keeps its centimetres.
TEST(Camera, ParseKeepsDoublePrecision) {
    Camera c;
    std::string error;
    ASSERT_TRUE(parse_camera("100000.013,2.5,100000.007,100010,0,100000", c, &error)) << error;
    EXPECT_EQ(c.position, glm::dvec3(100000.013, 2.5, 100000.007));
    EXPECT_EQ(c.target, glm::dvec3(100010, 0, 100000));
}

TEST(Camera, VulkanYPointsDown) {
    Camera camera;
    camera.position = {0.0f, 0.0f, 10.0f};
    camera.target = {0.0f, 0.0f, 0.0f};
    // World up is framebuffer up, which is negative y in Vulkan's NDC; world right stays +x.
    EXPECT_LT(project(camera, 1.0f, {0.0f, 1.0f, 0.0f}).y, 0.0f);
    EXPECT_GT(project(camera, 1.0f, {1.0f, 0.0f, 0.0f}).x, 0.0f);
}

TEST(Camera, FieldOfViewAndAspect) {
    Camera camera;
    camera.position = {0.0f, 0.0f, 0.0f};
    camera.target = {0.0f, 0.0f, -1.0f};
    camera.fov_y = 1.0f;
    const float d = 10.0f;
    const float half = d * std::tan(0.5f * camera.fov_y);
    EXPECT_NEAR(project(camera, 2.0f, {0.0f, half, -d}).y, -1.0f, 1e-4f);
    EXPECT_NEAR(project(camera, 2.0f, {2.0f * half, 0.0f, -d}).x, 1.0f, 1e-4f);
}

TEST(SceneData, AddMeshBoundsAndAppend) {
    SceneData scene;
    const std::vector<Vertex> tri = {
        {{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}}, {{0, 2, 0}, {0, 0, 1}, {0, 1}}};
    EXPECT_EQ(scene.add_mesh("a", tri, {0, 1, 2}), 0u);
    EXPECT_EQ(scene.add_mesh("b", tri, {2, 1, 0}), 1u);
    EXPECT_EQ(scene.meshes[1].first_index, 3u);
    EXPECT_EQ(scene.meshes[1].vertex_offset, 3);
    EXPECT_EQ(scene.meshes[0].bounds.max, glm::vec3(1, 2, 0));
    EXPECT_FALSE(scene.bounds().valid()); // no instance yet
    Instance inst;
    inst.mesh = 1;
    inst.model[3] = glm::vec4(10, 0, 0, 1);
    scene.instances.push_back(inst);
    EXPECT_EQ(scene.bounds().min, glm::vec3(10, 0, 0));
    EXPECT_EQ(scene.bounds().max, glm::vec3(11, 2, 0));

    SceneData other = scene;
    scene.append(other);
    ASSERT_EQ(scene.meshes.size(), 4u);
    EXPECT_EQ(scene.meshes[3].first_index, 9u);
    EXPECT_EQ(scene.meshes[3].vertex_offset, 9);
    EXPECT_EQ(scene.instances[1].mesh, 3u);

    scene.frame_camera();
    const glm::vec3 centre = 0.5f * (scene.bounds().min + scene.bounds().max);
    EXPECT_EQ(scene.camera.target, glm::dvec3(centre));
    EXPECT_GT(scene.camera.near, 0.0f);
    EXPECT_GT(scene.camera.far, scene.camera.near);
}

} // namespace
} // namespace shroud::scene
