// Which side of a surface is outside: the side from which more of the sky
// is seen. From 2 cm off the surface on each side, 32 rays over that side's
// hemisphere (a Fibonacci spiral) are cast into the model (Embree, through
// gestalt/visibility.h's ElementScene); the side where more rays leave the
// model is the outside. A tie falls back to away_from the model's box
// centre. This holds for L-shaped and courtyard buildings, where the box
// centre may lie outside a wall, and for windows wound either way.
// Deterministic; thread safe after construction.
#pragma once

#include "abstraction/members.h"
#include "mesh/model.h"

namespace gf::abstraction {

// The rule for `model` (kept alive by the returned function).
FrontOf sky_side(const mesh::Model& model);

}  // namespace gf::abstraction
