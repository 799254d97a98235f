// Vegetation indices per pixel, from reflectances or 8-bit values scaled to
// [0, 1] (the ratios below do not depend on the scale).
//
//   ExG  = 2g - r - b on chromatic coordinates r = R/(R+G+B), g = G/(R+G+B),
//          b = B/(R+G+B); range [-1, 2], vegetation roughly > 0.05.
//          Woebbecke, Meyer, von Bargen, Mortensen (1995), "Color indices for
//          weed identification under various soil, residue, and lighting
//          conditions", Trans. ASAE 38(1):259-269.
//   VARI = (G - R) / (G + R - B); visible atmospherically resistant index.
//          Gitelson, Kaufman, Stark, Rundquist (2002), "Novel algorithms for
//          remote estimation of vegetation fraction", Remote Sens. Environ.
//          80(1):76-87.
//   GLI  = (2G - R - B) / (2G + R + B); green leaf index, range [-1, 1].
//          Louhaichi, Borman, Johnson (2001), "Spatially located platform and
//          aerial photography for documentation of grazing impacts on wheat",
//          Geocarto International 16(1):65-70.
//   NDVI = (NIR - R) / (NIR + R); range [-1, 1], vegetation roughly > 0.2.
//          Rouse, Haas, Schell, Deering (1974), "Monitoring vegetation systems
//          in the Great Plains with ERTS", NASA SP-351, 309-317.
//
// Division guards: a denominator below 1e-6 in magnitude (black pixels,
// R+G+B = 0) gives 0. VARI is unbounded where G + R ~ B, so it is clamped to
// [-1, 1], the range its authors use.
#pragma once

#include <string>
#include <vector>

#include "coverage/raster.h"

namespace gf::coverage {

enum class VegetationIndex { automatic, exg, vari, gli, ndvi };

// "auto", "exg", "vari", "gli", "ndvi".
const char* index_name(VegetationIndex index);
// Parses a name above; throws UsageError naming `where` for anything else.
VegetationIndex parse_index(const std::string& name, const std::string& where);

float excess_green(float r, float g, float b);
float vari(float r, float g, float b);
float green_leaf_index(float r, float g, float b);
float ndvi(float red, float nir);

// The index of every pixel of `raster` (w*h values, row by row). Channels 0,
// 1, 2 are red, green, blue; `nir_channel` is the near-infrared channel
// (needed by ndvi, else ignored). `index` must not be automatic.
std::vector<float> index_image(const Raster& raster, VegetationIndex index, int nir_channel);

}  // namespace gf::coverage
