// The --preview picture of abstract: the model before (each final group in
// its own colour, as gestalt-group's preview) and after (what replaced each
// group in that group's colour, filled hosts darker, the rest grey), side by
// side in one ray-traced image (io/render.h) from the azimuth that shows the
// groups best (gestalt/preview.h), the "after" model to the right.
// Deterministic. Bad input (sizes that do not match) throws InputError.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "abstraction/abstract.h"
#include "mesh/model.h"

namespace gf::abstraction {

// group_of: per element of `before`, its final group's index or -1.
std::string abstraction_preview_png(const mesh::Model& before, const std::vector<std::int32_t>& group_of,
                                    const AbstractResult& after);

}  // namespace gf::abstraction
