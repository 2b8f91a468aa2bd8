// The sample RTS scene as the game shows it, for GPU tests: the world (game/sim) and its render scene
// with the world's instances written, every unit selected when `select_all` (so the selection rings
// are drawn too; hidden rings are scaled to nothing).
#pragma once

#include "engine/scene/Scene.h"
#include "game/sim/World.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace shroud::test_support {

inline void create_rts_frame(std::unique_ptr<sim::World>& world, std::unique_ptr<scene::SceneData>& scene,
                             bool select_all) {
    world = std::make_unique<sim::World>();
    sim::WorldDesc wd;
    wd.assets_dir = std::string(SHROUD_SOURCE_DIR) + "/assets/models";
    std::string error;
    ASSERT_TRUE(sim::World::create(wd, *world, &error)) << error;
    if (select_all) world->select_all();
    scene = std::make_unique<scene::SceneData>(world->scene());
    world->write_instances(scene->instances);
}

} // namespace shroud::test_support
