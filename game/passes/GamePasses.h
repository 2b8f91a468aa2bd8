// The sample game's own pass types, registered from outside the engine the way a user's program
// registers its own: a copy of the built-in set, extended. shroud-rts renders with it, and
// shroud-graph checks graph files against it.
#pragma once

#include "engine/render/Pass.h"

#include <string>

namespace shroud::game {

// The built-in pass types and the game's (`grade`).
const render::PassFactories& game_pass_factories();

// Each game pass type's registration, in its own file.
bool register_grade_pass(render::PassFactories& passes, std::string* error);

} // namespace shroud::game
