// A small raster canvas for previews (PNG), in world coordinates (metres):
// the view maps a world box onto the image with y up, keeping the aspect.
// Drawing is anti-aliased. Implemented over OpenCV in adapters/.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geo/polygon.h"

namespace gf::io {

struct Rgb {
  int r = 0, g = 0, b = 0;
};

// PNG bytes of an RGB image (w * h * 3 bytes, row by row).
std::string encode_rgb_png(const std::vector<std::uint8_t>& rgb, int width, int height);

class Canvas {
 public:
  // An image whose longer side has `max_side` pixels, showing `world`
  // with a margin of `margin` pixels and `footer` extra pixels at the bottom.
  Canvas(const geo::Box& world, int max_side, int margin, int footer, Rgb background);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const;
  int height() const;
  double pixels_per_metre() const { return scale_; }
  std::array<double, 2> to_pixel(geo::Vec2 p) const;

  void fill_polygon(const geo::Polygon& polygon, Rgb colour);
  void stroke_ring(const geo::Ring& ring, Rgb colour, double width_px);
  void stroke_polyline(const std::vector<geo::Vec2>& line, Rgb colour, double width_px);
  // A stroke of a world width (e.g. a clearance band around a wall).
  void stroke_ring_metres(const geo::Ring& ring, Rgb colour, double width_m);
  void fill_circle(geo::Vec2 centre, double radius_m, Rgb colour);
  void stroke_circle(geo::Vec2 centre, double radius_m, Rgb colour, double width_px);
  // Text at pixel position (x, y = baseline), height about `size_px`.
  void text(int x, int y, const std::string& s, Rgb colour, double size_px);
  void fill_rect_px(int x0, int y0, int x1, int y1, Rgb colour);

  // Drawing between begin_layer and end_layer goes to a separate layer that
  // is blended over the image with `opacity` (0..1) where it was drawn.
  void begin_layer();
  void end_layer(double opacity);

  std::string encode_png() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  geo::Box world_;
  double scale_ = 1.0;
  int margin_ = 0, plot_h_ = 0;
};

}  // namespace gf::io
