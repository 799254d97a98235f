// SPDX-License-Identifier: GPL-3.0-or-later
// The outside of a surface by the sky it sees; see outside.h.
#include "abstraction/outside.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "gestalt/visibility.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::add;
using mesh::cross;
using mesh::dot;
using mesh::normalised;
using mesh::scale;

constexpr int kRays = 32;
constexpr double kOffset = 0.02;  // metres off the surface

// Directions over the hemisphere about +z (Fibonacci spiral, cosine-spread).
std::vector<Vec3> hemisphere() {
  std::vector<Vec3> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kRays; ++i) {
    const double z = 1.0 - (i + 0.5) / kRays, r = std::sqrt(1 - z * z), a = golden * i;
    d.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  return d;
}

}  // namespace

FrontOf sky_side(const mesh::Model& model) {
  auto scene = std::make_shared<gestalt::detail::ElementScene>(model);
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const auto& e : model.elements)
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const FrontOf fallback = away_from(std::isfinite(lo[0]) ? scale(add(lo, hi), 0.5) : Vec3{0, 0, 0});
  const std::vector<Vec3> dirs = hemisphere();
  return [scene, fallback, dirs](const Vec3& point, const Vec3& normal) -> Vec3 {
    const Vec3 n = normalised(normal, Vec3{0, 0, 1});
    // A frame about n.
    const Vec3 t = normalised(cross(std::abs(n[2]) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0}, n), Vec3{1, 0, 0});
    const Vec3 b = cross(n, t);
    std::vector<std::uint32_t> hits;
    auto escapes = [&](double side) {
      const Vec3 o = add(point, scale(n, side * kOffset));
      int free = 0;
      for (const Vec3& d : dirs) {
        const Vec3 w = add(add(scale(t, d[0]), scale(b, d[1])), scale(n, side * d[2]));
        hits.clear();
        free += scene->all_hits(o, w, hits) < 0;
      }
      return free;
    };
    const int front = escapes(1.0), back = escapes(-1.0);
    if (front == back) return fallback(point, n);
    return front > back ? n : scale(n, -1.0);
  };
}

}  // namespace gf::abstraction
