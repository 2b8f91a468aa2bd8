// The two loops of shroud-rts and what they share.
#pragma once

#include "engine/render/Renderer.h"
#include "engine/vk/Context.h"
#include "game/Game.h"
#include "game/Options.h"

#include <filesystem>
#include <string>
#include <vector>

namespace shroud::game {

// The fixed time step of scripted sessions, seconds.
inline constexpr float kScriptDt = 1.0f / 30.0f;

std::string default_graph(); // assets/graphs/rts.toml in the source tree
std::string graphs_folder(); // assets/graphs/
// The graph options every mode takes from the command line (--graph, --view, --set, --include-root),
// at `extent`.
render::GraphOptions graph_options(const Options& o, VkExtent2D extent);
bool quit_requested();       // SIGINT or SIGTERM arrived: finish the frame and exit cleanly

class LiveGraph;
// What every headless mode does before its first frame: the levels of detail, the world's scene
// uploaded, the graph loaded at `extent`. False after printing what went wrong.
bool start_session(const Options& o, const Game& game, render::Renderer& renderer, LiveGraph& live,
                   VkExtent2D extent);

// The scripted session's camera input and orders for a frame (deterministic).
ControlInput scripted_input(const Game& game, uint32_t frame);
void scripted_orders(Game& game, uint32_t frame, uint32_t frames, float aspect);
// One frame of the scripted session: its orders and input, the world's instances into the renderer's
// scene, and the frame rendered offscreen into `rgba` (render_offscreen waits for it, so its slot's
// timestamps are ready). False with a message in *error.
bool render_scripted_frame(Game& game, render::Renderer& renderer, uint32_t frame, uint32_t frames, float aspect,
                           std::vector<uint8_t>& rgba, std::string* error);

int run_headless(const Options& o, vk::Context& context, Game& game, const std::filesystem::path& shaderc);
int run_window(const Options& o, Game& game, const std::filesystem::path& shaderc);
// --perf (game/Perf.cpp): per-pass GPU medians and p90 over the scripted path at each of o.perf_sizes.
int run_perf(const Options& o, vk::Context& context, const std::filesystem::path& shaderc);
// --soak (game/Soak.cpp): a long headless session with graph reloads and resizes; leaks and validation
// messages fail it.
int run_soak(const Options& o, vk::Context& context, Game& game, const std::filesystem::path& shaderc);

} // namespace shroud::game
