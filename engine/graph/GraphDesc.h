// GraphDesc: what a graph file says, as plain data, before any checking.
//
// Strings live only here, at the data edge. The compiler resolves every name once into indices; the
// compiled plan and the executor never look a name up. Missing fields mean defaults (sokol style).
// Every value keeps the SourceLoc it came from, so the compiler can point at it.
#pragma once

#include "engine/graph/Diagnostics.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace shroud::graph {

// How a pass uses a resource. The file names it; stages, accesses, layouts and usage flags are derived.
// A new enumerator needs kAccessCount raised and a row in kAccessNames (GraphDesc.cpp).
enum class Access : uint8_t {
    sampled,      // read through a sampler in a shader
    storage_read, // read as a storage image
    storage,      // written (and possibly read) as a storage image
    color,        // color attachment, written
    depth,        // depth attachment, tested and written
    depth_read,   // depth attachment, tested only (read-only layout)
};
constexpr uint32_t kAccessCount = 6;
const char* access_name(Access a);
// Inline: the compiler asks it in its inner loops.
constexpr bool access_writes(Access a) {
    return a == Access::storage || a == Access::color || a == Access::depth;
}

// Where an imported resource comes from. Imported resources are not allocated by the graph.
// A new enumerator needs a row in kImportNames (GraphDesc.cpp).
enum class ImportKind : uint8_t {
    none,      // transient: owned, allocated and aliased by the graph
    swapchain, // the image being presented this frame; ends in PRESENT_SRC_KHR
    external,  // an image the caller provides (a read-back target, a texture); ends in its last-use layout
    history,   // persistent across frames (owned by the graph, never aliased); contents survive
};
const char* import_name(ImportKind k);

struct ResourceDesc {
    std::string name;
    SourceLoc loc;
    std::string format; // a name from Format.h; empty for the swapchain (its format comes at compile time)
    SourceLoc format_loc;
    // Size: absolute when width/height are set, else relative to the output extent by scale (>0).
    uint32_t width = 0, height = 0;
    float scale_x = 1.0f, scale_y = 1.0f;
    SourceLoc size_loc;
    // Clear colour, or {depth, stencil, 0, 0}. Depth is reverse Z (scene::kDepthFar = 0 is the far
    // plane, 1 the near plane): a depth buffer for the scene passes is cleared to 0.
    std::optional<std::array<float, 4>> clear;
    SourceLoc clear_loc;
    ImportKind import = ImportKind::none;
    SourceLoc import_loc;
    // A history of two images (`images = 2`): its readers see last frame's image while its writers
    // write this frame's, so one pass may read and write it; the executor swaps the two every frame.
    uint32_t images = 1;
    SourceLoc images_loc;
};

// One `slot = "resource"` entry of a pass, under the access kind's table.
struct SlotUse {
    Access access = Access::sampled;
    std::string slot;
    SourceLoc slot_loc;
    std::string resource;
    SourceLoc resource_loc;
};

using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>>;

// How param_value_text writes a value. `plan`: the plan's text, the golden-file format (numbers as
// %g, arrays in full). `message`: diagnostics (numbers as number_text; arrays as [...], the message
// names the element at fault).
enum class ValueText : uint8_t { plan, message };
std::string param_value_text(const ParamValue& v, ValueText style);
// A number in a diagnostic as a person would write it: 64, 0.5, -0.25 (up to 10 significant digits).
std::string number_text(double x);

struct ParamDesc {
    std::string name;
    ParamValue value;
    SourceLoc loc;     // the value (type and range errors)
    SourceLoc key_loc; // the name (unknown parameters); line 0: use loc
    // `name = { from = "value" }`: the graph's shared value of that name ([values]), resolved when the
    // graph is compiled (after overrides, so `--set value=...` reaches every pass that reads it).
    std::string from;
};

struct NameRef {
    std::string name;
    SourceLoc loc;
};

