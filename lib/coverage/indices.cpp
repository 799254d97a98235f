#include "coverage/indices.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gf::coverage {

namespace {
constexpr float kTiny = 1e-6f;
float ratio(float num, float den) { return std::fabs(den) < kTiny ? 0.0f : num / den; }
}  // namespace

const char* index_name(VegetationIndex index) {
  switch (index) {
    case VegetationIndex::automatic:
      return "auto";
    case VegetationIndex::exg:
      return "exg";
    case VegetationIndex::vari:
      return "vari";
    case VegetationIndex::gli:
      return "gli";
    case VegetationIndex::ndvi:
      return "ndvi";
  }
  return "?";
}

VegetationIndex parse_index(const std::string& name, const std::string& where) {
  for (VegetationIndex i : {VegetationIndex::automatic, VegetationIndex::exg, VegetationIndex::vari,
                            VegetationIndex::gli, VegetationIndex::ndvi})
    if (name == index_name(i)) return i;
  throw UsageError(where, "unknown vegetation index '" + name + "' (auto, exg, vari, gli, ndvi)");
}

// Woebbecke et al. 1995: ExG on chromatic coordinates, = (2G - R - B) / (R + G + B).
float excess_green(float r, float g, float b) { return ratio(2.0f * g - r - b, r + g + b); }

// Gitelson et al. 2002, eq. 3 (VARI_green).
float vari(float r, float g, float b) { return std::clamp(ratio(g - r, g + r - b), -1.0f, 1.0f); }

// Louhaichi et al. 2001.
float green_leaf_index(float r, float g, float b) { return ratio(2.0f * g - r - b, 2.0f * g + r + b); }

// Rouse et al. 1974.
float ndvi(float red, float nir) { return ratio(nir - red, nir + red); }

std::vector<float> index_image(const Raster& raster, VegetationIndex index, int nir_channel) {
  const std::size_t n = static_cast<std::size_t>(raster.width) * raster.height;
  const std::size_t c = static_cast<std::size_t>(raster.channels);
  std::vector<float> out(n);
  const float* p = raster.data.data();
  for (std::size_t i = 0; i < n; ++i, p += c) {
    switch (index) {
      case VegetationIndex::exg:
        out[i] = excess_green(p[0], p[1], p[2]);
        break;
      case VegetationIndex::vari:
        out[i] = vari(p[0], p[1], p[2]);
        break;
      case VegetationIndex::gli:
        out[i] = green_leaf_index(p[0], p[1], p[2]);
        break;
      case VegetationIndex::ndvi:
        out[i] = ndvi(p[0], p[nir_channel]);
        break;
      case VegetationIndex::automatic:
        throw std::logic_error("index_image: resolve 'auto' first");
    }
  }
  return out;
}

}  // namespace gf::coverage
