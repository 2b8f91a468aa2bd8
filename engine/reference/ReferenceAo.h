// Ray-traced reference ambient occlusion (Embree 3, CPU) for the pixels a graph rendered.
//
// Definition (docs/AOBENCH.md): for a pixel with linear depth d > 0 and view-space normal n, its
// world position p is rebuilt from d exactly as the shaders do (FrameData::proj_scale), and
//
//     AO(p) = 1 - (1/N) * sum_i V_i * falloff(t_i / R),   falloff(x) = 1 - x^2 on [0, 1]
//
// over N cosine-weighted, stratified directions w_i of the hemisphere around n, where V_i = 1 when a
// ray from p (offset along n by epsilon(d) = 1e-4 + 2e-4 * d) in direction w_i hits a triangle within
// the AO radius R at distance t_i, else 0. The fall-off is SC2's "full occlusion near, fading to zero
// at the radius" with the engine's quadratic exponent. Sky pixels (d <= 0 or not finite) are 1.
// Any face counts, front or back, except when p is inside a closed mesh (a face seen edge-on or a
// sub-pixel pole can rebuild p a hair inside it): when the ray from p along -n first meets a back face
// (counter-clockwise = front, mirrored instances flipped), the rays pass through back faces.
//
// The triangles are the scene's (mesh vertices times instance model matrices, in double), rebased on
// the camera like Renderer::record does, so a scene far from the origin is traced as precisely as one
// at it. Pure CPU: no Vulkan.
#pragma once

#include "engine/scene/Scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shroud::reference {

// The G-buffer a graph rendered, read back to the CPU (Renderer::read_resource).
struct GBuffer {
    uint32_t width = 0, height = 0;
    std::vector<float> linear_depth; // width * height, view units, 0 = sky
    std::vector<float> normals;      // width * height * 2, octahedral view-space normals (rg16_snorm)
};

// The camera as the renderer used it: FrameData::view (camera at the origin), FrameData::proj_scale
// and the camera's world position (FrameData::camera_pos, here in double).
struct ViewInfo {
    glm::mat4 view{1.0f};
    glm::vec4 proj_scale{1.0f};
    glm::dvec3 camera_position{0.0};
};

struct ReferenceParams {
    float radius = 0.6f;   // R, world units, > 0
    uint32_t rays = 256;   // per pixel; rounded up to a square k*k for stratification
    uint32_t seed = 1;     // of the per-pixel jitter
    uint32_t threads = 0;  // 0: std::thread::hardware_concurrency()
    bool progress = false; // a progress bar on stderr
};

// falloff(x) of the definition above: 1 - x^2 for x in [0, 1], 0 beyond.
double reference_falloff(double x);

// Octahedral decode of an rg16_snorm normal, as shaders/shared/gbuffer.glsl does.
glm::dvec3 oct_decode(float x, float y);

// The reference AO image (width * height, 1 = unoccluded). Returns an empty vector and sets `error`
// when the G-buffer is inconsistent or Embree fails.
std::vector<float> compute_reference_ao(const scene::SceneData& scene, const ViewInfo& view,
                                        const GBuffer& gbuffer, const ReferenceParams& params,
                                        std::string* error);

// Depth layers along the view rays through the pixel centres of a width x height image of `view`:
// layer 0 the nearest face, then alternately the nearest back face behind the last layer (1, 3) and the
// nearest front face behind that (2): an object's thickness, then what hides behind it. Linear depth
// along -Z, 0 where a ray has no such face. A depth-peeling oracle for the AO benchmark's floor
// (tools/aobench/ScreenFloor.h); empty with `error` set when Embree fails.
std::vector<std::vector<float>> trace_depth_layers(const scene::SceneData& scene, const ViewInfo& view,
                                                   uint32_t width, uint32_t height, uint32_t count,
                                                   std::string* error);

// The SHA-256 (hex) of the tracer's sources as they were built: engine/reference/ReferenceAo.cpp,
// ReferenceAo.h and engine/scene/Random.h, concatenated in that order.
std::string_view tracer_source_sha256();

// Key of a reference image: a hash of the tracer (tracer_source_sha256()), the scene geometry
// (vertices, indices, meshes, instance matrices), the view, the G-buffer contents (which encode
// resolution and camera) and the parameters (not threads or progress).
// `tracer` stands for the tracer's digest (tests give another to see the key follow it).
uint64_t reference_key(const scene::SceneData& scene, const ViewInfo& view, const GBuffer& gbuffer,
                       const ReferenceParams& params, std::string_view tracer = tracer_source_sha256());

// Cache folder: $SHROUD_REFERENCE_CACHE when set, else $XDG_CACHE_HOME/shroud/reference, else
// $HOME/.cache/shroud/reference, else `fallback` (callers pass their build folder).
std::string default_cache_dir(const std::string& fallback = {});

// compute_reference_ao() through an on-disk cache in `cache_dir` (created when missing; empty = no
// cache). `from_cache` says whether the image was read rather than traced.
std::vector<float> cached_reference_ao(const scene::SceneData& scene, const ViewInfo& view,
                                       const GBuffer& gbuffer, const ReferenceParams& params,
                                       const std::string& cache_dir, std::string* error,
                                       bool* from_cache = nullptr);

} // namespace shroud::reference
