#include "coverage/coverage_map.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "coverage/image_ops.h"

namespace gf::coverage {

BandLayout resolve_bands(const Raster& raster, BandLayout bands) {
  const int c = raster.channels;
  if (c < 3)
    throw InputError(raster.path, std::to_string(c) + " band" + (c == 1 ? "" : "s") +
                                      "; coverage needs RGB (3 bands) or RGB+NIR (4 bands)");
  switch (bands) {
    case BandLayout::automatic:
      if (c == 3) return BandLayout::rgb;
      if (c == 4) return BandLayout::rgbn;
      throw InputError(raster.path,
                       std::to_string(c) + " bands; give --bands rgb, rgbn or rgba to say which are R, G, B (NIR)");
    case BandLayout::rgb:
      return BandLayout::rgb;
    case BandLayout::rgbn:
    case BandLayout::rgba:
      if (c < 4) throw InputError(raster.path, "3 bands, but the band layout asks for a fourth (NIR or alpha)");
      return bands;
  }
  return bands;
}

double otsu_threshold(const std::vector<float>& values, const std::vector<std::uint8_t>& valid) {
  std::vector<float> v;
  v.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    if ((valid.empty() || valid[i]) && std::isfinite(values[i])) v.push_back(values[i]);
  if (v.empty()) return 0.0;
  const auto pct = [&](double q) {
    const std::size_t k = static_cast<std::size_t>(q * (v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return static_cast<double>(v[k]);
  };
  const double lo = pct(0.005), hi = pct(0.995);
  if (!(hi > lo)) return lo;
  constexpr int kBins = 256;
  const double width = (hi - lo) / kBins;
  std::vector<double> hist(kBins, 0.0);
  for (float x : v) hist[std::clamp(static_cast<int>((x - lo) / width), 0, kBins - 1)] += 1.0;
  // Otsu (1979), eq. 18: maximise the between-class variance w0 w1 (mu0 - mu1)^2.
  double total = 0.0, sum = 0.0;
  for (int b = 0; b < kBins; ++b) total += hist[b], sum += b * hist[b];
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  int best_bin = 0;
  for (int b = 0; b < kBins - 1; ++b) {
    w0 += hist[b];
    sum0 += b * hist[b];
    const double w1 = total - w0;
    if (w0 == 0.0 || w1 == 0.0) continue;
    const double d = sum0 / w0 - (sum - sum0) / w1;
    const double between = w0 * w1 * d * d;
    if (between > best) best = between, best_bin = b;
  }
  return lo + (best_bin + 1) * width;
}

std::pair<double, double> plausible_threshold_range(VegetationIndex index) {
  // From the labelled sets (Zurich aerial, Dubai satellite): Otsu outside
  // these ranges split bare ground or water instead of vegetation.
  switch (index) {
    case VegetationIndex::gli:
      return {0.015, 0.06};
    case VegetationIndex::ndvi:
      return {0.1, 0.5};
    default:
      return {0.02, 0.08};  // exg, vari
  }
}

CoverageResult coverage_map(const Raster& raster, const CoverageOptions& options) {
  CoverageResult r;
  r.width = raster.width;
  r.height = raster.height;
  r.bands_used = resolve_bands(raster, options.bands);
  const bool has_nir = r.bands_used == BandLayout::rgbn;
  r.index_used = options.index == VegetationIndex::automatic ? (has_nir ? VegetationIndex::ndvi : VegetationIndex::exg)
                                                             : options.index;
  if (r.index_used == VegetationIndex::ndvi && !has_nir)
    throw UsageError("--index", "ndvi needs a NIR band (a 4-band raster read as rgbn)");
  const std::size_t n = static_cast<std::size_t>(r.width) * r.height;
  std::vector<std::uint8_t> valid;
  if (r.bands_used == BandLayout::rgba) {
    valid.resize(n);
    for (std::size_t i = 0; i < n; ++i) valid[i] = raster.data[i * raster.channels + 3] > 0.0f;
  }
  if (!raster.no_data.empty()) {  // NaN pixels: no data, as alpha 0
    if (valid.empty()) valid.assign(n, 1);
    for (std::size_t i = 0; i < n; ++i) valid[i] = valid[i] && !raster.no_data[i];
  }
  r.index = index_image(raster, r.index_used, 3);
  using Threshold = CoverageOptions::Threshold;
  r.automatic_threshold = options.threshold_mode != Threshold::fixed;
  r.threshold = r.automatic_threshold ? otsu_threshold(r.index, valid) : options.threshold;
  std::vector<std::uint8_t> dark;  // the brightness gate, when used
  if (options.threshold_mode == Threshold::guarded) {
    const auto [lo, hi] = plausible_threshold_range(r.index_used);
    r.threshold = std::clamp(r.threshold, lo, hi);
    if (r.index_used != VegetationIndex::ndvi) {
      std::vector<float> brightness(n);
      for (std::size_t i = 0; i < n; ++i) {
        const float* p = &raster.data[i * raster.channels];
        brightness[i] = (p[0] + p[1] + p[2]) / 3.0f;
      }
      r.brightness_gate = otsu_threshold(brightness, valid);
      dark.resize(n);
      for (std::size_t i = 0; i < n; ++i) dark[i] = brightness[i] <= r.brightness_gate;
    }
  }
  r.mask.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    r.mask[i] = (valid.empty() || valid[i]) && (dark.empty() || dark[i]) && r.index[i] > r.threshold ? 255 : 0;
  r.vegetation_fraction =
      finish_mask(r.mask, r.width, r.height, valid, options.open_radius, options.close_radius, options.min_region_area);
  return r;
}

double finish_mask(std::vector<std::uint8_t>& mask, int width, int height, const std::vector<std::uint8_t>& valid,
                   int open_radius, int close_radius, int min_region_area) {
  open_close(mask, width, height, open_radius, close_radius);
  remove_small_regions(mask, width, height, min_region_area);
  std::size_t on = 0, count = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!valid.empty() && !valid[i]) {
      mask[i] = 0;
      continue;
    }
    ++count;
    on += mask[i] != 0;
  }
  return count ? static_cast<double>(on) / count : 0.0;
}

MaskScore score_mask(const std::vector<std::uint8_t>& predicted, const std::vector<std::uint8_t>& truth) {
  if (predicted.size() != truth.size()) throw InputError("", "the masks differ in size");
  std::size_t inter = 0, uni = 0, p = 0, t = 0;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const bool a = predicted[i] != 0, b = truth[i] != 0;
    inter += a && b;
    uni += a || b;
    p += a;
    t += b;
  }
  MaskScore s;
  const double n = predicted.empty() ? 1.0 : static_cast<double>(predicted.size());
  s.iou = uni ? static_cast<double>(inter) / uni : 1.0;
  s.predicted_fraction = p / n;
  s.truth_fraction = t / n;
  return s;
}

}  // namespace gf::coverage
