#include "tools/aobench/Path.h"

#include "engine/reference/Metrics.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace shroud::aobench {

scene::Camera orbit(const scene::Camera& camera, double degrees) {
    scene::Camera c = camera;
    const glm::dmat4 turn = glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::dvec3(0.0, 1.0, 0.0));
    c.position = camera.target + glm::dvec3(turn * glm::dvec4(camera.position - camera.target, 0.0));
    return c;
}

bool move_instances(const std::vector<scene::Instance>& still, const std::vector<Motion>& motions,
                    uint32_t frame, std::vector<scene::Instance>& out) {
    out = still;
    for (const Motion& m : motions) {
        glm::dvec3 centre{0.0};
        for (uint32_t i : m.instances) {
            if (i >= still.size()) return false;
            centre += glm::dvec3(glm::dmat4(still[i].model)[3]);
        }
        if (m.instances.empty()) continue;
        centre /= double(m.instances.size());
        const double f = double(frame);
        const glm::dmat4 move =
            glm::translate(glm::dmat4(1.0), centre + f * m.step) *
            glm::rotate(glm::dmat4(1.0), glm::radians(f * m.turn_degrees), glm::dvec3(0.0, 1.0, 0.0)) *
            glm::translate(glm::dmat4(1.0), -centre);
        for (uint32_t i : m.instances) out[i].model = glm::mat4(move * glm::dmat4(still[i].model));
    }
    return true;
}

bool score_path(AoHarness& h, const PathOptions& o, const scene::Camera& camera, PathScore& out,
                std::string* error) {
    // Loading the graph again starts its histories over.
    if (!h.load(o.graph, o.overrides, {"linear_depth", "normals", o.ao}, error)) return false;
    std::vector<scene::Instance>& instances = h.renderer().mutable_scene()->instances;
    // The instances as the scene holds them, put back however this returns.
    struct Restore {
        std::vector<scene::Instance>& instances;
        std::vector<scene::Instance> still;
        ~Restore() { instances = std::move(still); }
    } restore{instances, instances};
    struct Frame {
        std::vector<float> ao, ref, depth; // full size
    };
    std::vector<Frame> frames;
    std::vector<double> converged;
    double flicker_sum = 0, ghost_sum = 0;
    uint64_t flicker_n = 0, ghost_n = 0, geometry_n = 0;
    for (uint32_t f = 0; f < o.frames; ++f) {
        const scene::Camera cam = orbit(camera, o.degrees * double(f));
        if (!o.motions.empty() && !move_instances(restore.still, o.motions, f, instances)) {
            if (error) *error = "a motion names an instance the scene does not have";
            return false;
        }
        Image ao;
        reference::GBuffer g;
        if (!h.render(cam, error) || !h.read_ao(o.ao, ao, error) || !h.gbuffer(g, error)) return false;
        Frame fr;
        fr.ref = reference::cached_reference_ao(h.scene(), h.view_info(cam), g, o.reference, o.cache, error);
        if (fr.ref.empty()) return false;
        fr.ao = reference::upsample_nearest(ao.v, ao.width, ao.height, g.width, g.height);
        fr.depth = g.linear_depth;
        const reference::AoMetrics m =
            reference::compute_metrics(ao.v, ao.width, ao.height, fr.ref, g.linear_depth, g.width, g.height);
        if (f == 0) out.first_rmse = m.rmse;
        if (f >= o.converged_from) converged.push_back(m.rmse);
        const bool scored = f >= o.converged_from && !frames.empty();
        for (size_t i = 0; scored && i < fr.depth.size(); ++i) {
            const float d = fr.depth[i];
            if (!(d > 0.0f)) continue;
            ++geometry_n;
            const Frame& last = frames.back();
            if (last.depth[i] > 0.0f && std::abs(last.depth[i] - d) <= 0.02f * d) {
                const double e = (double(fr.ao[i]) - last.ao[i]) - (double(fr.ref[i]) - last.ref[i]);
                flicker_sum += e * e, ++flicker_n;
            }
            bool disoccluded = false;
            for (size_t k = 1; k <= 4 && k <= frames.size(); ++k) {
                const float dk = frames[frames.size() - k].depth[i];
                disoccluded = disoccluded || !(dk > 0.0f) || std::abs(dk - d) > 0.1f * d;
            }
            if (disoccluded) {
                const double e = double(fr.ao[i]) - fr.ref[i];
                ghost_sum += e * e, ++ghost_n;
            }
        }
        frames.push_back(std::move(fr));
        if (frames.size() > 5) frames.erase(frames.begin()); // the last 4 and this one
    }
    double sq = 0;
    for (double r : converged) sq += r * r;
    out.converged_rmse = converged.empty() ? NAN : std::sqrt(sq / double(converged.size()));
    out.flicker = flicker_n ? std::sqrt(flicker_sum / double(flicker_n)) : NAN;
    out.ghosting = ghost_n ? std::sqrt(ghost_sum / double(ghost_n)) : NAN;
    out.ghost_share = geometry_n ? double(ghost_n) / double(geometry_n) : 0.0;
    return true;
}

} // namespace shroud::aobench
