// SPDX-License-Identifier: GPL-3.0-or-later
// Mask: pixel counts, overlaps, and the scanline fill of convex polygons and round-capped strokes.
#include "abstraction/raster.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "core/error.h"

namespace gf::abstraction {

namespace {

// Pixels: a centre this close outside an edge still counts as on it (floating-point slack).
constexpr double kEdgeSlack = 1e-9;

bool finite(const Pixel2& p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

// The first and last index k in [0, n) whose centre k + 0.5 lies in [lo, hi]; first > last when none.
void centre_range(double lo, double hi, int n, int& first, int& last) {
  // Clamped before the casts: an interval far off the image must not overflow int.
  const double a = std::clamp(std::ceil(lo - 0.5), 0.0, static_cast<double>(n));
  const double b = std::clamp(std::floor(hi - 0.5), -1.0, n - 1.0);
  first = static_cast<int>(a);
  last = a <= b ? static_cast<int>(b) : first - 1;
}

}  // namespace

std::size_t Mask::count() const {
  return static_cast<std::size_t>(std::count_if(bits_.begin(), bits_.end(), [](std::uint8_t b) { return b != 0; }));
}

std::size_t Mask::count_and(const Mask& other) const {
  if (other.w_ != w_ || other.h_ != h_)
    throw InputError("", "Mask::count_and: the masks differ in size (" + std::to_string(w_) + "x" + std::to_string(h_) +
                             " and " + std::to_string(other.w_) + "x" + std::to_string(other.h_) + ")");
  std::size_t n = 0;
  for (std::size_t k = 0; k < bits_.size(); ++k) n += (bits_[k] && other.bits_[k]) ? 1 : 0;
  return n;
}

void Mask::fill_triangle(const Pixel2& a, const Pixel2& b, const Pixel2& c) { fill_convex({a, b, c}); }

void Mask::fill_convex(const std::vector<Pixel2>& polygon) {
  if (polygon.empty() || w_ <= 0 || h_ <= 0) return;
  if (!std::all_of(polygon.begin(), polygon.end(), finite)) return;
  const std::size_t n = polygon.size();
  double area2 = 0, xmin = polygon[0][0], xmax = xmin, ymin = polygon[0][1], ymax = ymin;
  for (std::size_t k = 0; k < n; ++k) {
    const Pixel2 &p = polygon[k], &q = polygon[(k + 1) % n];
    area2 += p[0] * q[1] - q[0] * p[1];
    xmin = std::min(xmin, p[0]), xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  }
  // Inside = left of every edge for a positive (shoelace) area, right of it otherwise. A degenerate
  // polygon (area 0) keeps the centres on its segments: off the line, one of two opposite edges fails.
  const double side = area2 >= 0 ? 1.0 : -1.0;

  int j0 = 0, j1 = 0;
  centre_range(ymin - kEdgeSlack, ymax + kEdgeSlack, h_, j0, j1);
  for (int j = j0; j <= j1; ++j) {
    const double py = j + 0.5;
    // Each edge a->b bounds the row's interval: side * cross(b - a, p - a) >= -slack * |b - a|,
    // linear in p.x: k * px + m >= 0.
    double lo = xmin - kEdgeSlack, hi = xmax + kEdgeSlack;
    for (std::size_t e = 0; e < n && lo <= hi; ++e) {
      const Pixel2 &a = polygon[e], &b = polygon[(e + 1) % n];
      const double ex = b[0] - a[0], ey = b[1] - a[1];
      const double k = -side * ey;
      const double m = side * (ex * (py - a[1]) + ey * a[0]) + kEdgeSlack * std::hypot(ex, ey);
      if (k > 0) {
        lo = std::max(lo, -m / k);
      } else if (k < 0) {
        hi = std::min(hi, -m / k);
      } else if (m < 0) {
        hi = lo - 1;  // a horizontal edge with the row on its outer side
      }
    }
    if (!(lo <= hi)) continue;  // also NaN from overflowing coordinates
    int i0 = 0, i1 = 0;
    centre_range(lo, hi, w_, i0, i1);
    for (int i = i0; i <= i1; ++i) bits_[static_cast<std::size_t>(j) * w_ + i] = 1;
  }
}

void Mask::stroke(const std::vector<Pixel2>& polyline, double radius) {
  if (polyline.empty() || !(radius >= 0) || !std::isfinite(radius) || w_ <= 0 || h_ <= 0) return;
  if (!std::all_of(polyline.begin(), polyline.end(), finite)) return;
  // Within `radius` of a segment = within the rectangle along it or the disc at one of its ends.
  for (const Pixel2& c : polyline) {
    int j0 = 0, j1 = 0;
    centre_range(c[1] - radius - kEdgeSlack, c[1] + radius + kEdgeSlack, h_, j0, j1);
    for (int j = j0; j <= j1; ++j) {
      const double dy = j + 0.5 - c[1];
      const double half = std::sqrt(std::max(0.0, radius * radius - dy * dy)) + kEdgeSlack;
      int i0 = 0, i1 = 0;
      centre_range(c[0] - half, c[0] + half, w_, i0, i1);
      for (int i = i0; i <= i1; ++i) bits_[static_cast<std::size_t>(j) * w_ + i] = 1;
    }
  }
  for (std::size_t k = 0; k + 1 < polyline.size(); ++k) {
    const Pixel2 &a = polyline[k], &b = polyline[k + 1];
    const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
    if (!(len > 0)) continue;
    const double nx = -dy / len * radius, ny = dx / len * radius;
    fill_convex({{a[0] + nx, a[1] + ny}, {b[0] + nx, b[1] + ny}, {b[0] - nx, b[1] - ny}, {a[0] - nx, a[1] - ny}});
  }
}

}  // namespace gf::abstraction
