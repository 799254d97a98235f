// lod-chain's --preview: a contact sheet, one row per level (level 0 at the
// top), the chain's model on the left and the baseline's at the same
// triangle count on the right (level 0 has none: its row shows level 0 on
// both sides), every tile ray-traced (io/render.h) from one camera framed
// on level 0, so that the rows compare pixel for pixel. Each element gets a
// colour of its own by name (golden-ratio hues), so that what a step kept
// keeps its colour. Deterministic. Returns PNG bytes.
#pragma once

#include <string>
#include <vector>

#include "mesh/model.h"

namespace gf::lod {

// `baseline[k]` may be null (no baseline for that level). Tiles are
// `tile_width` x 3/4 of it.
std::string contact_sheet_png(const std::vector<const mesh::Model*>& levels,
                              const std::vector<const mesh::Model*>& baseline, int tile_width = 480);

}  // namespace gf::lod
