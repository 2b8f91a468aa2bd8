// The RTS camera under ordinary and extreme input: always over the map, above the terrain, between
// its zoom limits and looking at its focus.
#include "game/sim/RtsCamera.h"
#include "game/sim/Terrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace shroud::sim {
namespace {

const Terrain& terrain() {
    static const Terrain t = [] {
        Terrain loaded;
        std::string error;
        EXPECT_TRUE(Terrain::load(std::string(SHROUD_ASSETS_DIR) + "/models/terrain.glb", loaded, &error))
            << error;
        return loaded;
    }();
    return t;
}

void expect_sane(const RtsCamera& rts, const Terrain& t, const std::string& where) {
    const scene::Camera c = rts.camera();
    SCOPED_TRACE(where);
    ASSERT_TRUE(std::isfinite(c.position.x) && std::isfinite(c.position.y) && std::isfinite(c.position.z));
    EXPECT_GE(c.position.x, t.min().x);
    EXPECT_LE(c.position.x, t.max().x);
    EXPECT_GE(c.position.z, t.min().y);
    EXPECT_LE(c.position.z, t.max().y);
    EXPECT_GE(c.target.x, t.min().x);
    EXPECT_LE(c.target.x, t.max().x);
    EXPECT_GE(c.target.z, t.min().y);
    EXPECT_LE(c.target.z, t.max().y);
    EXPECT_GE(c.position.y, t.height(c.position.x, c.position.z) + RtsCamera::kClearance - 1e-3f);
    EXPECT_GE(rts.distance(), RtsCamera::kMinDistance);
    EXPECT_LE(rts.distance(), RtsCamera::kMaxDistance);
    EXPECT_GT(glm::length(c.position - c.target), 1.0f);
    EXPECT_FLOAT_EQ(c.fov_y, 0.8f);
    EXPECT_FLOAT_EQ(c.near, 0.1f);
    EXPECT_FLOAT_EQ(c.far, 400.0f);
}

TEST(RtsCamera, PansInTheViewPlaneZoomsAndRotates) {
    const Terrain& t = terrain();
    RtsCamera rts(t.min(), t.max());
    rts.set_focus({0.0f, 0.0f});
    rts.set_yaw(0.0f);
    rts.set_distance(30.0f);
    rts.update(0.0f, {}, t);
    // yaw 0: the camera is south (+Z) of the focus, so "forward" pans towards -Z.
    EXPECT_GT(rts.camera().position.z, rts.camera().target.z);
    rts.update(0.1f, {{0.0f, 1.0f}, 0.0f, 0.0f}, t);
    EXPECT_LT(rts.focus().y, 0.0f);
    EXPECT_NEAR(rts.focus().x, 0.0f, 1e-4f);
    rts.update(0.1f, {{1.0f, 0.0f}, 0.0f, 0.0f}, t);
    EXPECT_GT(rts.focus().x, 0.0f);
    const float d = rts.distance();
    rts.update(0.016f, {{0.0f, 0.0f}, 2.0f, 0.0f}, t);
    EXPECT_LT(rts.distance(), d);
    rts.update(0.5f, {{0.0f, 0.0f}, 0.0f, 1.0f}, t);
    EXPECT_GT(rts.yaw(), 0.0f);
    expect_sane(rts, t, "after ordinary input");
}

TEST(RtsCamera, StaysOverTheMapAndAboveTheTerrainForExtremeInputs) {
    const Terrain& t = terrain();
    RtsCamera rts(t.min(), t.max());
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const float values[] = {-1e9f, -1.0f, -0.3f, 0.0f, 0.7f, 1.0f, 1e9f, inf, -inf, nan};
    uint32_t k = 0;
    for (int round = 0; round < 4000; ++round) {
        k = k * 1664525u + 1013904223u;
        CameraInput in;
        in.pan = {values[(k >> 4) % 10], values[(k >> 8) % 10]};
        in.zoom = values[(k >> 12) % 10] * (round % 3 == 0 ? 50.0f : 1.0f);
        in.rotate = values[(k >> 16) % 10];
        const float dt = round % 50 == 0 ? values[(k >> 20) % 10] : 0.05f;
        if (round % 97 == 0) rts.set_focus({values[(k >> 24) % 10], values[(k >> 26) % 10] * 70.0f});
        if (round % 89 == 0) rts.set_distance(values[(k >> 22) % 10]);
        if (round % 83 == 0) rts.set_yaw(values[(k >> 18) % 10]);
        rts.update(dt, in, t);
        expect_sane(rts, t, "round " + std::to_string(round));
        if (HasFailure()) return;
    }
    // Pinned into each corner, fully zoomed out, at every yaw.
    for (glm::vec2 corner :
         {t.min(), t.max(), glm::vec2(t.min().x, t.max().y), glm::vec2(t.max().x, t.min().y)}) {
        for (int y = 0; y < 16; ++y) {
            rts.set_focus(corner * 2.0f);
            rts.set_yaw(static_cast<float>(y) * 0.4f);
            rts.set_distance(1e6f);
            rts.update(0.1f, {glm::normalize(corner), 0.0f, 0.0f}, t);
            expect_sane(rts, t, "corner");
        }
    }
}

// The share of the screen that shows no map (rays through a grid of pixels that miss the terrain).
float off_map_share(const RtsCamera& rts, const Terrain& t, float aspect) {
    const scene::Camera c = rts.camera();
    const glm::vec3 forward = glm::normalize(c.target - c.position);
    const glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
    const glm::vec3 up = glm::cross(right, forward);
    const float tan_half = std::tan(0.5f * c.fov_y);
    int off = 0, all = 0;
    for (int j = 0; j < 27; ++j) {
        for (int i = 0; i < 48; ++i) {
            const float x = (static_cast<float>(i) + 0.5f) / 24.0f - 1.0f, y = (static_cast<float>(j) + 0.5f) / 13.5f - 1.0f;
            const glm::vec3 ray = forward + right * (x * tan_half * aspect) + up * (y * tan_half);
            off += t.raycast(c.position, ray).has_value() ? 0 : 1;
            ++all;
        }
    }
    return static_cast<float>(off) / static_cast<float>(all);
}

// Zoomed fully out and pushed into each corner of the map, at every yaw and for a wide and a square
// window, the view still shows the map: at most a tenth of the screen is beyond its edge (it was three
// quarters before the focus was kept in by the view's footprint).
TEST(RtsCamera, ViewStaysOverTheMapInTheCornersAtEveryZoom) {
    const Terrain& t = terrain();
    float worst = 0.0f;
    for (float aspect : {16.0f / 9.0f, 1.0f}) {
        for (float distance : {RtsCamera::kMinDistance, 30.0f, RtsCamera::kMaxDistance}) {
            for (glm::vec2 corner : {t.min(), t.max(), glm::vec2(t.min().x, t.max().y), glm::vec2(t.max().x, t.min().y)}) {
                for (int y = 0; y < 8; ++y) {
                    RtsCamera rts(t.min(), t.max());
                    rts.set_yaw(static_cast<float>(y) * 0.785f);
                    rts.set_distance(distance);
                    rts.set_focus(corner);
                    CameraInput in;
                    in.pan = glm::normalize(corner); // pushing on outwards
                    in.aspect = aspect;
                    rts.update(0.1f, in, t);
                    worst = std::max(worst, off_map_share(rts, t, aspect));
                }
            }
        }
    }
    std::printf("worst share of the screen beyond the map, in a corner: %.3f\n", static_cast<double>(worst));
    EXPECT_LE(worst, 0.10f);
}

} // namespace
} // namespace shroud::sim
