// The models of the RTS scene, each a glTF document (see docs/ASSETS.md for sizes and conventions:
// y up, origin at the feet on the ground, units face +Z).
#pragma once

#include "GltfWriter.h"

namespace shroud::assetgen {

Document terrain(); // heightfield of game/sim/MapLayout.h, 129 x 129 vertices
Document worker();
Document marine();
Document tank();
Document command_center();
Document barracks();
Document rock();
Document crystal();
Document wall();

// The height of the terrain at a grid point, before rounding (used by terrain()).
double terrain_height(double x, double z);

} // namespace shroud::assetgen
