// Vegetation coverage map of an RGB or RGB+NIR raster without a learned
// model: a vegetation index per pixel, an automatic (or fixed) threshold,
// then morphological clean-up.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coverage/indices.h"
#include "coverage/raster.h"

namespace gf::coverage {

// How the channels of the input are read.
enum class BandLayout {
  automatic,  // 3 channels: rgb; 4 channels: rgbn (NAIP stores NIR where OIIO says "A")
  rgb,        // channels 0-2 are R, G, B; any further channel is ignored
  rgbn,       // R, G, B, NIR
  rgba,       // R, G, B, alpha: pixels with alpha 0 are no data (never vegetation)
};

struct CoverageOptions {
  BandLayout bands = BandLayout::automatic;
  VegetationIndex index = VegetationIndex::automatic;  // automatic: ndvi with a NIR band, else exg
  // How the index threshold is chosen (vegetation where index > threshold):
  //  guarded: Otsu's threshold of the image's index, clamped to the index's
  //    plausible range (plausible_threshold_range), and on RGB indices also
  //    a brightness gate: a pixel must be in the darker Otsu class of
  //    (R+G+B)/3, since vegetation is darker than sand, concrete and roofs of
  //    the same hue. Measured better than plain Otsu on both labelled sets.
  //  otsu: plain Otsu on the index (Woebbecke-style baseline).
  //  fixed: `threshold`.
  enum class Threshold { guarded, otsu, fixed } threshold_mode = Threshold::guarded;
  double threshold = 0.0;   // used with Threshold::fixed
  int open_radius = 1;      // pixels; opening removes specks (0 = off)
  int close_radius = 1;     // pixels; closing fills pin holes (0 = off)
  int min_region_area = 0;  // pixels; smaller regions and holes are removed after morphology (0 = off)
};

struct CoverageResult {
  int width = 0, height = 0;
  std::vector<std::uint8_t> mask;  // 0 = no vegetation, 255 = vegetation
  std::vector<float> index;        // the index image (w*h)
  VegetationIndex index_used = VegetationIndex::exg;
  BandLayout bands_used = BandLayout::rgb;
  double threshold = 0.0;            // the index value used (vegetation where index > threshold)
  bool automatic_threshold = false;  // true when Otsu chose it
  double brightness_gate = -1.0;     // pixels brighter than this were excluded (guarded RGB); < 0 = none
  double vegetation_fraction = 0.0;  // of the valid (not no-data) pixels, in [0, 1]
};

// Resolves the band layout against the channel count; throws InputError
// naming the raster for a count that does not fit (1-2 channels, 3 with
// rgbn/rgba, or more than 4 without an explicit layout).
BandLayout resolve_bands(const Raster& raster, BandLayout bands);

// Otsu's threshold (1979) of `values` over a 256-bin histogram between
// their 0.5th and 99.5th percentiles (outliers would starve the bins);
// values where `valid` is 0 are skipped (valid may be empty = all valid).
// Returns the upper edge of the best class-0 bin, so that "value > t" is the
// upper class. For a constant image, returns that value.
double otsu_threshold(const std::vector<float>& values, const std::vector<std::uint8_t>& valid = {});

// The clean-up every method shares after thresholding: opening and closing,
// small-region removal, no-data pixels cleared; returns the vegetation
// fraction of the valid pixels (`valid` may be empty = all valid).
double finish_mask(std::vector<std::uint8_t>& mask, int width, int height, const std::vector<std::uint8_t>& valid,
                   int open_radius, int close_radius, int min_region_area);

// The range a guarded automatic threshold is clamped to, per index.
std::pair<double, double> plausible_threshold_range(VegetationIndex index);

// Throws InputError naming the raster for wrong band counts, UsageError for
// an index that needs a band the layout lacks (ndvi without NIR).
CoverageResult coverage_map(const Raster& raster, const CoverageOptions& options);

// Agreement of a predicted mask with a reference (both w*h, non-zero = on).
struct MaskScore {
  double iou = 0.0;  // |P and T| / |P or T|; 1 when both are empty
  double predicted_fraction = 0.0, truth_fraction = 0.0;
  double fraction_error() const { return predicted_fraction - truth_fraction; }
};
MaskScore score_mask(const std::vector<std::uint8_t>& predicted, const std::vector<std::uint8_t>& truth);

}  // namespace gf::coverage
