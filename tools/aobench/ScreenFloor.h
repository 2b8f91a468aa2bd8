// How much of the reference's occlusion the screen shows: the reference AO traced against the depth
// buffer alone. depth_sheet() turns a G-buffer into triangles (a vertex at each pixel centre, two
// triangles per 2x2 block whose depths agree within `edge_ratio`), so the reference tracer sees exactly
// what the screen shows: one layer of thin sheets, nothing behind it, nothing off screen. Where its AO
// is much lighter than the reference's, the occlusion comes from surfaces no depth buffer holds (the
// underside of a sphere, the floor under it); an estimator that assumes surfaces are thick (SC2, GTAO)
// can guess some of it (docs/AOBENCH.md, "What one depth layer shows").
#pragma once

#include "engine/reference/ReferenceAo.h"
#include "engine/scene/Scene.h"

namespace shroud::aobench {

scene::SceneData depth_sheet(const reference::GBuffer& g, const reference::ViewInfo& view,
                             float edge_ratio = 0.1f);

// What more screen-space data would hold, traced the same way: `layers` depth layers peeled from the
// scene itself (reference::trace_depth_layers: the front, the back of what it shows, the next front
// behind that, its back) over a field of view `guard` times wider than the screen's (a guard band at
// the screen's pixel size). layers = 1 and guard = 1 give depth_sheet(). Returns false (and `error`)
// when the tracer fails.
struct FloorOptions {
    uint32_t layers = 1; // 1 to 4
    float guard = 1.0f;  // >= 1
    float edge_ratio = 0.1f;
};
bool layered_sheets(const scene::SceneData& scene, const reference::GBuffer& g, const reference::ViewInfo& view,
                    const FloorOptions& options, scene::SceneData& out, std::string* error);

} // namespace shroud::aobench
