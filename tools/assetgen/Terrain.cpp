// The terrain: plateaus with wobbly cliff edges, ramps between levels and a rim around the map, sampled
// on a regular grid. The simulation reads the same grid back from the mesh's vertices.
#include "Models.h"

#include "game/sim/MapLayout.h"
#include "game/sim/Terrain.h"

#include <algorithm>
#include <cmath>

namespace shroud::assetgen {
namespace {

namespace layout = sim::layout;

double smoothstep01(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// 1 inside, 0 outside, a smooth cliff `kCliffWidth` wide centred on distance 0 (positive inside).
double cliff(double inside_distance) {
    return smoothstep01(inside_distance / layout::kCliffWidth + 0.5);
}

double plateau(const layout::Plateau& p, double x, double z) {
    const double dx = x - p.x, dz = z - p.z;
    const double d = std::sqrt(dx * dx + dz * dz);
    const double a = std::atan2(dz, dx);
    const double r =
        p.radius + p.wobble * (0.6 * std::sin(3.0 * a + p.phase) + 0.4 * std::sin(5.0 * a + 2.1 * p.phase));
    return p.level * cliff(r - d);
}

// A ramp is carved into whatever lies under it: along its axis the height rises linearly from `low`
// to `high` (the levels there, since both ends lie well inside their plateaus), and across it the
// height blends back to the rest over a cliff's width, which gives the ramp its side walls.
double ramp(const layout::Ramp& r, double rest, double x, double z) {
    const glm::dvec2 a{r.bottom_x, r.bottom_z}, b{r.top_x, r.top_z}, p{x, z};
    const double length = glm::length(b - a);
    const glm::dvec2 dir = (b - a) / length;
    const double u = glm::dot(p - a, dir) / length;
    if (u < 0.0 || u > 1.0) return rest;
    const double v = std::abs(dir.x * (p - a).y - dir.y * (p - a).x);
    const double along = r.low + (r.high - r.low) * u;
    return rest + (along - rest) * cliff(r.width * 0.5 - v);
}

double rim(double x, double z) {
    const double edge =
        std::min({x - layout::kMapMin, layout::kMapMax - x, z - layout::kMapMin, layout::kMapMax - z});
    const double inset = layout::kRimInset + 0.8 * std::sin(x * 0.21 + 0.4) * std::sin(z * 0.17 + 1.3);
    return layout::kRim * cliff(inset - edge);
}

// Smooth value noise in [-1, 1] with a feature size of `cell` units.
double value_noise(double x, double z, double cell, uint32_t seed) {
    const double fx = x / cell, fz = z / cell;
    const double ix = std::floor(fx), iz = std::floor(fz);
    const double tx = smoothstep01(fx - ix), tz = smoothstep01(fz - iz);
    auto corner = [&](double cx, double cz) {
        return hash01(static_cast<uint32_t>(static_cast<int32_t>(cx) + 1000),
                      static_cast<uint32_t>(static_cast<int32_t>(cz) + 1000), seed) *
                   2.0 -
               1.0;
    };
    const double a = corner(ix, iz), b = corner(ix + 1, iz), c = corner(ix, iz + 1),
                 d = corner(ix + 1, iz + 1);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * tz;
}

// Linear RGB of the ground at (x, height, z) with a normal whose y component is `up`: earth that
// darkens and greens towards the low ground, and rock on cliff faces (steeper than about 35 degrees)
// and the rim, so that a cliff reads as a cliff and not only through the AO line on its rim.
glm::dvec3 ground_color(double x, double height, double z, double up) {
    const glm::dvec3 low{0.25, 0.27, 0.17}, mid{0.38, 0.33, 0.22}, high{0.50, 0.42, 0.29};
    const glm::dvec3 rock{0.20, 0.18, 0.17};
    const double level = std::clamp(height / layout::kHigh, 0.0, 1.0) * 2.0;
    glm::dvec3 earth = level < 1.0 ? glm::mix(low, mid, smoothstep01(level)) : glm::mix(mid, high, smoothstep01(level - 1.0));
    // Patches a few units across, and a finer grain, so that flat ground shows motion when panning.
    earth *= 1.0 + 0.10 * value_noise(x, z, 5.0, 21) + 0.05 * value_noise(x, z, 1.7, 22);
    const double steep = smoothstep01((0.86 - up) / 0.16);
    const double rim = smoothstep01((height - (layout::kHigh + 0.8)) / 1.2);
    const glm::dvec3 stone = rock * (1.0 + 0.12 * value_noise(x + z, height * 3.0, 1.3, 23));
    return glm::mix(earth, stone, std::max(steep, rim));
}

} // namespace

double terrain_height(double x, double z) {
    double h = layout::kLow;
    for (const layout::Plateau& p : {layout::kMainA, layout::kNaturalA, layout::mirrored(layout::kMainA),
                                     layout::mirrored(layout::kNaturalA), layout::kCentralMesa}) {
        h = std::max(h, plateau(p, x, z));
    }
    for (const layout::Ramp& r :
         {layout::kMainRampA, layout::kNaturalRampA, layout::mirrored(layout::kMainRampA),
          layout::mirrored(layout::kNaturalRampA)}) {
        h = ramp(r, h, x, z);
    }
    h = std::max(h, rim(x, z));
    return h + 0.12 * value_noise(x, z, 7.0, 11) + 0.05 * value_noise(x, z, 2.5, 12);
}

Document terrain() {
    const int n = layout::kCells + 1;
    const double step = (layout::kMapMax - layout::kMapMin) / layout::kCells;
    std::vector<double> h(static_cast<size_t>(n) * n);
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const double x = layout::kMapMin + i * step, z = layout::kMapMin + j * step;
            // Rounded here so that the normals agree with the heights that are written.
            h[static_cast<size_t>(j) * n + i] = std::round(terrain_height(x, z) * 4096.0) / 4096.0;
        }
    }
    auto at = [&](int i, int j) {
        return h[static_cast<size_t>(std::clamp(j, 0, n - 1)) * n + std::clamp(i, 0, n - 1)];
    };
    MeshBuf mesh;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const double x = layout::kMapMin + i * step, z = layout::kMapMin + j * step;
            mesh.positions.push_back({x, at(i, j), z});
            const double ddx =
                (at(i + 1, j) - at(i - 1, j)) / ((std::min(i + 1, n - 1) - std::max(i - 1, 0)) * step);
            const double ddz =
                (at(i, j + 1) - at(i, j - 1)) / ((std::min(j + 1, n - 1) - std::max(j - 1, 0)) * step);
            mesh.normals.push_back(glm::normalize(glm::dvec3(-ddx, 1.0, -ddz)));
        }
    }
    for (uint32_t j = 0; j + 1 < static_cast<uint32_t>(n); ++j) {
        for (uint32_t i = 0; i + 1 < static_cast<uint32_t>(n); ++i) {
            const uint32_t v00 = j * n + i, v10 = v00 + 1, v01 = v00 + n, v11 = v01 + 1;
            // The simulation's rule (sim::Terrain::splits_00_11), on the heights as written.
            const auto height = [&](uint32_t v) { return static_cast<float>(mesh.positions[v].y); };
            if (sim::Terrain::splits_00_11(height(v00), height(v10), height(v01), height(v11))) {
                for (uint32_t v : {v00, v01, v11, v00, v11, v10}) mesh.indices.push_back(v);
            } else {
                for (uint32_t v : {v00, v01, v10, v10, v01, v11}) mesh.indices.push_back(v);
            }
        }
    }
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const glm::dvec3 p = mesh.positions[v];
        mesh.colors.push_back(ground_color(p.x, p.y, p.z, mesh.normals[v].y));
    }
    Document doc;
    // The colour is the vertices' (COLOR_0); the ground is nearly matte: 3% of the units' specular (a
    // highlight of the seed's strength and sharpness draws bright lines along every crease).
    doc.materials.push_back({"ground", {1.0, 1.0, 1.0, 1.0}, 0.0, 0.95, 0.03});
    doc.meshes.push_back({"terrain", {{std::move(mesh), 0}}});
    return doc;
}

} // namespace shroud::assetgen
