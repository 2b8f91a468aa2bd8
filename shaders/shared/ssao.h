// Push constants and limits of the SSAO passes (gbuffer, ssao, blur, phong, view), shared by C++ and
// GLSL. The algorithm follows Filion and McNaughton, "StarCraft II: Effects & Techniques", SIGGRAPH
// 2008 course notes, chapter 5 (section "Screen-Space Ambient Occlusion").
#ifndef SHROUD_SHARED_SSAO_H
#define SHROUD_SHARED_SSAO_H

#include "shared/common.h"
#include "shared/scene.h"

SHROUD_SHARED_BEGIN

SHROUD_CONST uint kSsaoMaxSamples = 64; // offsets in the sample kernel UBO
SHROUD_CONST uint kBlurMaxRadius = 31;  // taps on each side of the centre (kernel size 63)

// ssao.frag. Distances in world units; thresholds are fractions of the radius.
struct SsaoParams {
    float radius;            // sampling sphere radius, world units, > 0
    float epsilon;           // depth delta at or below which a sample does not occlude (fraction of radius)
    float full_threshold;    // deltas up to here occlude fully (fraction of radius)
    float no_threshold;      // deltas beyond here do not occlude (fraction of radius)
    float falloff_power;     // exponent of the fall-off between the thresholds (2: quadratic)
    float intensity;         // scales the mean occlusion, >= 0
    float normal_influence;  // 0: normals ignored; 1: occlusion scaled by 1 - dot(n, n_sample)
    float max_radius_pixels; // the projected radius is clamped to this many AO pixels
    uint sample_count;       // 1..kSsaoMaxSamples
    uint noise_size;         // side of the tiled random-normal texture, texels
    float ratio_x, ratio_y;  // G-buffer size / AO target size (1, 2 or 4 for the usual scales)
    // Occlusion across distance: AO bent to a / (b - (b - 1) a), b = 1 + (far_boost - 1) * w, w =
    // boost_pixels / (boost_pixels + the radius in AO pixels): as it is where the radius covers many
    // pixels (close up), darker up to b = far_boost where it shrinks to a pixel (far away, where
    // half-resolution texels and the blur lose thin creases). far_boost 1: the same at every distance.
    float far_boost;
    float boost_pixels;
    // Back-face thickness: an object thinner than thin_limit * radius where a sample lands is thin (the
    // sample behind its back face is in free space); a thicker one counts as solid, as do objects built of
    // touching parts (steps, walls of boxes) whose inner back faces are no thickness at all.
    float thin_limit;
    // The normal term (1 - normal_influence * dot(n, n_sample)) keeps a surface from occluding itself.
    // It is meant for coplanar samples: a parallel surface lying in front of the tangent plane by more
    // than coplanar_band * radius (the step below a riser, seen through its own riser) occludes in
    // full, fading in over that band.
    float coplanar_band;
    // 1: every frame turns the random normals by its own uniformly random rotation (from the frame
    // index, Frame.temporal.x), so frames accumulated over time converge; 0: the same every frame.
    uint temporal_noise;
    // Guard band (the GUARD define): the samples read a G-buffer drawn by a widened camera (the main
    // camera's field of view this many times as wide, the screen at its centre), so geometry just off
    // screen occludes. 1 without one.
    float guard_widen;
};

// blur.frag: a depth- and normal-aware Gaussian, X, Y or 2D.
struct BlurParams {
    float step_x, step_y;   // tap step in AO texels (1, 0), (0, 1) or (1, 1) for 2D
    int radius;             // taps on each side, 0..kBlurMaxRadius (kernel size = 2 * radius + 1)
    int interleave;         // 1: every tap; k > 1: every k-th tap, phase from the pixel position
    float sigma;            // Gaussian sigma, in taps
    float depth_threshold;  // max |d_tap - d_centre| / d_centre for a tap to count
    float normal_threshold; // min dot(n_tap, n_centre) for a tap to count
    int two_d;              // 1: square kernel (radius x radius), else 1D along step
    float target_w, target_h; // size of the render target, pixels
    float pad0, pad1;
};

// blur_packed.frag and ao_upsample.frag: the bilateral thresholds (the kernel is compiled in).
struct PackedBlurParams {
    float depth_threshold;    // max |d_tap - d_centre| / d_centre for a tap to count
    float normal_threshold;   // min dot(n_tap, n_centre) for a tap to count
    float target_w, target_h; // size of the render target, pixels
};

// phong.frag: forward Phong with the AO in the ambient term (SC2 notes: ambient 0.3, diffuse 0.6,
// specular 0.9, shininess 64; only ambient is occluded unless the options say more).
struct PhongParams {
    float ambient, diffuse, specular, shininess;
    float ao_strength;  // 0: AO ignored, 1: AO applied
    uint occlude_flags; // bit 0: ambient, bit 1: diffuse, bit 2: specular
    // HAS_SHADOW: the point tested against the shadow map moves this many of its texels along the
    // normal; a shadow takes this fraction of the diffuse and specular light. (Whether an AO image and
    // a shadow map are bound are the HAS_AO and HAS_SHADOW defines.)
    float shadow_bias, shadow_strength;
    // Packed reduced-resolution AO only: the upsampling thresholds (see shared/ao_upsample.glsl).
    float ao_depth_threshold;  // relative
    float ao_normal_threshold; // dot product
    uint shadow_unused;        // (the filter is the SHADOW_FILTER define: one variant per filter)
    float shadow_map_size;     // HAS_SHADOW: the shadow map's larger side, texels
};

// view.frag: debug views.
struct ViewParams {
    uint mode;         // 0 colour, 1 linear depth, 2 normals, 3 ao (grey), 4 packed ao (grey)
    float depth_scale; // linear depth shown as 1 - exp(-depth * depth_scale)
    float target_w, target_h; // size of the render target, pixels
};

SHROUD_SHARED_END

#ifdef __cplusplus
static_assert(sizeof(shroud::shared::SsaoParams) == 72);
static_assert(sizeof(shroud::shared::BlurParams) == 48);
static_assert(sizeof(shroud::shared::ViewParams) == 16);
static_assert(sizeof(shroud::shared::PackedBlurParams) == 16);
static_assert(sizeof(shroud::shared::PhongParams) == 48);
#endif

#endif
