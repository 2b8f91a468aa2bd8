#include "engine/render/FrameTimeline.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace shroud::render {
namespace {

float halton(uint32_t index, uint32_t base) {
    float f = 1.0f, r = 0.0f;
    for (uint32_t i = index; i > 0; i /= base) {
        f /= static_cast<float>(base);
        r += f * static_cast<float>(i % base);
    }
    return r;
}

} // namespace

glm::vec2 FrameTimeline::jitter_pixels(uint32_t index) {
    // Points 1..16 of the sequence, repeating (point 0 is the origin, which would bias a corner).
    const uint32_t i = index % 16u + 1u;
    return {halton(i, 2) - 0.5f, halton(i, 3) - 0.5f};
}

FrameData FrameTimeline::next(const scene::Camera& camera, const scene::Light& light, VkExtent2D extent,
                              float seconds, uint32_t frame) {
    FrameData f{};
    const float width = float(std::max(1u, extent.width)), height = float(std::max(1u, extent.height));
    const float aspect = width / height;
    // Camera-relative: the eye at the origin, the view direction taken in double.
    f.view = glm::lookAt(glm::vec3(0.0f), glm::vec3(camera.target - camera.position), camera.view_up());
    f.proj_unjittered = camera.projection(aspect);
    f.proj = f.proj_unjittered;
    if (jitter_) {
        const glm::vec2 px = jitter_pixels(frame);
        const glm::vec2 ndc = 2.0f * px / glm::vec2(width, height);
        // x_clip += ndc.x * w_clip, where w_clip = -z_view: the third column's x and y.
        f.proj[2][0] -= ndc.x;
        f.proj[2][1] -= ndc.y;
        f.jitter = glm::vec4(px, ndc);
    }
    f.view_proj = f.proj * f.view;
    f.inv_proj = glm::inverse(f.proj);
    f.inv_view = glm::transpose(f.view); // a rotation
    f.camera_pos = glm::vec4(glm::vec3(camera.position), 1.0f);
    const glm::vec3 to_light = glm::mat3(f.view) * -light.direction;
    f.light_dir_view =
        glm::vec4(glm::length(to_light) > 0 ? glm::normalize(to_light) : glm::vec3(0, 0, 1), 0.0f);
    f.light_color = glm::vec4(light.color, 1.0f);
    f.proj_scale = glm::vec4(1.0f / f.proj[0][0], 1.0f / f.proj[1][1], camera.near, camera.far);
    f.viewport = glm::vec4(width, height, 1.0f / width, 1.0f / height);
    f.time = glm::vec4(seconds, float(frame), 0.0f, 0.0f);

    if (!has_previous_) {
        previous_position_ = camera.position;
        previous_view_ = f.view;
        previous_proj_ = f.proj;
        previous_jitter_ = f.jitter;
    }
    f.prev_jitter = previous_jitter_;
    const glm::dvec3 motion = camera.position - previous_position_;
    f.camera_motion = glm::vec4(glm::vec3(motion), 0.0f);
    f.prev_view = previous_view_;
    f.prev_proj = previous_proj_;
    f.prev_view_proj = previous_proj_ * previous_view_;
    // relative + motion = world - previous camera position: the previous frame's relative space.
    f.reproject = f.prev_view_proj * glm::translate(glm::mat4(1.0f), glm::vec3(motion));
    f.temporal = glm::vec4(float(frame), float(since_reset_), jitter_ ? 1.0f : 0.0f, 0.0f);

    has_previous_ = true;
    ++since_reset_;
    previous_position_ = camera.position;
    previous_view_ = f.view;
    previous_proj_ = f.proj;
    previous_jitter_ = f.jitter;
    return f;
}

FrameData widened(const FrameData& f, float widen) {
    FrameData w = f;
    const glm::mat4 squeeze = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f / widen, 1.0f / widen, 1.0f));
    w.proj = squeeze * f.proj;
    w.view_proj = squeeze * f.view_proj;
    w.inv_proj = glm::inverse(w.proj);
    w.proj_scale.x = f.proj_scale.x * widen;
    w.proj_scale.y = f.proj_scale.y * widen;
    w.prev_proj = squeeze * f.prev_proj;
    w.prev_view_proj = squeeze * f.prev_view_proj;
    w.reproject = squeeze * f.reproject;
    w.proj_unjittered = squeeze * f.proj_unjittered;
    w.jitter.z = f.jitter.z / widen;
    w.jitter.w = f.jitter.w / widen;
    w.prev_jitter.z = f.prev_jitter.z / widen;
    w.prev_jitter.w = f.prev_jitter.w / widen;
    return w;
}

// The corners of `f`'s frustum from the eye out to `range` world units (camera-relative).
std::array<glm::vec3, 8> frustum_corners(const FrameData& f, float range) {
    std::array<glm::vec3, 8> out{};
    const float near = std::max(f.proj_scale.z, 1e-4f);
    const float far = std::min(range, f.proj_scale.w > 0.0f ? f.proj_scale.w : range);
    const glm::mat3 to_relative = glm::transpose(glm::mat3(f.view));
    for (int i = 0; i < 8; ++i) {
        const float d = (i & 4) ? far : near;
        const glm::vec3 p_view((i & 1 ? 1.0f : -1.0f) * f.proj_scale.x * d, (i & 2 ? 1.0f : -1.0f) * f.proj_scale.y * d, -d);
        out[size_t(i)] = to_relative * p_view;
    }
    return out;
}

