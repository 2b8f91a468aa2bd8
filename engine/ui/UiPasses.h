// Registers the record halves of the ui pass types (engine/graph/UiPassTypes.cpp) with the factories.
#pragma once

#include "engine/render/Pass.h"

namespace shroud::ui {

void register_ui_passes(render::PassFactories& factories);

} // namespace shroud::ui
