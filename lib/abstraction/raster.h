// Binary masks over an image (strokes, projected groups), for the areas
// and overlaps of the sketch interface (Fig. 3.11). Pixel (i, j) covers
// [i, i+1) x [j, j+1); a shape covers a pixel when it covers its centre.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gf::abstraction {

using Pixel2 = std::array<double, 2>;

class Mask {
 public:
  Mask(int width, int height) : w_(width), h_(height), bits_(static_cast<std::size_t>(width) * height, 0) {}
  int width() const { return w_; }
  int height() const { return h_; }
  bool at(int i, int j) const {
    return i >= 0 && j >= 0 && i < w_ && j < h_ && bits_[static_cast<std::size_t>(j) * w_ + i];
  }
  void set(int i, int j, bool v = true) {
    if (i >= 0 && j >= 0 && i < w_ && j < h_) bits_[static_cast<std::size_t>(j) * w_ + i] = v;
  }
  std::size_t count() const;
  std::size_t count_and(const Mask& other) const;  // pixels set in both (same size)

  void fill_triangle(const Pixel2& a, const Pixel2& b, const Pixel2& c);
  void fill_convex(const std::vector<Pixel2>& polygon);  // any winding
  // Fills clip to the image; a polygon or polyline with a non-finite
  // coordinate, or a radius < 0, draws nothing.
  // Every pixel within `radius` pixels of the polyline.
  void stroke(const std::vector<Pixel2>& polyline, double radius);

 private:
  int w_, h_;
  std::vector<std::uint8_t> bits_;
};

// The interior triangles of the 2D alpha shape of `points`, snapped to a
// grid of 1/1024 pixel (CGAL Alpha_shape_2 in REGULARIZED mode, squared
// radius alpha^2; adapters/cgal_alpha_shape_2.cpp). Fewer than 3 points: none. Each
// triangle counter-clockwise from its smallest vertex, the list sorted.
// A non-finite point or an alpha < 0 or non-finite throws InputError.
std::vector<std::array<Pixel2, 3>> alpha_shape_triangles(const std::vector<Pixel2>& points, double alpha);

}  // namespace gf::abstraction