FrameData sun_frame(const FrameData& f, const scene::Aabb& bounds, const scene::Light& light, float view_range) {
    FrameData s = f;
    const glm::vec3 dir = glm::length(light.direction) > 0.0f ? glm::normalize(light.direction) : glm::vec3(0, -1, 0);
    const glm::vec3 up = std::abs(dir.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::mat4 rotation = glm::lookAt(glm::vec3(0.0f), dir, up);
    const scene::Aabb in_light = scene::transform_aabb(bounds, rotation);
    glm::vec3 lo = in_light.valid() ? in_light.min : glm::vec3(-1.0f);
    glm::vec3 hi = in_light.valid() ? in_light.max : glm::vec3(1.0f);
    if (view_range > 0.0f && in_light.valid()) {
        // Across the light: the visible part of the scene only (the frustum's box in light space,
        // clipped to the scene's); along it, the whole scene, so casters outside the view still cast.
        glm::vec3 vlo(INFINITY), vhi(-INFINITY);
        for (const glm::vec3& c : frustum_corners(f, view_range)) {
            const glm::vec3 l = glm::mat3(rotation) * c;
            vlo = glm::min(vlo, l), vhi = glm::max(vhi, l);
        }
        const glm::vec2 clo = glm::max(glm::vec2(lo), glm::vec2(vlo)), chi = glm::min(glm::vec2(hi), glm::vec2(vhi));
        if (clo.x < chi.x && clo.y < chi.y) lo.x = clo.x, lo.y = clo.y, hi.x = chi.x, hi.y = chi.y;
    }
    // A margin, so geometry on the box's faces is inside it.
    const glm::vec3 pad = 0.01f * glm::max(hi - lo, glm::vec3(1e-3f)) + 1e-3f;
    lo -= pad, hi += pad;
    const glm::vec3 centre = 0.5f * (lo + hi), half = 0.5f * (hi - lo);
    // Light view: centred on the box. Orthographic: x, y to [-1, 1]; z (the light looks along -z) to
    // depth 1 at hi.z (towards the light) and 0 at lo.z.
    s.view = glm::translate(glm::mat4(1.0f), -centre) * rotation;
    glm::mat4 proj(1.0f);
    proj[0][0] = 1.0f / half.x;
    proj[1][1] = -1.0f / half.y; // y flipped as Camera::projection flips it: the same winding
    proj[2][2] = 0.5f / half.z;
    proj[3][2] = 0.5f;
    s.proj = s.proj_unjittered = proj;
    s.view_proj = proj * s.view;
    s.inv_proj = glm::inverse(proj);
    s.inv_view = glm::inverse(s.view);
    s.proj_scale = glm::vec4(half.x, half.y, 0.0f, 2.0f * half.z);
    s.light_dir_view = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
    s.prev_view = s.view, s.prev_proj = proj, s.prev_view_proj = s.view_proj, s.reproject = s.view_proj;
    s.camera_motion = glm::vec4(0.0f);
    s.jitter = s.prev_jitter = glm::vec4(0.0f); // neither this camera's projection nor its reproject jitters
    s.temporal.z = 0.0f;
    return s;
}

FrameData fixed_frame(const FrameData& f, const glm::dvec3& main_position, const glm::dvec3& position,
                      const glm::dvec3& target, float fov_y, float aspect, const scene::Aabb& bounds) {
    FrameData c = f;
    scene::Camera cam;
    cam.position = position;
    cam.target = target;
    cam.fov_y = fov_y;
    // Near and far around the scene as this camera sees it (bounds are relative to the main eye).
    const glm::vec3 eye = glm::vec3(position - main_position);
    if (bounds.valid()) {
        cam.position = glm::dvec3(eye);
        cam.target = glm::dvec3(eye) + (target - position);
        cam.fit_depth_range(bounds);
    }
    const glm::mat4 rotation = glm::lookAt(glm::vec3(0.0f), glm::vec3(target - position), cam.view_up());
    c.view = rotation * glm::translate(glm::mat4(1.0f), -eye);
    c.proj = c.proj_unjittered = cam.projection(aspect);
    c.view_proj = c.proj * c.view;
    c.inv_proj = glm::inverse(c.proj);
    c.inv_view = glm::inverse(c.view);
    c.camera_pos = glm::vec4(glm::vec3(position), 1.0f);
    c.light_dir_view = glm::vec4(glm::mat3(rotation) * glm::vec3(glm::transpose(glm::mat3(f.view)) * glm::vec3(f.light_dir_view)), 0.0f);
    c.proj_scale = glm::vec4(1.0f / c.proj[0][0], 1.0f / c.proj[1][1], cam.near, cam.far);
    c.prev_view = c.view, c.prev_proj = c.proj, c.prev_view_proj = c.view_proj, c.reproject = c.view_proj;
    c.camera_motion = glm::vec4(0.0f);
    c.jitter = c.prev_jitter = glm::vec4(0.0f);
    c.temporal.z = 0.0f;
    return c;
}

} // namespace shroud::render
