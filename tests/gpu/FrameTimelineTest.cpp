// FrameTimeline (engine/render/FrameTimeline.h): the time fields of Frame, on the CPU. A point of the
// world reprojects into the previous frame's clip space exactly as that frame projected it, the
// camera's motion is taken in double far from the origin, the jitter moves every pixel by its offset,
// and a reset starts time over.
#include "engine/render/FrameTimeline.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <set>

namespace shroud::render {
namespace {

scene::Camera camera_at(glm::dvec3 position, glm::dvec3 target) {
    scene::Camera c;
    c.position = position;
    c.target = target;
    c.near = 0.1f;
    c.far = 500.0f;
    return c;
}

// Clip coordinates of world point `w` for a frame whose camera stood at `eye` (relative space).
glm::vec4 clip_of(const glm::mat4& view_proj, glm::dvec3 w, glm::dvec3 eye) {
    return view_proj * glm::vec4(glm::vec3(w - eye), 1.0f);
}

void expect_near(const glm::vec4& a, const glm::vec4& b, float tolerance, const char* what) {
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(a[i], b[i], tolerance) << what << " [" << i << "]";
}

TEST(FrameTimeline, TheFirstFrameIsItsOwnPrevious) {
    FrameTimeline t;
    const scene::Camera c = camera_at({3.0, 4.0, 9.0}, {0.0, 0.5, 0.0});
    const FrameData f = t.next(c, {}, {320, 180}, 0.0f, 7);
    EXPECT_EQ(f.prev_view, f.view);
    EXPECT_EQ(f.prev_proj, f.proj);
    EXPECT_EQ(f.reproject, f.view_proj);
    EXPECT_EQ(f.camera_motion, glm::vec4(0.0f));
    EXPECT_EQ(f.temporal, glm::vec4(7.0f, 0.0f, 0.0f, 0.0f));
    EXPECT_EQ(f.jitter, glm::vec4(0.0f));
    EXPECT_EQ(f.proj, f.proj_unjittered);
    const glm::mat4 identity = f.inv_view * f.view;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(identity[i][j], i == j ? 1.0f : 0.0f, 1e-6f);
}

TEST(FrameTimeline, AWorldPointReprojectsWhereThePreviousFrameDrewIt) {
    for (const glm::dvec3 origin : {glm::dvec3(0.0), glm::dvec3(1e5, 0.0, -1e5)}) {
        FrameTimeline t;
        const FrameData a = t.next(camera_at(origin + glm::dvec3(3, 4, 9), origin), {}, {320, 180}, 0.0f, 0);
        // The camera moves and turns.
        const scene::Camera moved = camera_at(origin + glm::dvec3(3.25, 3.9, 8.6), origin + glm::dvec3(0.3, 0.1, 0));
        const FrameData b = t.next(moved, {}, {320, 180}, 1.0f / 60.0f, 1);
        EXPECT_EQ(b.temporal.y, 1.0f);
        EXPECT_NEAR(b.camera_motion.x, 0.25f, 1e-6f) << "taken in double, also 1e5 from the origin";
        EXPECT_NEAR(b.camera_motion.y, -0.1f, 1e-6f);
        EXPECT_NEAR(b.camera_motion.z, -0.4f, 1e-6f);
        EXPECT_EQ(b.prev_view, a.view);
        EXPECT_EQ(b.prev_proj, a.proj);
        for (const glm::dvec3 w : {origin + glm::dvec3(0.5, 0.2, -0.3), origin + glm::dvec3(-1, 0, 2)}) {
            const glm::vec4 before = clip_of(a.view_proj, w, origin + glm::dvec3(3, 4, 9));
            const glm::vec4 now_relative{glm::vec3(w - moved.position), 1.0f};
            expect_near(b.reproject * now_relative, before, 1e-4f, "reprojected");
            expect_near(b.prev_view_proj * (now_relative + b.camera_motion), before, 1e-4f, "by the motion");
            EXPECT_GT(glm::length(glm::vec2(b.view_proj * now_relative) / (b.view_proj * now_relative).w -
                                  glm::vec2(before) / before.w),
                      0.01f)
                << "the camera's motion must move the point on screen for this to mean anything";
        }
    }
}

TEST(FrameTimeline, AResetStartsTimeOver) {
    FrameTimeline t;
    const scene::Camera c = camera_at({3.0, 4.0, 9.0}, {0.0, 0.5, 0.0});
    for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(t.next(c, {}, {64, 64}, 0.0f, i).temporal.y, float(i));
    t.reset();
    const FrameData f = t.next(camera_at({9.0, 1.0, 0.0}, {0.0, 0.0, 0.0}), {}, {64, 64}, 0.0f, 5);
    EXPECT_EQ(f.temporal.y, 0.0f);
    EXPECT_EQ(f.reproject, f.view_proj) << "no previous frame after a reset";
    EXPECT_EQ(f.camera_motion, glm::vec4(0.0f));
}

TEST(FrameTimeline, JitterMovesEveryPixelByItsOffset) {
    FrameTimeline t;
    t.set_jitter(true);
    const scene::Camera c = camera_at({3.0, 4.0, 9.0}, {0.0, 0.5, 0.0});
    const VkExtent2D e{320, 180};
    std::set<std::pair<float, float>> offsets;
    glm::vec2 mean(0.0f);
    for (uint32_t i = 0; i < 16; ++i) {
        const FrameData f = t.next(c, {}, e, 0.0f, i);
        const glm::vec2 px{f.jitter.x, f.jitter.y};
        EXPECT_GE(px.x, -0.5f);
        EXPECT_LT(px.x, 0.5f);
        EXPECT_GE(px.y, -0.5f);
        EXPECT_LT(px.y, 0.5f);
        EXPECT_EQ(f.temporal.z, 1.0f);
        offsets.insert({px.x, px.y});
        mean += px / 16.0f;
        EXPECT_EQ(f.proj_unjittered, c.projection(320.0f / 180.0f));
        // A point's pixel moves by exactly the offset (x right, y down the framebuffer).
        const glm::vec4 p{0.4f, -0.3f, -6.0f, 1.0f}; // view space
        const glm::vec4 jittered = f.proj * p, plain = f.proj_unjittered * p;
        const glm::vec2 shift = (glm::vec2(jittered) / jittered.w - glm::vec2(plain) / plain.w) * 0.5f *
                                glm::vec2(float(e.width), float(e.height));
        EXPECT_NEAR(shift.x, px.x, 1e-3f);
        EXPECT_NEAR(shift.y, px.y, 1e-3f);
        EXPECT_NEAR(jittered.z / jittered.w, plain.z / plain.w, 1e-6f) << "depth is not jittered";
    }
    EXPECT_EQ(offsets.size(), 16u) << "16 frames, 16 different offsets";
    EXPECT_LT(glm::length(mean), 0.05f) << "centred on the pixel";
}


// A sun camera's box holds the bounds it was fitted to: every corner lands inside its clip volume, and
// of two points on the light's path the one nearer the light has the greater (reverse-Z) depth and the
// same place in the map.
TEST(FrameTimeline, ASunCameraFitsItsBoxToTheBoundsAlongTheLight) {
    scene::Camera camera;
    camera.position = {10.0, 20.0, 30.0};
    scene::Light light;
    light.direction = {-0.3f, -1.0f, -0.2f};
    const FrameData f = FrameTimeline().next(camera, light, {320, 180}, 0.0f, 0);
    scene::Aabb bounds; // camera-relative
    bounds.extend({-15.0f, -22.0f, -40.0f});
    bounds.extend({5.0f, -15.0f, -25.0f});
    const FrameData sun = sun_frame(f, bounds, light);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 c{(i & 1) ? bounds.max.x : bounds.min.x, (i & 2) ? bounds.max.y : bounds.min.y,
                          (i & 4) ? bounds.max.z : bounds.min.z};
        const glm::vec4 clip = sun.view_proj * glm::vec4(c, 1.0f);
        EXPECT_EQ(clip.w, 1.0f);
        EXPECT_GT(clip.x, -1.0f);
        EXPECT_LT(clip.x, 1.0f);
        EXPECT_GT(clip.y, -1.0f);
        EXPECT_LT(clip.y, 1.0f);
        EXPECT_GT(clip.z, 0.0f);
        EXPECT_LT(clip.z, 1.0f);
    }
    const glm::vec3 low{-5.0f, -20.0f, -30.0f};
    const glm::vec3 high = low - 3.0f * glm::normalize(light.direction); // towards the light
    const glm::vec4 a = sun.view_proj * glm::vec4(low, 1.0f), b = sun.view_proj * glm::vec4(high, 1.0f);
    EXPECT_GT(b.z, a.z);
    EXPECT_NEAR(a.x, b.x, 1e-5f);
    EXPECT_NEAR(a.y, b.y, 1e-5f);
    // A widened camera sees the screen in its centre: a point at the screen's edge is at 1 / widen.
    const FrameData w = widened(f, 1.25f);
    const glm::vec4 edge_view(f.proj_scale.x * 10.0f, 0.0f, -10.0f, 1.0f); // screen x = 1 at depth 10
    const glm::vec4 clip = w.proj * edge_view;
    EXPECT_NEAR(clip.x / clip.w, 1.0f / 1.25f, 1e-5f);
}


// fit = "view": across the light the box holds the main camera's frustum out to the range (every
// point of the view within it lands in the map) and no more of a large scene; along the light it still
// holds the whole scene (a caster above the view is in front of the map's far side).
TEST(FrameTimeline, AViewFittedSunHoldsTheViewNotTheWholeScene) {
    scene::Camera camera;
    camera.position = {0.0, 30.0, 20.0};
    camera.target = {0.0, 0.0, 0.0};
    camera.near = 0.5f;
    camera.far = 600.0f;
    scene::Light light;
    light.direction = {-0.3f, -1.0f, -0.2f};
    const FrameData f = FrameTimeline().next(camera, light, {320, 180}, 0.0f, 0);
    scene::Aabb bounds; // camera-relative: a 1000 x 1000 map, 40 high
    bounds.extend({-500.0f, -30.0f, -520.0f});
    bounds.extend({500.0f, 10.0f, 480.0f});
    const FrameData whole = sun_frame(f, bounds, light);
    const FrameData view = sun_frame(f, bounds, light, 60.0f);
    EXPECT_LT(view.proj_scale.x * view.proj_scale.y, 0.05f * whole.proj_scale.x * whole.proj_scale.y);
    EXPECT_NEAR(view.proj_scale.w, whole.proj_scale.w, 1e-3f * whole.proj_scale.w) << "the same depth range";
    // Points the camera sees, up to 60 units away: inside the map.
    for (float u : {-1.0f, 0.0f, 1.0f})
        for (float v : {-1.0f, 0.0f, 1.0f})
            for (float d : {1.0f, 30.0f, 59.0f}) {
                const glm::vec3 p_view(u * f.proj_scale.x * d, v * f.proj_scale.y * d, -d);
                const glm::vec3 rel = glm::transpose(glm::mat3(f.view)) * p_view;
                if (rel.y < -30.0f || rel.y > 10.0f) continue; // outside the scene's bounds
                const glm::vec4 clip = view.view_proj * glm::vec4(rel, 1.0f);
                EXPECT_LE(std::abs(clip.x), 1.0f) << u << "," << v << "," << d;
                EXPECT_LE(std::abs(clip.y), 1.0f) << u << "," << v << "," << d;
            }
}

// A fixed camera sees its target at the centre of its image from its own position, whatever the main
// camera's, and its view holds the offset between the two eyes (camera-relative, taken in double).
TEST(FrameTimeline, AFixedCameraLooksAtItsTargetFromItsPosition) {
    const scene::Camera main = camera_at({1.0e5, 20.0, 1.0e5}, {1.0e5, 0.0, 1.0e5 - 10.0});
    const FrameData f = FrameTimeline().next(main, {}, {320, 180}, 0.0f, 0);
    scene::Aabb bounds;
    bounds.extend({-50.0f, -30.0f, -50.0f});
    bounds.extend({50.0f, 10.0f, 50.0f});
    const glm::dvec3 position{1.0e5 + 10.0, 5.0, 1.0e5}, target{1.0e5, 0.0, 1.0e5};
    const FrameData c = fixed_frame(f, main.position, position, target, glm::radians(40.0f), 1.0f, bounds);
    const glm::vec4 t = clip_of(c.view_proj, target, main.position);
    EXPECT_NEAR(t.x / t.w, 0.0f, 1e-4f);
    EXPECT_NEAR(t.y / t.w, 0.0f, 1e-4f);
    EXPECT_GT(t.z / t.w, 0.0f); // between near and far (reverse Z)
    EXPECT_LT(t.z / t.w, 1.0f);
    // A point 1 unit above the target: where a double-precision look-at from the fixed camera's own
    // position puts it (y down in NDC).
    const glm::dvec3 above = target + glm::dvec3(0.0, 1.0, 0.0);
    const glm::dvec3 in_view = glm::dmat3(glm::lookAt(position, target, glm::dvec3(0.0, 1.0, 0.0))) * (above - position);
    const double want_y = -(in_view.y / -in_view.z) / std::tan(glm::radians(20.0));
    const glm::vec4 up = clip_of(c.view_proj, above, main.position);
    EXPECT_NEAR(up.y / up.w, want_y, 1e-3);
    EXPECT_LT(up.y / up.w, -0.1);
}


// Motion vectors from another camera take out that camera's own jitter: a widened camera's is the main
// camera's over the widening (previous frame's too); a sun's and a fixed camera's projections do not
// jitter, so neither does their previous frame.
TEST(FrameTimeline, OtherCamerasCarryTheirOwnJitter) {
    FrameTimeline t;
    t.set_jitter(true);
    const scene::Camera c = camera_at({0.0, 5.0, 10.0}, {0.0, 0.0, 0.0});
    t.next(c, {}, {320, 180}, 0.0f, 1); // frame 0's x offset is 0 (the Halton point 1/2 - 1/2)
    const FrameData f = t.next(c, {}, {320, 180}, 0.016f, 2);
    ASSERT_NE(f.prev_jitter.z, 0.0f);
    ASSERT_NE(f.prev_jitter.z, f.jitter.z);
    const FrameData w = widened(f, 2.0f);
    EXPECT_FLOAT_EQ(w.prev_jitter.z, f.prev_jitter.z / 2.0f);
    EXPECT_FLOAT_EQ(w.prev_jitter.w, f.prev_jitter.w / 2.0f);
    scene::Aabb bounds;
    bounds.extend({-5.0f, -5.0f, -15.0f});
    bounds.extend({5.0f, 0.0f, -5.0f});
    const FrameData s = sun_frame(f, bounds, {});
    const FrameData x = fixed_frame(f, c.position, {3.0, 3.0, 3.0}, {0.0, 0.0, 0.0}, 1.0f, 1.5f, bounds);
    for (const FrameData* o : {&s, &x}) {
        EXPECT_EQ(o->jitter, glm::vec4(0.0f));
        EXPECT_EQ(o->prev_jitter, glm::vec4(0.0f));
        EXPECT_EQ(o->temporal.z, 0.0f);
    }
}

} // namespace
} // namespace shroud::render
