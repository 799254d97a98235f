// SPDX-License-Identifier: GPL-3.0-or-later
// Visual summarization (thesis 3.5.1); see summarize.h.
#include "abstraction/summarize.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "abstraction/members.h"
#include "core/error.h"
#include "mesh/pca.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::add;
using mesh::dot;
using mesh::norm;
using mesh::normalised;
using mesh::scale;
using mesh::sub;

// The unit axis the member is scaled along: its principal axis nearest `dir`,
// or dir's projection into the plane of two axes PCA cannot tell apart.
Vec3 scaling_axis(const mesh::Element& e, const Vec3& dir) {
  const mesh::PointPca p = mesh::point_pca(e.positions);
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(dot(p.axes[k], dir)) > std::abs(dot(p.axes[best], dir))) best = k;
  for (int k = 0; k < 3; ++k) {
    if (k == best) continue;
    const double a = p.sigma[best], b = p.sigma[k];
    if (std::max(a, b) > 0 && std::min(a, b) >= 0.9 * std::max(a, b)) {
      const Vec3 in_plane = add(scale(p.axes[best], dot(p.axes[best], dir)), scale(p.axes[k], dot(p.axes[k], dir)));
      if (norm(in_plane) > 1e-9) return normalised(in_plane, p.axes[best]);
    }
  }
  return dot(p.axes[best], dir) < 0 ? scale(p.axes[best], -1.0) : p.axes[best];
}

}  // namespace

const char* summary_direction_name(SummaryDirection d) {
  switch (d) {
    case SummaryDirection::automatic:
      return "auto";
    case SummaryDirection::rows:
      return "rows";
    case SummaryDirection::columns:
      return "columns";
  }
  return "auto";
}

int summary_count(int n, double strength, double dominance) {
  const double a = strength * (1.0 - 0.5 * dominance);
  return std::max(2, static_cast<int>(std::lround(n * (1.0 - a))));
}

SummaryDirection resolve_direction(const Lattice& l, SummaryDirection d) {
  if (norm(l.step_v) == 0)  // a path: along its one line, whatever was asked
    return l.columns == 1 && l.rows > 1 ? SummaryDirection::rows : SummaryDirection::columns;
  if (d != SummaryDirection::automatic) return d;
  return l.columns >= l.rows ? SummaryDirection::columns : SummaryDirection::rows;
}

LatticeAxis lattice_axis(const Lattice& l, SummaryDirection direction) {
  LatticeAxis a;
  a.direction = resolve_direction(l, direction);
  const bool path = norm(l.step_v) == 0;
  a.along_columns = a.direction == SummaryDirection::columns;
  a.step = path || a.along_columns ? l.step_u : l.step_v;
  int lo = INT32_MAX, hi = INT32_MIN;
  for (const auto& c : l.cells) {
    const int place = a.along_columns ? c[1] : c[0];
    lo = std::min(lo, place), hi = std::max(hi, place);
  }
  a.cells = l.cells.empty() ? 0 : hi - lo + 1;
  return a;
}

SummaryResult summarize(const mesh::Model& model, const Lattice& l, SummaryDirection direction, int k) {
  if (l.order.empty() || l.cells.size() != l.order.size())
    throw InputError("", "a summary needs the lattice cells of its members");
  SummaryResult r;
  const LatticeAxis axis = lattice_axis(l, direction);
  r.direction = axis.direction;
  const bool along_u = axis.along_columns;
  const Vec3 step = axis.step;
  if (!(norm(step) > 0)) throw InputError("", "the lattice has no step along that direction");
  const Vec3 dir = normalised(step, Vec3{1, 0, 0});
  r.spacing = norm(step);
  // Lines and places: a row's places are its columns, a column's its rows.
  std::map<int, std::vector<std::uint32_t>> lines;
  for (std::size_t i = 0; i < l.order.size(); ++i) lines[along_u ? l.cells[i][0] : l.cells[i][1]].push_back(l.order[i]);
  r.n = axis.cells;
  if (k < 1 || k >= r.n)
    throw InputError("", "k = " + std::to_string(k) + " exemplars for " + std::to_string(r.n) +
                             " cells along the direction: k must be at least 1 and below " + std::to_string(r.n));
  r.k = k;

  double x_min = INFINITY, x_max = -INFINITY, length_sum = 0;
  for (const std::uint32_t id : l.order) {
    if (model.elements.at(id).positions.empty())
      throw InputError("", "member " + model.elements[id].name + " has no vertices");
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : model.elements.at(id).positions) {
      const double x = dot(p, dir);
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    x_min = std::min(x_min, lo), x_max = std::max(x_max, hi);
    length_sum += hi - lo;
  }
  r.extent = x_max - x_min;
  r.length = length_sum / static_cast<double>(l.order.size());
  if (!(r.length > 0)) throw InputError("", "the members have no length along the lattice direction");
  r.new_spacing = r.extent / (k - 1 + r.length / r.spacing);
  r.new_length = r.new_spacing * r.length / r.spacing;
  r.scale = r.new_spacing / r.spacing;

  for (const auto& [line, members] : lines) {
    std::vector<std::pair<double, std::uint32_t>> at;  // centroid position along dir
    for (const std::uint32_t id : members) at.push_back({dot(surface_centroid(model.elements.at(id)), dir), id});
    for (int j = 0; j < k; ++j) {
      const double x = x_min + r.new_length / 2 + j * r.new_spacing;
      std::pair<double, std::uint32_t> best = at.front();
      for (const auto& a : at)
        if (std::abs(a.first - x) < std::abs(best.first - x) ||
            (std::abs(a.first - x) == std::abs(best.first - x) && a.second < best.second))
          best = a;
      const mesh::Element& src = model.elements.at(best.second);
      const Vec3 c = surface_centroid(src);
      const Vec3 axis = scaling_axis(src, dir);
      r.max_axis_angle_deg =
          std::max(r.max_axis_angle_deg, std::acos(std::clamp(std::abs(dot(axis, dir)), 0.0, 1.0)) * 180.0 / M_PI);
      Exemplar ex;
      ex.source = best.second;
      ex.line = line;
      ex.index = j;
      ex.element = src;
      // Scale about the centroid along `axis`, then move the centroid to x along dir.
      const Vec3 shift = scale(dir, x - best.first);
      for (Vec3& p : ex.element.positions) {
        const Vec3 d = sub(p, c);
        p = add(add(c, add(d, scale(axis, (r.scale - 1.0) * dot(d, axis)))), shift);
      }
      r.exemplars.push_back(std::move(ex));
    }
  }
  return r;
}

}  // namespace gf::abstraction
