#include "game/sim/RtsCamera.h"

#include "game/sim/Terrain.h"

#include <algorithm>
#include <cmath>

namespace shroud::sim {
namespace {

float finite_or(float v, float fallback) {
    return std::isfinite(v) ? v : fallback;
}

} // namespace

RtsCamera::RtsCamera(glm::vec2 map_min, glm::vec2 map_max)
    : min_(map_min), max_(map_max), focus_((map_min + map_max) * 0.5f) {}

glm::vec2 RtsCamera::offset_xz() const {
    return glm::vec2(std::sin(yaw_), std::cos(yaw_)) * (distance_ * std::cos(kPitch));
}

void RtsCamera::update(float dt, const CameraInput& input, const Terrain& terrain) {
    dt = std::clamp(finite_or(dt, 0.0f), 0.0f, 0.25f);
    const glm::vec2 pan{std::clamp(finite_or(input.pan.x, 0.0f), -1.0f, 1.0f),
                        std::clamp(finite_or(input.pan.y, 0.0f), -1.0f, 1.0f)};
    const float zoom = std::clamp(finite_or(input.zoom, 0.0f), -20.0f, 20.0f);
    const float rotate = std::clamp(finite_or(input.rotate, 0.0f), -1.0f, 1.0f);
    aspect_ = std::clamp(finite_or(input.aspect, aspect_), 0.2f, 5.0f);

    yaw_ = std::remainder(yaw_ + rotate * kRotateSpeed * dt, 6.2831853f);
    const float before = distance_;
    distance_ = std::clamp(distance_ * std::pow(kZoomStep, zoom), kMinDistance, kMaxDistance);
    if (input.zoom_towards && std::isfinite(input.zoom_towards->x) && std::isfinite(input.zoom_towards->y)) {
        // Scaling the camera about the point keeps it under the cursor (exactly on a flat ground at
        // the focus's height; the terrain's relief moves it a little).
        const glm::vec2 p = *input.zoom_towards;
        focus_ = p + (focus_ - p) * (distance_ / before);
    }
    const glm::vec2 forward = -glm::vec2(std::sin(yaw_), std::cos(yaw_));
    const glm::vec2 right{-forward.y, forward.x};
    focus_ += (right * pan.x + forward * pan.y) * (kPanSpeed * distance_ * dt);

    const float ground = terrain.height(focus_.x, focus_.y);
    if (snap_height_) {
        focus_y_ = ground;
        snap_height_ = false;
    } else {
        focus_y_ += (ground - focus_y_) * std::min(1.0f, dt * 6.0f);
    }
    constrain(terrain);
}

std::optional<glm::vec2> RtsCamera::ground_offset(float x, float y) const {
    const glm::vec2 back = offset_xz();
    const glm::vec3 eye{back.x, distance_ * std::sin(kPitch), back.y};
    const glm::vec3 forward = glm::normalize(-eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0.0f, 1.0f, 0.0f)));
    const glm::vec3 up = glm::cross(right, forward);
    const float t = std::tan(0.5f * kFovY);
    const glm::vec3 ray = forward + right * (x * t * aspect_) + up * (y * t);
    if (ray.y >= -1e-4f) return std::nullopt;
    const glm::vec3 hit = eye + ray * (-eye.y / ray.y);
    return glm::vec2(hit.x, hit.z);
}

void RtsCamera::constrain(const Terrain& terrain) {
    // The focus must lie where the camera and the ground under the key screen points are over the map.
    const glm::vec2 offset = offset_xz();
    glm::vec2 reach_lo = glm::min(offset, glm::vec2(0.0f)), reach_hi = glm::max(offset, glm::vec2(0.0f));
    for (const glm::vec2 screen : {glm::vec2(-1.0f, 0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, -1.0f),
                                   glm::vec2(-1.0f, -1.0f), glm::vec2(1.0f, -1.0f), glm::vec2(0.0f, 1.0f),
                                   glm::vec2(-1.0f, 0.6f), glm::vec2(1.0f, 0.6f)}) {
        if (const std::optional<glm::vec2> g = ground_offset(screen.x, screen.y)) {
            reach_lo = glm::min(reach_lo, *g);
            reach_hi = glm::max(reach_hi, *g);
        }
    }
    for (int a = 0; a < 2; ++a) {
        float lo = min_[a] - reach_lo[a];
        float hi = max_[a] - reach_hi[a];
        if (lo > hi) lo = hi = 0.5f * (min_[a] + max_[a]); // the view is wider than the map
        focus_[a] = std::clamp(finite_or(focus_[a], 0.5f * (min_[a] + max_[a])), lo, hi);
    }
    focus_y_ = finite_or(focus_y_, 0.0f);
    const glm::vec2 eye = focus_ + offset;
    const float eye_y = focus_y_ + distance_ * std::sin(kPitch);
    lift_ = std::max(0.0f, terrain.height(eye.x, eye.y) + kClearance - eye_y);
}

scene::Camera RtsCamera::camera() const {
    scene::Camera c;
    const glm::vec2 eye = focus_ + offset_xz();
    c.position = {eye.x, focus_y_ + distance_ * std::sin(kPitch) + lift_, eye.y};
    c.target = {focus_.x, focus_y_, focus_.y};
    c.up = {0.0f, 1.0f, 0.0f};
    c.fov_y = kFovY;
    c.near = 0.1f;
    c.far = 400.0f;
    return c;
}

void RtsCamera::set_focus(glm::vec2 xz) {
    focus_ = {finite_or(xz.x, focus_.x), finite_or(xz.y, focus_.y)};
    snap_height_ = true;
}

void RtsCamera::set_distance(float d) {
    distance_ = std::clamp(finite_or(d, distance_), kMinDistance, kMaxDistance);
}

void RtsCamera::set_yaw(float radians) {
    yaw_ = std::remainder(finite_or(radians, yaw_), 6.2831853f);
}

} // namespace shroud::sim
