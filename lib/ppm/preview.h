// ppm-place --preview: a top-down picture of the lots (outlined, tinted by
// zone), road centre lines (OSM input), the building envelopes (light blue), the buildings (grey) and the
// plants (crown disks coloured by species, a dot at each position), with a
// species legend and a scale bar. PNG bytes.
#pragma once

#include <string>
#include <vector>

#include "ppm/place.h"

namespace gf::ppm {

struct PreviewOptions {
  int max_side = 1600;  // pixels
  std::string title;
};

std::string render_preview(const Site& site, const std::vector<LotPlan>& plans,
                           const std::vector<std::vector<Plant>>& plants, const SpeciesCatalogue& catalogue,
                           const PreviewOptions& options);

}  // namespace gf::ppm
