// The --preview picture of gestalt-group: the model ray-traced (io/render.h)
// with each final group in its own colour and the ungrouped elements grey.
//
// - Layers: smaller parts are drawn over larger ones where both meet a ray
//   within the renderer's depth tolerance (LoD3 windows lie in or just
//   behind the plane of their wall): one layer per factor 4 of area below
//   the largest element (element_layers).
// - View: of eight azimuths (22.5 + 45 k degrees) at the renderer's
//   elevation, the one that shows the most of the groups. Each azimuth casts
//   a 64 x 64 orthographic ID buffer over the model (Embree, through
//   visibility.h's ElementScene) with the same layer rule; a group scores the
//   pixels it wins divided by its best count over all azimuths, so a small
//   window group counts as much as a big wall group. Ties go to the first
//   azimuth. This sees occlusion and does not trust face winding (one-sided
//   window polygons are often wound inwards).
// Deterministic. Bad input (group_of or descriptors of the wrong size)
// throws InputError; a model with nothing to draw throws InputError (from
// the renderer).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/canvas.h"
#include "mesh/descriptors.h"
#include "mesh/model.h"

namespace gf::gestalt {

// 0 for the largest elements, +1 per factor 4 of area below, at most 31;
// elements without area get 31.
std::vector<int> element_layers(const std::vector<mesh::Descriptor>& descriptors);

// The azimuth (degrees clockwise from north, where the camera stands) that
// shows the most of the groups (group_of[e] = group index or -1).
double preview_azimuth(const mesh::Model& model, const std::vector<std::int32_t>& group_of,
                       const std::vector<int>& layers, double elevation_deg);

// The colour of group i: golden-ratio steps around the hue circle.
io::Rgb group_colour(std::size_t i);

// PNG bytes of the preview.
std::string group_preview_png(const mesh::Model& model, const std::vector<mesh::Descriptor>& descriptors,
                              const std::vector<std::int32_t>& group_of);

}  // namespace gf::gestalt
