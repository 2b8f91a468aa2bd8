// Definitions shared by C++ and GLSL. Shaders include this as `#include "shared/common.h"` (the
// `shaders/` root is an include directory); C++ includes it as "shaders/shared/common.h".
//
// How to share a struct (one header per feature, e.g. shared/tonemap.h):
//
//     #include "shared/common.h"
//     SHROUD_SHARED_BEGIN
//     struct TonemapParams {  // push constants of tonemap.frag
//         float exposure;     // linear scale applied before the curve, > 0
//         uint  operator_id;  // 0 = ACES fit, 1 = Reinhard
//     };
//     SHROUD_SHARED_END
//     #ifdef __cplusplus
//     static_assert(sizeof(shroud::shared::TonemapParams) == 8);
//     #endif
//
// and in GLSL: `layout(push_constant) uniform Push { TonemapParams params; };`. Use only 4-byte
// scalars and vec4-sized/aligned members (no vec3 in blocks) so std140/std430 and C++ layouts agree;
// on the C++ side vector and matrix members are glm's (shared/scene.h maps vec4 and mat4 to them).
#ifndef SHROUD_SHARED_COMMON_H
#define SHROUD_SHARED_COMMON_H

#ifdef __cplusplus
#include <cstdint>

#define SHROUD_SHARED_BEGIN namespace shroud::shared {
#define SHROUD_SHARED_END }
#define SHROUD_CONST inline constexpr

SHROUD_SHARED_BEGIN
using uint = std::uint32_t; // GLSL uint
SHROUD_SHARED_END

#else // GLSL

#define SHROUD_SHARED_BEGIN
#define SHROUD_SHARED_END
#define SHROUD_CONST const

#endif

SHROUD_SHARED_BEGIN
// Workgroup edge, in invocations, of the engine's 2D image compute passes (8x8 = 64 invocations).
SHROUD_CONST uint kShroudTileSize = 8u;
SHROUD_SHARED_END

#endif // SHROUD_SHARED_COMMON_H
