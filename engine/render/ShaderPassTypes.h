// Pass types declared by their shader, so a user adds a pass with a shader and a few lines of graph
// file and no C++:
//
//   [passes.fog]
//   type = "fullscreen"            # a fragment shader over its colour outputs; or "compute"
//   shader = "fog.frag"            # beside the graph file, else in the shader folder
//   sampled = { scene = "lit", depth = "linear_depth" }
//   color = { out = "fogged" }
//   params = { density = 0.05, color = [0.6, 0.65, 0.7] }
//
//   [passes.shadow_map]
//   type = "scene"                 # draws the scene's meshes
//   camera = "sun"                 # a [cameras] entry; else the main camera
//   vertex = "my.vert"             # optional: the engine's ssao/scene.vert by default
//   shader = "my.frag"             # optional: none draws depth only
//   depth = { depth = "shadow_map" }
//   params = { cull = "front", depth_bias = -2.0 }
//
// The shader's reflection is the declaration: every sampled image (`sampler2D`) is a sampled slot,
// every storage image a storage slot (`readonly`: storage_read), every fragment output a colour slot,
// each by its GLSL name; every member of the push constant block is a parameter of its type (float:
// number, int and uint: integer, vecN: vector of N numbers; a bool is a uint in SPIR-V, so an
// integer 0 or 1), none with a default. A
// uniform block named `Frame` receives the engine's FrameData (shaders/shared/scene.h). A compute
// pass dispatches one invocation per texel of its first written storage image, in workgroups of the
// shader's local size. Everything is on descriptor set 0. docs/writing-a-pass.md walks through one
// of each. A scene pass binds `Frame` (its camera's) and the `Instances` buffer (instances culled and
// levels of detail picked for its camera), reads the vertex attributes of render::GpuScene at
// locations 0-3, and has a `depth` slot and the state parameters below.
#pragma once

#include "engine/graph/Diagnostics.h"
#include "engine/graph/GraphDesc.h"
#include "engine/graph/PassRegistry.h"
#include "engine/shader/Limits.h"
#include "engine/shader/ShaderCompiler.h"

#include <filesystem>
#include <string_view>
#include <vector>

namespace shroud::render {

// A `scene` pass: its default vertex shader (in the shader folder), its depth slot, and the state
// parameters every scene pass has ahead of its shaders' own, in this order (their values are
// PlanPass::params[SceneState::...]).
inline constexpr std::string_view kSceneVertexShader = "ssao/scene.vert";
inline constexpr std::string_view kSceneDepthSlot = "depth";
enum class SceneState : uint32_t { cull, depth_compare, depth_bias, depth_bias_slope, depth_clamp, meshes };
inline constexpr uint32_t kSceneStateCount = 6;

struct ShaderPassOptions {
    std::filesystem::path shader_root; // include folder and the second place looked in
    std::filesystem::path cache_dir;   // SPIR-V cache; empty: none
    std::vector<std::filesystem::path>* dependencies = nullptr; // files read, appended (hot reload)
    // What the device can bind and run: every shader is checked against it before a pipeline exists.
    shader::DeviceLimits limits = shader::portable_limits();
    std::vector<shader::CompileRequest>* requests = nullptr; // each compile made, appended (hot reload)
    // The compiler child (shader::CompileOptions::compiler). Empty: glslang in this process, for the
    // shader-pass fuzzer only (it is the child of nothing; a crash there is a finding).
    std::filesystem::path compiler = shader::CompileOptions::default_compiler();
};

// For every enabled pass whose type is a from_shader placeholder (`fullscreen`, `compute`, `scene`): finds and
// compiles its shader, derives a pass type from the reflection and points the pass at it. `out`
// becomes `base` plus one type per distinct shader. A shader's own errors are reported at their line
// in the shader (the file is added to desc.files) with a note at the graph line that names it; so is
// every way it passes options.limits (shader::check_limits) or binds an image type no resource is.
// Returns false when `diags` gained an error.
bool derive_shader_pass_types(graph::GraphDesc& desc, const graph::PassRegistry& base,
                              const ShaderPassOptions& options, graph::PassRegistry& out,
                              graph::Diagnostics& diags);

// The shader folder a program uses when none is given: $SHROUD_SHADER_DIR, else the source tree's.
std::filesystem::path default_shader_root();

} // namespace shroud::render
