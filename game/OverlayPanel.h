// The overlay's panel: frame and per-pass GPU times, culling counts, the live AO parameters, the
// debug view, the graph chooser, and the errors of the last failed (hot) reload.
#pragma once

#include "engine/render/Renderer.h"
#include "game/LiveGraph.h"

#include <string>
#include <vector>

namespace shroud::game {

struct FrameStats {
    double frame_ms = 0.0;       // smoothed present-to-present time
    // Smoothed parts of the frame besides the GPU passes, ms: waiting for the frame slot's fence, the
    // CPU's work (events, game, overlay, recording) and acquire + submit + present.
    double wait_ms = 0.0, cpu_ms = 0.0, present_ms = 0.0;
    std::vector<double> pass_ms; // this frame's read-back (may be empty)
    uint32_t drawn = 0, culled = 0, batches = 0;
    uint32_t units = 0, selected = 0;
    VkExtent2D extent{};
    bool vsync = true, fullscreen = false;
    std::string screenshot_message;
};

// Persists between frames; the window loop reads the requests and clears them.
struct PanelState {
    bool visible = true;
    std::vector<double> pass_ms; // last GPU times read back
    bool toggle_vsync = false, toggle_fullscreen = false, screenshot = false;
    std::vector<std::string> graphs; // what the graph chooser lists, found when it opens
};

// The graph files the chooser offers: the .toml files of the graphs folder (and of the current graph's
// folder) that parse and present to a window (they import the swapchain image and write it), sorted.
std::vector<std::string> window_graphs(const std::string& current, const std::vector<std::string>& include_roots);
// The AO on and off: between the graph's own view and its `final_no_ao` view (when it has one).
// False when the graph has no such view.
bool toggle_ao(LiveGraph& live);

// Draws the panel (between Overlay::begin_frame and end_frame) and applies edits: parameter changes,
// view and graph choices rebuild the graph through `live` right away.
void draw_panel(PanelState& state, LiveGraph& live, render::Renderer& renderer, const FrameStats& stats);

} // namespace shroud::game
