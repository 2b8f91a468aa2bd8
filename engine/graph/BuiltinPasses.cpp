// Declarations of the built-in pass types: slots, accepted formats and parameters.
// The record halves live in engine/passes/, registered under the same names.
#include "engine/graph/PassRegistry.h"
#include "engine/graph/CompiledGraph.h"
#include "engine/graph/PassTypeHelpers.h"

namespace shroud::graph {

// Declared in engine/graph/AoBenchPassTypes.cpp: the baseline AO technique and the fetch calibration pass.
void add_ao_bench_types(PassRegistry& r);
// Declared in engine/graph/UiPassTypes.cpp: the Dear ImGui overlay.
void add_ui_types(PassRegistry& r);

namespace {

using namespace decl;

// ---- What the SSAO types check of their place in the plan (PlanCheck) ----------------------------------

bool packed(const PlanCheck& c, const char* slot) {
    return c.format(slot) == VK_FORMAT_R16G16B16A16_SFLOAT;
}

void check_back_depth(const PlanCheck& c) {
    c.same_size("front", "back_depth");
}

// The guard band's three images come from one camera's passes; back_depth then stays unbound.
void check_ssao(const PlanCheck& c) {
    if (c.bound("guard_depth")) {
        if (!c.bound("guard_normals"))
            c.error("guard_depth", "slot guard_depth is bound but guard_normals is not: the guard band's samples "
                                   "read both (the G-buffer of one widened camera)");
        if (c.bound("back_depth"))
            c.error("back_depth", "with a guard band the samples' thickness comes from guard_back_depth (drawn by "
                                  "the same camera); leave back_depth unbound");
        c.same_size("guard_depth", "guard_normals");
        c.same_size("guard_depth", "guard_back_depth");
        const uint32_t camera = c.writer_camera("guard_depth", Access::color);
        if (camera == kNone) c.error("guard_depth", "slot guard_depth: no pass of the graph draws its image");
        for (const char* other : {"guard_normals", "guard_back_depth"})
            if (c.bound(other) && c.writer_camera(other, Access::color) != camera)
                c.error(other, "slot " + std::string(other) +
                                   " is drawn from another camera than guard_depth; the guard band's images must "
                                   "come from one camera");
    } else if (c.bound("guard_normals") || c.bound("guard_back_depth")) {
        c.error(c.bound("guard_normals") ? "guard_normals" : "guard_back_depth",
                "slots guard_normals and guard_back_depth need guard_depth bound too");
    } else {
        c.same_size("depth", "back_depth");
    }
}

// Packed AO (rgba16_sfloat) carries its depth and normals; unpacked AO is guided by the G-buffer's.
void check_blur(const PlanCheck& c) {
    if (packed(c, "ao")) {
        if (!packed(c, "out")) c.error("out", "slot out must be rgba16_sfloat (packed) when slot ao is packed");
        c.same_size("ao", "out");
        if (c.bound("depth") || c.bound("normals"))
            c.error(c.bound("depth") ? "depth" : "normals",
                    "packed ao carries its depth and normals: leave slots depth and normals unbound");
    } else {
        if (packed(c, "out")) c.error("out", "slot out is packed (rgba16_sfloat): slot ao must be packed too");
        if (!c.bound("depth") || !c.bound("normals"))
            c.error("ao", "unpacked ao needs slots depth and normals (the full-size G-buffer)");
    }
}

void check_ao_upsample(const PlanCheck& c) {
    c.same_size("depth", "normals");
}

// The shadow map is a sun camera's: Phong projects into it with that camera's matrices.
void check_phong(const PlanCheck& c) {
    if (!c.bound("shadow")) return;
    const uint32_t camera = c.writer_camera("shadow", Access::depth);
    if (camera == kNone || camera == 0 || c.plan().cameras[camera - 1].desc.kind != CameraKind::sun)
        c.error("shadow", "slot shadow: the pass that draws its image must draw from a camera of kind sun "
                          "([cameras.<name>] kind = 'sun', and camera = '<name>' on that pass)");
}

void add_ssao_types(PassRegistry& r) {
    r.add({.name = "gbuffer",
           .queue = QueueKind::graphics,
           .slots =
               {depth_output("depth", "hardware depth buffer for the depth test (reverse Z: clear it to 0)"),
                color_output(
                    "linear_depth", kLinearDepth,
                    "view-space depth along -Z, world units; 0 where nothing was drawn (clear it to 0). "
                    "r16_sfloat: 11-bit mantissa, a step of 4 units at 5000 and overflow above 65504; "
                    "r32_sfloat: 24-bit mantissa, a step of 0.0005 at 5000"),
                color_output("normals", kNormals,
                             "view-space normal, octahedral in rg16_snorm (about 0.002 degrees of error)"),
                optional(color_output(
                    "velocity", {VK_FORMAT_R16G16_SFLOAT, VK_FORMAT_R32G32_SFLOAT},
                    "motion vectors: the fragment's uv now minus its uv in the previous frame, neither with "
                    "its frame's jitter (the previous frame drew the point at uv - velocity), from each "
                    "instance's previous transform and the camera's motion; 0 on the first frame after a "
                    "reset. Unbound: the G-buffer pays nothing for it"))},
           .params = {choice("cull", "back", {"back", "none"}, "face culling")},
           .draws_scene = true,
           .doc = "Draws the scene into linear depth and normals (SC2 notes, SSAO section, first pass)."});
    r.add({.name = "back_depth",
           .queue = QueueKind::graphics,
           .slots =
               {depth_output("depth",
                             "this pass's own depth buffer (reverse Z: clear it to 0), not the G-buffer's"),
                sampled_input("front", kLinearDepth,
                              "the G-buffer's linear depth, same size: back faces at or in front of it are "
                              "not the visible object's and are skipped"),
                color_output("back_depth", kLinearDepth,
                             "linear depth of the nearest back face behind the visible surface, world units; "
                             "0 where there is none (clear it to 0). Same size and format as front")},
           .draws_scene = true,
           .doc = "Draws the back faces of the scene (front faces culled): with the G-buffer's linear depth "
                  "it gives the thickness of the front object at each pixel, so SSAO can tell a sample "
                  "behind a thin pole from one inside a wall.",
           .check = &check_back_depth});
    r.add({.name = "depth_only",
           .queue = QueueKind::graphics,
           .slots = {depth_output("depth", "depth buffer (reverse Z: clear it to 0)")},
           .params = {choice("cull", "back", {"back", "front", "none"}, "face culling")},
           .draws_scene = true,
           .doc = "Draws the scene into a depth buffer only, with the scene passes' vertex shader and no "
                  "fragment shader: the geometry floor of a scene pass (a depth pre-pass, or a calibration "
                  "for benchmarks)."});
    r.add(
        {.name = "ssao",
         .queue = QueueKind::graphics,
         .slots = {sampled_input("depth", kLinearDepth, "linear depth"),
                   sampled_input("normals", kNormals, "view-space normals"),
                   color_output(
                       "ao", kAoOrPacked,
                       "ambient occlusion, 1 = unoccluded; any size (0.5 of the output by default). "
                       "rgba16_sfloat: packed with the linear depth and octahedral normal of its texel, "
                       "for the packed blur and ao_upsample"),
                   optional(sampled_input(
                       "back_depth", kLinearDepth,
                       "a back_depth pass's output; a sample behind the back face there is in free space "
                       "and does not occlude. Unbound: every surface is infinitely thick (SC2)")),
                   optional(sampled_input(
                       "guard_depth", kLinearDepth,
                       "a guard band: the linear depth of a gbuffer pass drawn from a widened camera "
                       "([cameras], kind widened). The samples read it (and guard_normals, "
                       "guard_back_depth) instead of depth, so geometry just off screen occludes")),
                   optional(sampled_input("guard_normals", kNormals,
                                          "the widened camera's normals (with guard_depth)")),
                   optional(sampled_input("guard_back_depth", kLinearDepth,
                                          "the widened camera's back_depth (with guard_depth; back_depth "
                                          "then stays unbound)"))},
         .params = concat(
             {integer("samples", 16, 1, 64, "samples per pixel"),
              number("radius", 0.5, 1e-4, 1e4, "radius of the sampling sphere, world units"),
              number("epsilon", 0.02, 0.0, 10.0,
                     "depth deltas at or below this do not occlude (fraction of the radius)"),
              number("full_threshold", 0.1, 0.0, 10.0,
                     "deltas up to this occlude fully (fraction of radius)"),
              number("no_threshold", 1.0, 0.0, 100.0,
                     "deltas beyond this do not occlude (fraction of radius); must exceed full_threshold"),
              number("power", 2.0, 0.1, 16.0, "exponent of the fall-off (2: quadratic, as in the SC2 notes)"),
              number("intensity", 1.0, 0.0, 16.0, "scales the mean occlusion, unitless"),
              number("normal_influence", 1.0, 0.0, 1.0,
                     "0: normals ignored; 1: each sample scaled by 1 - dot(n, n_sample)"),
              number("far_boost", 1.0, 0.1, 16.0,
                     "how much darker faint AO is bent where the radius shrinks to a pixel (1: the same at "
                     "every distance); blended in as boost_pixels / (boost_pixels + radius in AO pixels)"),
              number("boost_pixels", 8.0, 0.01, 1e4, "radius in AO pixels where half of far_boost applies"),
              number("thin_limit", 1e4, 0.0, 1e4,
                     "with back_depth: objects thinner than this (fraction of the radius) are thin, a sample "
                     "behind their back face is free; thicker ones count as solid"),
              number(
                  "coplanar_band", 1e4, 1e-3, 1e4,
                  "the normal term applies to surfaces within this (fraction of the radius) of the pixel's "
                  "tangent plane; a parallel surface further in front occludes in full"),
              boolean("temporal_noise", false,
                      "turn the random normals by a different uniformly random rotation every frame, so that "
                      "frames accumulated over time converge; off: the same pattern every frame")},
             ao_sampling_params({.noise_size = "side of the tiled random-normal texture, texels",
                                 .seed = "seed of the sample kernel and the random normals",
                                 .fixed_noise =
                                     "[x, y, z]: use this view-space vector as every pixel's random "
                                     "normal (for tests and comparisons); empty = random"})),
         .rules = {{.lower = "full_threshold",
                    .upper = "no_threshold",
                    .why =
                        "the fall-off runs from full occlusion at full_threshold to none at no_threshold"}},
         .doc = "StarCraft II SSAO (Filion and McNaughton 2008).",
         .check = &check_ssao});
    r.add({.name = "rtao",
           .queue = QueueKind::graphics,
           .slots = {sampled_input("depth", kLinearDepth, "linear depth, full size"),
                     sampled_input("normals", kNormals, "view-space normals, full size"),
                     color_output(
                         "ao", {VK_FORMAT_R16G16B16A16_SFLOAT},
                         "ambient occlusion packed with its texel's linear depth and normal (for the "
                         "packed blur and ao_upsample); any size (0.5 of the G-buffer: one ray set per "
                         "2x2 pixels)")},
           .params = {integer("rays", 16, 1, 256, "rays per AO texel, cosine-weighted about the normal"),
                      number("radius", 0.6, 1e-4, 1e4,
                             "world units: a hit at distance t < radius occludes by 1 - (t / radius)^2"),
                      boolean("temporal_noise", false,
                              "turn every pixel's rays by a different rotation every frame, so frames "
                              "accumulated over time converge; off: the same rays every frame"),
                      integer("seed", 0, 0, 1e9, "turns every pixel's ray set (another set, as good)")},
           .doc =
               "Ray-traced ambient occlusion: the benchmark reference's definition traced on the GPU "
               "against the scene's triangles (a two-level bounding volume hierarchy, rebuilt over the "
               "instances every frame), so what stands off screen or behind the visible surface occludes."});
    r.add({.name = "blur",
           .queue = QueueKind::graphics,
           .slots = {sampled_input(
                         "ao", kAoOrPacked,
                         "AO to blur, any size; rgba16_sfloat: packed (one fetch per tap), then out must be "
                         "packed and of the same size, and depth and normals stay unbound"),
                     optional(sampled_input("depth", kLinearDepth,
                                            "full-size linear depth (required unless ao is packed)")),
                     optional(sampled_input("normals", kNormals,
                                            "full-size normals (required unless ao is packed)")),
                     color_output("out", kAoOrPacked, "blurred AO, any size")},
           .params =
               {choice("direction", "x", {"x", "y", "2d"}, "separable pass along x or y, or one 2D pass"),
                integer("kernel", 31, 1, 63, "Gaussian kernel size in taps (odd; even sizes round up)"),
                number("sigma", 0.0, 0.0, 64.0, "Gaussian sigma in taps; 0 = (kernel + 1) / 6"),
                number("depth_threshold", 0.1, 0.0, 100.0,
                       "taps whose depth differs from the centre's by more than this fraction get no weight"),
                number("normal_threshold", 0.8, -1.0, 1.0,
                       "taps whose normal has a smaller dot product with the centre's get no weight"),
                integer("interleave", 1, 1, 8, "interleaved sampling: every k-th tap, phase per pixel")},
           .doc =
               "Depth- and normal-aware bilateral Gaussian blur; upsamples to its target size (unpacked AO) "
               "or blurs packed AO at its own size.",
           .check = &check_blur});
    r.add(
        {.name = "ao_upsample",
         .queue = QueueKind::graphics,
         .slots = {sampled_input("ao", {VK_FORMAT_R16G16B16A16_SFLOAT},
                                 "packed reduced-size AO (AO, linear depth, octahedral normal)"),
                   sampled_input("depth", kLinearDepth, "full-size linear depth"),
                   sampled_input("normals", kNormals, "full-size normals"),
                   color_output("out", kAo, "AO at the full size")},
         .params = {number("depth_threshold", 0.1, 0.0, 100.0,
                           "AO texels whose depth differs from the pixel's by more than this fraction get no "
                           "weight"),
                    number(
                        "normal_threshold", 0.8, -1.0, 1.0,
                        "AO texels whose normal has a smaller dot product with the pixel's get no weight")},
         .doc = "Joint bilateral upsampling of packed AO to the full size, guided by the full-size depth "
                "and normals.",
         .check = &check_ao_upsample});
    r.add(
        {.name = "phong",
         .queue = QueueKind::graphics,
         .slots = {color_output("out", "lit colour; clear it to the sky colour"),
                   depth_input("depth",
                               "the G-buffer's depth, tested read-only (reverse Z: GREATER_OR_EQUAL)"),
                   optional(sampled_input(
                       "ao", kAoOrPacked,
                       "ambient occlusion; unbound: no AO (and the AO passes are culled). rgba16_sfloat: "
                       "the packed blur's reduced-size output, upsampled here (joint bilateral)")),
                   optional(sampled_input(
                       "shadow", kDepthFormats,
                       "a directional light's shadow map: the depth a depth_only pass drew from a camera of "
                       "kind sun ([cameras]); lit where the fragment is not behind it (3x3 comparisons "
                       "averaged by default; see shadow_filter). Unbound: no shadows"))},
         .params = {number("ambient", 0.3, 0.0, 10.0, "ambient contribution"),
                    number("diffuse", 0.6, 0.0, 10.0, "diffuse contribution"),
                    number("specular", 0.9, 0.0, 10.0, "specular contribution"),
                    number("shininess", 64.0, 1.0, 4096.0, "Phong exponent"),
                    number("ao_strength", 1.0, 0.0, 1.0, "0: AO ignored, 1: AO fully applied"),
                    boolean("occlude_ambient", true, "AO occludes the ambient term"),
                    boolean("occlude_diffuse", false, "AO occludes the diffuse term too"),
                    boolean("occlude_specular", false, "AO occludes the specular term too"),
                    number(
                        "ao_depth_threshold", 0.1, 0.0, 100.0,
                        "packed AO: texels whose depth differs from the pixel's by more than this fraction "
                        "get no weight when upsampling"),
                    number("ao_normal_threshold", 0.8, -1.0, 1.0,
                           "packed AO: texels whose normal has a smaller dot product with the pixel's get no "
                           "weight when upsampling"),
                    number("shadow_bias", 1.5, 0.0, 100.0,
                           "with shadow: the point tested is moved this many shadow-map texels along its normal "
                           "(no acne on lit surfaces)"),
                    number("shadow_strength", 1.0, 0.0, 1.0,
                           "with shadow: how much of the diffuse and specular light a shadow takes away"),
                    choice("shadow_filter", "bilinear", {"bilinear", "3x3", "nearest"},
                           "with shadow: the comparisons of the 2x2 texels around the point weighted "
                           "bilinearly (by a comparison sampler where the device filters the map's format "
                           "linearly, else from four fetches compared in the shader); the nine of the 3x3 "
                           "texels, averaged (softer, nine fetches); or the nearest texel's (one fetch)")},
         .doc = "Forward Phong shading of the scene with one directional light; AO in the ambient term.",
         .check = &check_phong});
    r.add({.name = "view",
           .queue = QueueKind::graphics,
           .slots = {sampled_input("src", "image to show"), color_output("out", "target")},
           .params = {choice("mode", "color", {"color", "depth", "normals", "ao"}, "how to show src"),
                      number("depth_scale", 0.05, 0.0, 100.0,
                             "linear depth d is shown as exp(-d * depth_scale)")},
           .doc = "Shows an image: colour, linear depth, octahedral normals or AO."});
}

// A placeholder for the pass types a graph's shaders declare.
PassTypeInfo shader_declared(const char* name, QueueKind queue, const char* doc) {
    return {.name = name, .queue = queue, .doc = doc, .from_shader = true};
}

const std::vector<VkFormat> kStorageColor = {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16B16A16_SFLOAT,
                                             VK_FORMAT_R32G32B32A32_SFLOAT};

PassRegistry make_builtin() {
    PassRegistry r;
    // Placeholders: each graph gets one type per shader (render::derive_shader_pass_types).
    r.add(shader_declared(
        "fullscreen", QueueKind::graphics,
        "A fragment shader drawn over its colour outputs, declared in the graph file: shader = "
        "\"file.frag\"; its sampler2D and image2D uniforms and its outputs are the slots, its "
        "push constant members the parameters (docs/writing-a-pass.md)."));
    r.add(
        shader_declared("compute", QueueKind::compute,
                        "A compute shader over its first written storage image, declared in the graph file: "
                        "shader = \"file.comp\"; its sampler2D and image2D uniforms are the slots, its push "
                        "constant members the parameters (docs/writing-a-pass.md)."));
    r.add({.name = "triangle",
           .queue = QueueKind::graphics,
           .slots = {color_output("out", "colour target"),
                     optional({.name = "depth",
                               .accesses = kDepth,
                               .doc = "optional depth buffer, tested GREATER_OR_EQUAL (reverse Z)"})},
           .params = {vector("color", {1.0, 0.5, 0.0, 1.0}, 0.0, 1.0, {4},
                             "RGBA colour of the triangle, linear, 0..1"),
                      number("depth", 0.5, 0.0, 1.0,
                             "depth of the triangle in NDC, 0..1 (reverse Z: 1 is nearest)")},
           .doc = "Draws one triangle covering the centre of the target. A test and example pass."});
    r.add({.name = "tint",
           .queue = QueueKind::compute,
           .slots = {sampled_input("src", "image to read"),
                     storage_output("out", kStorageColor, "result, src * factor")},
           .params = {vector("factor", {1.0, 1.0, 1.0, 1.0}, {4}, "per-channel multiplier, unitless")},
           .doc = "Compute pass: out = src * factor, one invocation per texel of out."});
    r.add({.name = "blit",
           .queue = QueueKind::graphics,
           .slots = {sampled_input("src", "image to sample (bilinear, clamped)"),
                     color_output("out", "target, any size")},
           .params = {choice("channel", "rgba", {"rgba", "r", "g", "b", "a"},
                             "which channels to show; a single channel is shown as grey")},
           .doc = "Fullscreen pass that samples src into out (scales when sizes differ)."});
    PassTypeInfo scene = shader_declared(
        "scene", QueueKind::graphics,
        "Draws the scene's meshes with a vertex shader (vertex = \"file.vert\", else the engine's "
        "ssao/scene.vert) and a fragment shader (shader = \"file.frag\"; none: depth only), declared in the "
        "graph file: from any camera, with the state its parameters set (cull, depth_compare, depth_bias, "
        "depth_clamp, meshes); a depth slot and the shaders' sampler2D and image2D uniforms and outputs are "
        "the slots, their push constant members more parameters (docs/writing-a-pass.md).");
    scene.draws_scene = true;
    r.add(std::move(scene));
    add_ssao_types(r);
    add_ao_bench_types(r);
    add_ui_types(r);
    return r;
}

} // namespace

const PassRegistry& builtin_pass_registry() {
    static const PassRegistry registry = make_builtin();
    return registry;
}

} // namespace shroud::graph
