#include "tools/aobench/ScreenFloor.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace shroud::aobench {

scene::SceneData depth_sheet(const reference::GBuffer& g, const reference::ViewInfo& view, float edge_ratio) {
    scene::SceneData s;
    const uint32_t W = g.width, H = g.height;
    if (W < 2 || H < 2 || g.linear_depth.size() < size_t(W) * H) return s;
    // View space to world: the view matrix is camera-relative (rotation only), so its inverse rotation
    // and the camera position take a rebuilt point back, as the reference tracer does.
    const glm::dmat3 to_world = glm::inverse(glm::dmat3(glm::mat3(view.view)));
    std::vector<scene::Vertex> vertices(size_t(W) * H);
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            const double d = g.linear_depth[i];
            const double u = (double(x) + 0.5) / double(W), v = (double(y) + 0.5) / double(H);
            const glm::dvec3 pv((u * 2.0 - 1.0) * double(view.proj_scale.x) * d,
                                (v * 2.0 - 1.0) * double(view.proj_scale.y) * d, -d);
            const glm::dvec3 world = to_world * pv + view.camera_position;
            vertices[i] = {glm::vec3(world), glm::vec3(0, 1, 0), glm::vec2(u, v)};
        }
    const auto depth = [&](uint32_t x, uint32_t y) { return g.linear_depth[size_t(y) * W + x]; };
    std::vector<uint32_t> indices;
    for (uint32_t y = 0; y + 1 < H; ++y)
        for (uint32_t x = 0; x + 1 < W; ++x) {
            const float d[4] = {depth(x, y), depth(x + 1, y), depth(x, y + 1), depth(x + 1, y + 1)};
            const float lo = *std::min_element(d, d + 4), hi = *std::max_element(d, d + 4);
            if (!(lo > 0.0f) || !std::isfinite(hi) || hi > lo * (1.0f + edge_ratio)) continue;
            const uint32_t a = y * W + x, b = a + 1, c = a + W, e = c + 1;
            // Front faces towards the camera (counter-clockwise seen from it): the tracer takes a pixel
            // whose ray along -n meets a back face first for one inside a closed mesh.
            for (const std::array<uint32_t, 3> t :
                 {std::array<uint32_t, 3>{a, b, c}, std::array<uint32_t, 3>{b, e, c}}) {
                const glm::dvec3 p0(vertices[t[0]].position), p1(vertices[t[1]].position),
                    p2(vertices[t[2]].position);
                const bool facing = glm::dot(glm::cross(p1 - p0, p2 - p0), view.camera_position - p0) > 0.0;
                indices.insert(indices.end(), {t[0], facing ? t[1] : t[2], facing ? t[2] : t[1]});
            }
        }
    if (indices.empty()) return s;
    const uint32_t mesh = s.add_mesh("depth sheet", vertices, indices);
    s.instances.push_back({mesh, glm::mat4(1.0f), glm::vec4(1.0f)});
    return s;
}

} // namespace shroud::aobench
