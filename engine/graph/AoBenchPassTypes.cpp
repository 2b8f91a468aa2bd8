// Declarations of the AO benchmark's pass types: the hemisphere-kernel SSAO baseline and its box blur
// (LearnOpenGL and Sascha Willems' Vulkan examples), and the fetch calibration pass that measures the
// device's texel-fetch floor for an AO pass. Record halves: engine/passes/AoBenchPasses.cpp.
// See docs/AOBENCH.md.
#include "engine/graph/PassRegistry.h"
#include "engine/graph/PassTypeHelpers.h"

namespace shroud::graph {

void add_ao_bench_types(PassRegistry& r) {
    using namespace decl;
    r.add(
        {.name = "hemisphere_ssao",
         .queue = QueueKind::graphics,
         .slots = {sampled_input("depth", kLinearDepth, "linear depth"),
                   sampled_input("normals", kNormals, "view-space normals"),
                   color_output("ao", kAo, "ambient occlusion, 1 = unoccluded")},
         .params =
             concat({integer("samples", 64, 1, 64, "kernel samples per pixel (LearnOpenGL: 64)"),
                     number("radius", 0.5, 1e-4, 1e4, "hemisphere radius, world units (LearnOpenGL: 0.5)"),
                     number("bias", 0.025, 0.0, 100.0, "depth bias of the occlusion test, world units"),
                     number("power", 1.0, 0.1, 16.0, "AO is raised to this power, unitless"),
                     number("intensity", 1.0, 0.0, 16.0, "scales the mean occlusion, unitless")},
                    ao_sampling_params({.noise_size = "side of the tiled random-rotation texture, texels",
                                        .seed = "seed of the kernel and the rotation texture",
                                        .fixed_noise = "[x, y, z]: use this view-space vector as every "
                                                       "pixel's random rotation vector (for tests); empty = "
                                                       "random"})),
         .doc = "Hemisphere-kernel SSAO (LearnOpenGL; Sascha Willems' Vulkan ssao example): the benchmark's "
                "baseline."});
    r.add(
        {.name = "box_blur",
         .queue = QueueKind::graphics,
         .slots = {sampled_input("ao", kAo, "AO to blur, any size"),
                   color_output("out", kAo, "blurred AO, any size")},
         .params = {integer("size", 4, 1, 16, "side of the box, in source texels (LearnOpenGL: 4)")},
         .doc = "Box blur of the hemisphere SSAO baseline (not depth aware); resamples to its target size."});
    r.add({.name = "fetch_calibration",
           .queue = QueueKind::graphics,
           .slots = {sampled_input("depth", kLinearDepth, "linear depth"),
                     sampled_input("normals", kNormals, "view-space normals"),
                     color_output(
                         "out", kAo,
                         "sum of the fetches (meaningless; keeps them alive); size it like the AO target")},
           .params = {integer("samples", 16, 1, 64,
                              "AO samples to mimic: 2 + 2 * samples texelFetch per pixel"),
                      number("spread_pixels", 16.0, 0.0, 4096.0,
                             "radius of the fixed spiral of fetch offsets, in G-buffer pixels")},
           .doc =
               "Does the texel fetches of an AO pass and no arithmetic: the device's fetch floor, for cost "
               "ratios."});
}

} // namespace shroud::graph
