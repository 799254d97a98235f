// SPDX-License-Identifier: GPL-3.0-or-later
// alpha_shape_triangles on CGAL::Alpha_shape_2 (regularized, over a Delaunay triangulation).
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "abstraction/raster.h"
#include "core/error.h"

namespace gf::abstraction {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Alpha_shape_vertex_base_2<Kernel>;
using Fb = CGAL::Alpha_shape_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using AlphaShape = CGAL::Alpha_shape_2<Delaunay>;
using Point = Kernel::Point_2;
constexpr double kGrid = 1024.0;

}  // namespace

std::vector<std::array<Pixel2, 3>> alpha_shape_triangles(const std::vector<Pixel2>& points, double alpha) {
  if (!(alpha >= 0) || !std::isfinite(alpha))
    throw InputError("", "alpha_shape_triangles: alpha must be a finite radius >= 0, got " + std::to_string(alpha));
  std::vector<Point> pts;
  pts.reserve(points.size());
  for (const Pixel2& p : points) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw InputError("", "alpha_shape_triangles: a point has a non-finite coordinate");
    // On a grid of 1/1024 pixel the differences and 2 x 2 determinants of
    // pixel coordinates are exact in doubles, so a face the exact
    // orientation test keeps never has a zero denominator in its
    // circumcentre (inexact constructions; CGAL asserts on it).
    pts.emplace_back(std::nearbyint(p[0] * kGrid) / kGrid, std::nearbyint(p[1] * kGrid) / kGrid);
  }
  std::vector<std::array<Pixel2, 3>> out;
  if (pts.size() < 3) return out;

  // CGAL's alpha is a squared radius.
  const AlphaShape shape(pts.begin(), pts.end(), AlphaShape::FT(alpha * alpha), AlphaShape::REGULARIZED);
  for (auto f = shape.finite_faces_begin(); f != shape.finite_faces_end(); ++f) {
    if (shape.classify(f) != AlphaShape::INTERIOR) continue;
    std::array<Pixel2, 3> t{};
    for (int i = 0; i < 3; ++i) {
      const Point& q = f->vertex(i)->point();
      t[i] = {q.x(), q.y()};
    }
    // Keep CGAL's counter-clockwise order, starting at the smallest vertex, so the sort below is total.
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace gf::abstraction
