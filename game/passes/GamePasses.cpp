#include "game/passes/GamePasses.h"

#include <cstdio>

namespace shroud::game {

const render::PassFactories& game_pass_factories() {
    static const render::PassFactories passes = [] {
        render::PassFactories p = render::builtin_pass_factories();
        std::string error;
        // A game pass whose handles do not match its declaration is a bug in the game: stop at once.
        if (!register_grade_pass(p, &error)) std::fprintf(stderr, "shroud: %s", error.c_str());
        SHROUD_ASSERT(error.empty(), "a game pass type failed to register");
        return p;
    }();
    return passes;
}

} // namespace shroud::game
