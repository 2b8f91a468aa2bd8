// The shape of the RTS map, shared by the asset generator (tools/assetgen, which turns it into
// assets/models/terrain.glb) and the simulation (which places bases and props on it). Two players in
// opposite corners, each with a high main base, a middle natural expansion one cliff below and ramps
// down to the low ground; a central mesa without ramps and a high rim around the map. Player B's
// features are player A's mirrored through the origin ((x, z) -> (-x, -z)).
//
// All lengths are world units; the map spans kMapMin..kMapMax in x and z, y is up.
#pragma once

#include <array>

namespace shroud::sim::layout {

inline constexpr float kMapMin = -64.0f;
inline constexpr float kMapMax = 64.0f;
inline constexpr int kCells = 128; // heightfield cells per side (129 x 129 vertices, 1 unit apart)

// Levels, in world units above the base.
inline constexpr float kLow = 0.0f;
inline constexpr float kMid = 2.5f;
inline constexpr float kHigh = 5.0f;
inline constexpr float kRim = 7.5f;
inline constexpr float kCliffWidth = 1.5f; // horizontal run of a cliff (about 60 degrees)
inline constexpr float kRimInset = 3.0f;   // the rim starts this far inside the map edge

struct Plateau {
    float x, z;   // centre
    float radius; // mean radius; the edge wobbles by up to +-wobble
    float wobble;
    float level; // height of the top
    float phase; // of the wobble, radians
};

// A ramp rises linearly from `bottom` (at level `low`) to `top` (at level `high`), `width` wide.
struct Ramp {
    float bottom_x, bottom_z;
    float top_x, top_z;
    float width;
    float low, high;
};

// Player A's plateaus and ramps (player B's are mirrored).
inline constexpr Plateau kMainA{-38.0f, 38.0f, 20.0f, 1.2f, kHigh, 0.3f};
inline constexpr Plateau kNaturalA{-38.0f, 9.0f, 15.0f, 1.0f, kMid, 1.7f};
inline constexpr Ramp kMainRampA{-30.0f, 11.0f, -30.0f, 22.5f, 6.0f, kMid, kHigh};
inline constexpr Ramp kNaturalRampA{-16.0f, 2.0f, -28.0f, 2.0f, 7.0f, kLow, kMid};
inline constexpr Plateau kCentralMesa{0.0f, 0.0f, 7.0f, 1.5f, kMid, 0.9f};

// Where the simulation puts player A's buildings (B's are mirrored).
inline constexpr std::array<float, 2> kCommandCenterA{-42.0f, 42.0f};
inline constexpr std::array<float, 2> kBarracksA{-29.0f, 46.0f};
inline constexpr std::array<float, 2> kNaturalCommandCenterA{-42.0f, 5.0f};

inline constexpr Plateau mirrored(const Plateau& p) {
    return {-p.x, -p.z, p.radius, p.wobble, p.level, p.phase + 1.0f};
}
inline constexpr Ramp mirrored(const Ramp& r) {
    return {-r.bottom_x, -r.bottom_z, -r.top_x, -r.top_z, r.width, r.low, r.high};
}

} // namespace shroud::sim::layout
