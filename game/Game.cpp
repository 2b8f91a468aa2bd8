#include "game/Game.h"

#include "engine/scene/Lod.h"

#include "engine/scene/GltfLoader.h"
#include "engine/scene/TestScenes.h"

#if SHROUD_HAVE_SIM
#include "game/sim/RtsCamera.h"
#include "game/sim/World.h"
#endif

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace shroud::game {

namespace {

bool make_builtin(const std::string& name, scene::SceneData& out, std::string* error) {
    if (name.ends_with(".gltf") || name.ends_with(".glb")) {
        if (!scene::load_gltf(name, out, error)) return false;
        scene::build_lods(out); // drawn at the level of detail its size on screen needs
        return true;
    }
    // Without the sim (no world), "rts" is the showcase scene.
    const scene::TestScene* builtin = scene::find_test_scene(name == "rts" ? "showcase" : name);
    if (!builtin) {
        *error =
            "unknown scene '" + name + "'; see --help for the built-in scenes, or give a .gltf/.glb file";
        return false;
    }
    out = builtin->build();
    return true;
}

// The orbit camera of non-world scenes: the RTS controls move its target, distance and yaw.
struct Orbit {
    glm::vec3 target{0.0f};
    float distance = 10.0f, yaw = 0.0f, pitch = 0.5f;
    scene::Camera base;

    void init(const scene::Camera& c) {
        base = c;
        target = c.target;
        const glm::vec3 d = c.position - c.target;
        distance = std::max(1e-3f, glm::length(d));
        yaw = std::atan2(d.x, d.z);
        pitch = std::asin(std::clamp(d.y / distance, -1.0f, 1.0f));
    }
    void update(float dt, const ControlInput& in) {
        yaw += in.rotate * dt * 1.5f;
        distance = std::clamp(distance * std::pow(0.9f, in.zoom), 0.5f, base.far * 0.5f);
        const glm::vec3 fwd(-std::sin(yaw), 0.0f, -std::cos(yaw)), right(std::cos(yaw), 0.0f, -std::sin(yaw));
        target += (right * in.pan.x + fwd * in.pan.y) * (distance * dt);
    }
    scene::Camera camera() const {
        scene::Camera c = base;
        c.target = target;
        c.position = target + distance * glm::vec3(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                                                   std::cos(yaw) * std::cos(pitch));
        return c;
    }
};

} // namespace

struct Game::Impl {
    scene::SceneData data;
    std::optional<scene::Camera> fixed;
    Orbit orbit;
#if SHROUD_HAVE_SIM
    std::unique_ptr<sim::World> world;
    std::unique_ptr<sim::RtsCamera> rts;
#endif
};

Game::Game() : impl_(std::make_unique<Impl>()) {}
Game::~Game() = default;

bool Game::create(const Options& o, std::string* error) {
    Impl& m = *impl_;
#if SHROUD_HAVE_SIM
    if (o.scene == "rts") {
        sim::WorldDesc wd;
        wd.assets_dir = std::string(SHROUD_SOURCE_DIR) + "/assets/models";
        wd.seed = o.seed;
        wd.unit_count = o.units;
        m.world = std::make_unique<sim::World>();
        if (!sim::World::create(wd, *m.world, error)) {
            m.world.reset();
            return false;
        }
        const sim::Terrain& t = m.world->terrain();
        m.rts = std::make_unique<sim::RtsCamera>(t.min(), t.max());
        // Start from the world's default view (player A's main base).
        const scene::Camera& c = m.world->scene().camera;
        const glm::vec3 offset = c.position - c.target;
        m.rts->set_focus(glm::vec2(c.target.x, c.target.z));
        m.rts->set_distance(glm::length(offset));
        m.rts->set_yaw(std::atan2(offset.x, offset.z));
    }
#endif
    if (!has_world() && !make_builtin(o.scene, m.data, error)) return false;
    if (!has_world()) m.orbit.init(m.data.camera);
    if (o.camera) {
        scene::Camera c = has_world() ? camera() : m.data.camera;
        if (!scene::parse_camera(*o.camera, c, error)) return false;
        // The near and far planes of the scene's own camera were set for its own position.
        c.fit_depth_range(scene().bounds());
        m.fixed = c;
    }
    return true;
}

bool Game::has_world() const {
#if SHROUD_HAVE_SIM
    return impl_->world != nullptr;
#else
    return false;
#endif
}

const scene::SceneData& Game::scene() const {
#if SHROUD_HAVE_SIM
    if (impl_->world) return impl_->world->scene();
#endif
    return impl_->data;
}

void Game::update(float dt, const ControlInput& in) {
    Impl& m = *impl_;
#if SHROUD_HAVE_SIM
    if (m.world) {
        m.world->update(dt);
        if (m.fixed) return;
        sim::CameraInput ci{in.pan, in.zoom, in.rotate, std::nullopt, in.aspect};
        if (in.zoom_at && in.zoom != 0.0f) {
            if (const std::optional<glm::vec3> hit = ground_under(*in.zoom_at, in.aspect))
                ci.zoom_towards = glm::vec2(hit->x, hit->z);
        }
        m.rts->update(dt, ci, m.world->terrain());
        return;
    }
#endif
    if (!m.fixed) m.orbit.update(dt, in);
}

void Game::write_instances(std::vector<scene::Instance>& instances, bool interpolated) const {
#if SHROUD_HAVE_SIM
    if (impl_->world) {
        impl_->world->write_instances(instances, interpolated ? impl_->world->step_blend() : 1.0f);
        return;
    }
#endif
    (void)interpolated;
    instances = impl_->data.instances;
}

scene::Camera Game::camera() const {
    const Impl& m = *impl_;
    if (m.fixed) return *m.fixed;
#if SHROUD_HAVE_SIM
    if (m.rts) return m.rts->camera();
#endif
    return m.orbit.camera();
}

glm::mat4 Game::world_view_proj(float aspect) const {
    const scene::Camera c = camera();
    return c.projection(aspect) * c.view();
}

void Game::select_rect(glm::vec2 a, glm::vec2 b, bool add, float aspect) {
#if SHROUD_HAVE_SIM
    if (impl_->world) impl_->world->select_in_rect(a, b, world_view_proj(aspect), add);
#else
    (void)a, (void)b, (void)add, (void)aspect;
#endif
}

void Game::select_at(glm::vec2 ndc, bool add, float aspect) {
#if SHROUD_HAVE_SIM
    if (impl_->world && !impl_->world->select_at(ndc, world_view_proj(aspect), 0.04f, add) && !add)
        impl_->world->clear_selection();
#else
    (void)ndc, (void)add, (void)aspect;
#endif
}

void Game::select_all() {
#if SHROUD_HAVE_SIM
    if (impl_->world) impl_->world->select_all();
#endif
}

std::optional<glm::vec3> Game::ground_under(glm::vec2 ndc, float aspect) const {
#if SHROUD_HAVE_SIM
    if (!impl_->world) return std::nullopt;
    const glm::mat4 inv = glm::inverse(world_view_proj(aspect));
    // Reverse Z: the near plane is at depth 1, the far plane at 0.
    glm::vec4 n = inv * glm::vec4(ndc, scene::kDepthNear, 1.0f),
              f = inv * glm::vec4(ndc, scene::kDepthFar, 1.0f);
    n /= n.w;
    f /= f.w;
    const glm::vec3 origin(n), dir = glm::normalize(glm::vec3(f) - glm::vec3(n));
    return impl_->world->terrain().raycast(origin, dir);
#else
    (void)ndc, (void)aspect;
    return std::nullopt;
#endif
}

bool Game::order_move(glm::vec2 ndc, float aspect) {
#if SHROUD_HAVE_SIM
    const std::optional<glm::vec3> hit = ground_under(ndc, aspect);
    if (!hit) return false;
    impl_->world->order_move(*hit);
    return true;
#else
    (void)ndc, (void)aspect;
    return false;
#endif
}

std::optional<glm::vec2> Game::unit_ndc(uint32_t id, float aspect) const {
#if SHROUD_HAVE_SIM
    if (!impl_->world || id >= impl_->world->units().size()) return std::nullopt;
    return impl_->world->project(id, world_view_proj(aspect));
#else
    (void)id, (void)aspect;
    return std::nullopt;
#endif
}

uint32_t Game::unit_count() const {
#if SHROUD_HAVE_SIM
    if (impl_->world) return static_cast<uint32_t>(impl_->world->units().size());
#endif
    return 0;
}

uint32_t Game::selected_count() const {
#if SHROUD_HAVE_SIM
    if (impl_->world) {
        uint32_t n = 0;
        for (const sim::Unit& u : impl_->world->units()) n += u.selected ? 1 : 0;
        return n;
    }
#endif
    return 0;
}

uint64_t Game::state_hash() const {
#if SHROUD_HAVE_SIM
    if (impl_->world) return impl_->world->state_hash();
#endif
    return 0;
}

} // namespace shroud::game