struct PassDesc {
    std::string name;
    SourceLoc loc;
    std::string type;
    SourceLoc type_loc;
    // Pass types declared by their shader (`fullscreen`, `compute`): the shader file, relative to the
    // graph file that names it, else to the shader folder.
    std::string shader;
    SourceLoc shader_loc;
    // `scene` passes: the vertex shader (found as `shader` is); empty = the engine's ssao/scene.vert.
    std::string vertex;
    SourceLoc vertex_loc;
    std::vector<SlotUse> uses;
    std::vector<ParamDesc> params;
    std::vector<NameRef> after; // explicit ordering: this pass runs after each named pass
    NameRef camera;             // scene passes: the [cameras] entry it draws from; empty = the main camera
    // Compute passes declared by their shader: `dispatch = "resource"` (one invocation per texel of a
    // resource the pass binds) or `dispatch = [x, y, z]` (workgroup counts); default: over its first
    // written storage image.
    NameRef dispatch_over;
    std::array<uint32_t, 3> dispatch_groups{0, 0, 0}; // 0: not given
    SourceLoc dispatch_loc;
    bool side_effect = false;   // kept even when no output needs it
    bool enabled = true;        // a variant may switch a pass off; disabled passes do not exist
};

// `pass.slot` in a graph file: a slot of a pass, by name. The parser checks that the pass binds it.
struct SlotRef {
    std::string pass, slot; // both empty when not declared, or not well formed (reported when read)
    SourceLoc loc;          // of the declaration; line 0 when there is none
};

// A named debug view: rebinds a slot of the pass that presents (its own `slot`, else the graph's
// `view_slot`) to a resource and sets parameters. Selected by `view = "name"` in the file or on the
// command line.
struct ViewDesc {
    std::string name;
    SourceLoc loc;
    SlotRef slot;         // after parsing, the graph's view_slot unless the view names its own
    std::string resource; // empty: keep the binding
    SourceLoc resource_loc;
    std::vector<std::pair<std::string, ParamDesc>> params; // (pass name, parameter)
};

// A camera besides the main one (`[cameras.name]`), for scene passes that draw from it (`camera =
// "name"` on the pass). Each camera culls the scene and picks levels of detail for its own frustum; its
// matrices fill the Frame block of the passes that draw from it.
//   widened: the main camera with a field of view `widen` times as wide (the tangent of each
//            half-angle scaled), the screen at its centre: a guard band for screen-space effects.
//   sun:     an orthographic camera looking along the scene's light: a directional light's shadow map.
//            `fit = "scene"`: its box holds every instance, each frame; `fit = "view"`: across the light
//            it holds the main camera's frustum up to `range` world units (so a shadow map's texels go
//            where the player looks), along the light still every instance that can cast into it.
//   fixed:   a perspective camera at world `position` looking at `target`, `fov` degrees vertically,
//            near and far fitted to the scene; its aspect `aspect`, else the output's.
inline constexpr size_t kMaxCameras = 8; // [cameras] entries a graph may declare
enum class CameraKind : uint8_t { widened, sun, fixed };
enum class SunFit : uint8_t { scene, view };
struct CameraDesc {
    std::string name;
    SourceLoc loc;
    CameraKind kind = CameraKind::widened;
    double widen = 1.25; // widened only
    SunFit fit = SunFit::scene; // sun only
    double range = 100.0;       // sun, fit view: world units
    std::array<double, 3> position{}, target{}; // fixed only: world units
    double fov = 60.0;    // fixed: degrees
    double aspect = 0.0;  // fixed: width / height; 0: the output's
};
struct GraphDesc {
    std::vector<std::string> files; // SourceLoc::file indexes this; [0] is the top-level file
    std::vector<ResourceDesc> resources;
    std::vector<PassDesc> passes; // in declaration order (included files first), which breaks ties
    std::vector<NameRef> outputs;
    SourceLoc outputs_loc;
    std::vector<ViewDesc> views;
    std::vector<CameraDesc> cameras; // in declaration order (merged includes first)
    // `[values]`: shared values several passes read (`param = { from = "name" }`), written once; an
    // including file's value replaces an included one's. Their `name` and `value` and `loc`.
    std::vector<ParamDesc> values;
    NameRef default_view; // empty name: no view applied
    SlotRef view_slot;    // `view_slot = "pass.slot"`: what views rebind unless they name their own
    // `jitter = true`: the projection moves by a sub-pixel offset each frame (Halton 2, 3), for passes
    // that accumulate over time; Frame.jitter and Frame.proj_unjittered describe it.
    bool jitter = false;
};

} // namespace shroud::graph
