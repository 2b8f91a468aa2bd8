// The path mode of shroud-aobench (--inspect GRAPH --path N): every camera moves along a path of N
// frames (an orbit about its target) from a reset of the graph's histories, and each frame is scored
// against its own reference. What it measures is what time does to an AO graph (docs/AOBENCH.md,
// "Along a path"):
// Flicker and ghosting are taken over the same frames as the converged RMSE.
//   - converged RMSE: the RMS of the frames' RMSE from `converged_from` on;
//   - flicker: the RMS, over pixels that show the same surface in two consecutive frames (linear depth
//     within 2%), of the AO's change from one frame to the next minus the reference's own change;
//   - ghosting: the RMSE over pixels disoccluded in the last 4 frames (their depth 10% or more away
//     from what the same pixel showed in one of those frames, or sky there).
// Objects move too where the options name a Motion (the suite's units, a table, a panel: SuiteScene::
// motions): every frame the renderer's scene holds them where they are on that frame, so the
// G-buffer's motion vectors follow them and the frame's reference is traced against them.
#pragma once

#include "engine/reference/ReferenceAo.h"
#include "tools/aobench/AoHarness.h"
#include "tools/aobench/Sweep.h"

#include <string>
#include <vector>

namespace shroud::aobench {

struct PathOptions {
    uint32_t frames = 16;         // along each camera's path
    double degrees = 0.5;         // the orbit's step per frame, about the camera's target
    uint32_t converged_from = 8;  // frames before this one are the history's warm-up
    std::string graph;            // the graph file
    std::vector<std::string> overrides;
    std::string ao = "ao";        // the AO resource scored
    std::string cache;            // the reference cache
    reference::ReferenceParams reference;
    std::vector<Motion> motions; // what moves besides the camera (indices into the scene's instances)
};

struct PathScore {
    double first_rmse = 0;     // frame 0 (no history)
    double converged_rmse = 0; // RMS of the frames' RMSE from converged_from on
    double flicker = 0;        // see above
    double ghosting = 0;       // RMSE over recently disoccluded pixels (NaN when there are none)
    double ghost_share = 0;    // those pixels' share of the geometry pixels
};

// The camera `camera` turned about its target by `degrees` (about world up).
scene::Camera orbit(const scene::Camera& camera, double degrees);

// `still` (the instances at frame 0) with every Motion applied `frame` times, into `out` (resized to
// still's size; instances no motion names are copied). False when a motion names an instance that
// does not exist.
bool move_instances(const std::vector<scene::Instance>& still, const std::vector<Motion>& motions,
                    uint32_t frame, std::vector<scene::Instance>& out);

// Scores one camera's path. The harness holds the camera's scene; the graph is loaded again first.
// The scene's instances are moved by o.motions frame by frame and put back as they were on return.
bool score_path(AoHarness& h, const PathOptions& o, const scene::Camera& camera, PathScore& out,
                std::string* error);

} // namespace shroud::aobench
