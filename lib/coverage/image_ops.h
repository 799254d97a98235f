// Binary-mask operations for coverage maps, implemented over OpenCV in
// adapters/opencv_image.cpp. Masks are w*h bytes, row by row, 0 = off and
// anything else = on; results use 0 and 255.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gf::coverage {

using Mask = std::vector<std::uint8_t>;

// Morphological opening (removes specks and spurs thinner than 2r+1 px)
// then closing (fills gaps and pin holes of that size), each with a disc of
// radius r pixels; a radius of 0 skips that step.
void open_close(Mask& mask, int width, int height, int open_radius, int close_radius);

// Removes 8-connected regions of fewer than `min_area` pixels and fills
// holes (4-connected background not touching the border) of fewer than
// `min_area` pixels. Nothing happens for min_area <= 1.
void remove_small_regions(Mask& mask, int width, int height, int min_area);

// A ring in continuous pixel coordinates (corner-based, y down).
struct PixelRing {
  std::vector<double> x, y;
};
struct PixelPolygon {
  PixelRing outer;
  std::vector<PixelRing> holes;
};

// The on-regions of a mask as polygons with holes along the pixel edges
// (a lone pixel is a unit square), simplified with Douglas-Peucker by
// `tolerance_px`. Regions touching only at a corner are joined. Sorted by
// the top-left pixel of each region.
std::vector<PixelPolygon> trace_regions(const Mask& mask, int width, int height, double tolerance_px);

// A lot drawn over a preview: its rings in pixel coordinates (column, row)
// and a label (e.g. the predicted strategy) at its centre.
struct PreviewLot {
  std::vector<std::vector<std::array<double, 2>>> rings;
  std::string label;
};

struct PreviewStyle {
  std::uint8_t tint_r = 255, tint_g = 0, tint_b = 255;  // coverage tint
  double tint_opacity = 0.45;
  std::uint8_t outline_r = 255, outline_g = 255, outline_b = 0;
  int max_side = 1600;           // the preview is scaled to this longer side (never enlarged beyond 4x)
  std::vector<PreviewLot> lots;  // outlined in white with their labels
};

// A PNG of an RGB image (w*h*3 bytes) with the mask tinted on top and the
// region outlines drawn. Throws WriteError when encoding fails.
std::string render_coverage_preview(const std::vector<std::uint8_t>& rgb, const Mask& mask, int width, int height,
                                    const PreviewStyle& style);

}  // namespace gf::coverage
