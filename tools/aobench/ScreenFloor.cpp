#include "tools/aobench/ScreenFloor.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace shroud::aobench {

namespace {

// A sheet through the pixel centres of a W x H linear depth image of `view` (0 = none), its triangles
// facing the camera (`towards`) or away from it, added to `s` as a mesh of its own.
void add_sheet(scene::SceneData& s, const std::vector<float>& linear_depth, uint32_t W, uint32_t H,
               const reference::ViewInfo& view, float edge_ratio, bool towards) {
    if (W < 2 || H < 2 || linear_depth.size() < size_t(W) * H) return;
    // View space to world: the view matrix is camera-relative (rotation only), so its inverse rotation
    // and the camera position take a rebuilt point back, as the reference tracer does.
    const glm::dmat3 to_world = glm::inverse(glm::dmat3(glm::mat3(view.view)));
    std::vector<scene::Vertex> vertices(size_t(W) * H);
    for (uint32_t y = 0; y < H; ++y)
        for (uint32_t x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            const double d = linear_depth[i];
            const double u = (double(x) + 0.5) / double(W), v = (double(y) + 0.5) / double(H);
            const glm::dvec3 pv((u * 2.0 - 1.0) * double(view.proj_scale.x) * d,
                                (v * 2.0 - 1.0) * double(view.proj_scale.y) * d, -d);
            const glm::dvec3 world = to_world * pv + view.camera_position;
            vertices[i] = {glm::vec3(world), glm::vec3(0, 1, 0), glm::vec2(u, v)};
        }
    const auto depth = [&](uint32_t x, uint32_t y) { return linear_depth[size_t(y) * W + x]; };
    std::vector<uint32_t> indices;
    for (uint32_t y = 0; y + 1 < H; ++y)
        for (uint32_t x = 0; x + 1 < W; ++x) {
            const float d[4] = {depth(x, y), depth(x + 1, y), depth(x, y + 1), depth(x + 1, y + 1)};
            const float lo = *std::min_element(d, d + 4), hi = *std::max_element(d, d + 4);
            if (!(lo > 0.0f) || !std::isfinite(hi) || hi > lo * (1.0f + edge_ratio)) continue;
            const uint32_t a = y * W + x, b = a + 1, c = a + W, e = c + 1;
            // A front sheet faces the camera (counter-clockwise seen from it): the tracer takes a pixel
            // whose ray along -n meets a back face first for one inside a closed mesh. A back sheet
            // (the far side of what the front sheet shows) faces away.
            for (const std::array<uint32_t, 3> t :
                 {std::array<uint32_t, 3>{a, b, c}, std::array<uint32_t, 3>{b, e, c}}) {
                const glm::dvec3 p0(vertices[t[0]].position), p1(vertices[t[1]].position),
                    p2(vertices[t[2]].position);
                const bool facing =
                    (glm::dot(glm::cross(p1 - p0, p2 - p0), view.camera_position - p0) > 0.0) == towards;
                indices.insert(indices.end(), {t[0], facing ? t[1] : t[2], facing ? t[2] : t[1]});
            }
        }
    if (indices.empty()) return;
    const uint32_t mesh = s.add_mesh(towards ? "front sheet" : "back sheet", vertices, indices);
    s.instances.push_back({mesh, glm::mat4(1.0f), glm::vec4(1.0f)});
}

} // namespace

scene::SceneData depth_sheet(const reference::GBuffer& g, const reference::ViewInfo& view, float edge_ratio) {
    scene::SceneData s;
    add_sheet(s, g.linear_depth, g.width, g.height, view, edge_ratio, true);
    return s;
}

bool layered_sheets(const scene::SceneData& scene, const reference::GBuffer& g, const reference::ViewInfo& view,
                    const FloorOptions& o, scene::SceneData& out, std::string* error) {
    out = {};
    if (o.layers <= 1 && !(o.guard > 1.0f)) {
        add_sheet(out, g.linear_depth, g.width, g.height, view, o.edge_ratio, true);
        return true;
    }
    // The guard band widens the field of view and keeps the pixel size: a W*guard x H*guard image.
    const float guard = std::max(1.0f, o.guard);
    const uint32_t W = uint32_t(std::lround(double(g.width) * guard));
    const uint32_t H = uint32_t(std::lround(double(g.height) * guard));
    reference::ViewInfo wide = view;
    wide.proj_scale.x *= float(W) / float(g.width);
    wide.proj_scale.y *= float(H) / float(g.height);
    const std::vector<std::vector<float>> layers =
        reference::trace_depth_layers(scene, wide, W, H, std::max(1u, o.layers), error);
    if (layers.empty()) return false;
    // Without a guard band layer 0 is the G-buffer itself (what the screen holds, to the bit).
    for (size_t i = 0; i < layers.size(); ++i)
        add_sheet(out, i == 0 && W == g.width && H == g.height ? g.linear_depth : layers[i], W, H, wide,
                  o.edge_ratio, i % 2 == 0);
    return true;
}

} // namespace shroud::aobench
