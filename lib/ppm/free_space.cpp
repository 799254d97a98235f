#include "ppm/free_space.h"

#include <algorithm>
#include <cmath>

namespace gf::ppm {

using geo::Vec2;

namespace {

double orient(Vec2 a, Vec2 b, Vec2 c) { return geo::cross(b - a, c - a); }

// Proper crossing of segments pq and ab, with the half-open rule on both so
// that a crossing through a shared vertex is counted once.
bool crosses(Vec2 p, Vec2 q, Vec2 a, Vec2 b) {
  const bool s1 = orient(a, b, p) > 0.0, s2 = orient(a, b, q) > 0.0;
  if (s1 == s2) return false;
  const bool t1 = orient(p, q, a) > 0.0, t2 = orient(p, q, b) > 0.0;
  return t1 != t2;
}

// Clips the segment a + t (b - a), t in [t0, t1], to `box` (Liang-Barsky);
// false when nothing of it is inside.
bool clip_segment(Vec2 a, Vec2 b, const geo::Box& box, double& t0, double& t1) {
  const Vec2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - box.min.x, box.max.x - a.x, a.y - box.min.y, box.max.y - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
  }
  return t0 <= t1;
}

// Builds a CSR list of the items whose boxes overlap each cell.
template <class BoxOf>
void bucket(std::size_t count, BoxOf box_of, Vec2 origin, double cell, int nx, int ny,
            std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& list) {
  start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
  auto cell_range = [&](const geo::Box& b, int& i0, int& i1, int& j0, int& j1) {
    i0 = std::clamp(static_cast<int>(std::floor((b.min.x - origin.x) / cell)), 0, nx - 1);
    i1 = std::clamp(static_cast<int>(std::floor((b.max.x - origin.x) / cell)), 0, nx - 1);
    j0 = std::clamp(static_cast<int>(std::floor((b.min.y - origin.y) / cell)), 0, ny - 1);
    j1 = std::clamp(static_cast<int>(std::floor((b.max.y - origin.y) / cell)), 0, ny - 1);
  };
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
      list.assign(start.back(), 0);
      fill.assign(start.begin(), start.end() - 1);
    }
    for (std::size_t k = 0; k < count; ++k) {
      int i0, i1, j0, j1;
      cell_range(box_of(k), i0, i1, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const std::size_t c = static_cast<std::size_t>(j) * nx + i;
          if (pass == 0)
            ++start[c + 1];
          else
            list[fill[c]++] = static_cast<std::uint32_t>(k);
        }
    }
  }
}

}  // namespace

FreeSpace::FreeSpace(const geo::MultiPolygon& lot, const std::vector<const Building*>& buildings,
                     const Envelope& envelope, ActiveArea active, double cell_hint,
                     const std::vector<KeepOff>& keep_off)
    : lot_(&lot), buildings_(buildings), envelope_(envelope), active_(std::move(active)) {
  box_ = geo::bounds(lot);
  if (active_.kind == ActiveArea::Kind::circles) {
    geo::Box cb;
    for (const Circle& c : active_.circles)
      cb.extend(geo::Box{c.centre - Vec2{c.radius, c.radius}, c.centre + Vec2{c.radius, c.radius}});
    box_ = geo::Box{{std::max(box_.min.x, cb.min.x), std::max(box_.min.y, cb.min.y)},
                    {std::min(box_.max.x, cb.max.x), std::min(box_.max.y, cb.max.y)}};
    if (box_.empty()) box_ = geo::Box{geo::bounds(lot).min, geo::bounds(lot).min};
  }
  const double extent = std::max({box_.width(), box_.height(), 1e-3});
  cell_ = std::max(cell_hint, 1e-3);
  const double max_cells = 4.0e6;
  if ((box_.width() / cell_ + 2) * (box_.height() / cell_ + 2) > max_cells)
    cell_ = std::sqrt(box_.width() * box_.height() / max_cells) * 1.05 + extent * 1e-6;
  // The grid is shifted by an irrational share of a cell so that cell
  // centres do not fall on the round coordinates of drawn test shapes.
  origin_ = box_.min - Vec2{cell_ * 0.381966, cell_ * 0.381966};
  nx_ = std::max(1, static_cast<int>(std::ceil((box_.max.x - origin_.x) / cell_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil((box_.max.y - origin_.y) / cell_)) + 1);
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;

  geo::for_each_edge(lot, [&](Vec2 a, Vec2 b) { edges_.push_back({a, b}); });
  const double band = envelope_.lot_edge + (active_.kind == ActiveArea::Kind::band ? active_.band_width : 0.0);
  bucket(
      edges_.size(),
      [&](std::size_t k) {
        geo::Box b;
        b.extend(edges_[k].a);
        b.extend(edges_[k].b);
        return b.inflated(band);
      },
      origin_, cell_, nx_, ny_, edge_start_, edge_list_);
  const double reach = std::max({envelope_.walls, envelope_.doors, envelope_.windows});
  bucket(
      buildings_.size(), [&](std::size_t k) { return buildings_[k]->box.inflated(reach); }, origin_, cell_, nx_, ny_,
      building_start_, building_list_);

  const geo::Box grid_box{origin_, origin_ + Vec2{nx_ * cell_, ny_ * cell_}};
  // Keep-off lines are clipped to the grid (with their clearance) and
  // bucketed in pieces of about a cell, so that a long road across the lot
  // lands only in the cells along it, not in every cell of its box.
  std::vector<std::pair<geo::Box, std::uint32_t>> pieces;
  for (const KeepOff& k : keep_off) {
    geo::Box b;
    b.extend(k.a);
    b.extend(k.b);
    if (!(k.clearance > 0.0) || !b.inflated(k.clearance).overlaps(grid_box)) continue;
    double t0 = 0.0, t1 = 1.0;
    if (!clip_segment(k.a, k.b, grid_box.inflated(k.clearance), t0, t1)) continue;
    const auto index = static_cast<std::uint32_t>(keep_off_.size());
    keep_off_.push_back(k);
    const Vec2 a = k.a + (k.b - k.a) * t0, d = (k.b - k.a) * (t1 - t0);
    const auto n = static_cast<std::size_t>(std::clamp(std::ceil(geo::length(d) / cell_), 1.0, 1.0e6));
    for (std::size_t q = 0; q < n; ++q) {
      geo::Box piece;
      piece.extend(a + d * (static_cast<double>(q) / static_cast<double>(n)));
      piece.extend(a + d * (static_cast<double>(q + 1) / static_cast<double>(n)));
      pieces.push_back({piece.inflated(k.clearance), index});
    }
  }
  bucket(
      pieces.size(), [&](std::size_t k) { return pieces[k].first; }, origin_, cell_, nx_, ny_, keep_start_, keep_list_);
  {
    // Piece numbers to keep-off numbers, once per cell.
    std::uint32_t out = 0;
    for (std::size_t c = 0; c + 1 < keep_start_.size(); ++c) {
      const std::uint32_t begin = keep_start_[c], end = keep_start_[c + 1];
      keep_start_[c] = out;
      for (std::uint32_t k = begin; k < end; ++k) {
        const std::uint32_t line = pieces[keep_list_[k]].second;
        if (out == keep_start_[c] || keep_list_[out - 1] != line) keep_list_[out++] = line;
      }
    }
    keep_start_.back() = out;
    keep_list_.resize(out);
  }

  // Cell centres in or out of the lot, row by row with a scanline.
  centre_in_lot_.assign(cells, 0);
  std::vector<double> xs;
  for (int j = 0; j < ny_; ++j) {
    const double y = origin_.y + (j + 0.5) * cell_;
    xs.clear();
    for (const Segment& s : edges_)
      if ((s.a.y > y) != (s.b.y > y)) xs.push_back(s.a.x + (y - s.a.y) * (s.b.x - s.a.x) / (s.b.y - s.a.y));
    std::sort(xs.begin(), xs.end());
    std::size_t k = 0;
    bool inside = false;
    for (int i = 0; i < nx_; ++i) {
      const double x = origin_.x + (i + 0.5) * cell_;
      while (k < xs.size() && xs[k] <= x) {
        inside = !inside;
        ++k;
      }
      centre_in_lot_[index(i, j)] = inside;
    }
  }

  state_.assign(cells, mixed);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const std::size_t c = index(i, j);
      const bool has_edges = edge_start_[c + 1] > edge_start_[c];
      const bool has_buildings = building_start_[c + 1] > building_start_[c] || keep_start_[c + 1] > keep_start_[c];
      if (!has_edges) {
        // No lot edge within the band of this cell: for the band strategy no
        // point here can be close enough to the edge.
        if (!centre_in_lot_[c] || active_.kind == ActiveArea::Kind::band)
          state_[c] = blocked;
        else if (!has_buildings && active_.kind == ActiveArea::Kind::whole)
          state_[c] = clear;
      }
    }
}

bool FreeSpace::in_lot(std::size_t cell, Vec2 p) const {
  bool inside = centre_in_lot_[cell];
  const std::size_t j = cell / nx_, i = cell % nx_;
  const Vec2 c{origin_.x + (i + 0.5) * cell_, origin_.y + (j + 0.5) * cell_};
  for (std::uint32_t k = edge_start_[cell]; k < edge_start_[cell + 1]; ++k) {
    const Segment& s = edges_[edge_list_[k]];
    if (crosses(c, p, s.a, s.b)) inside = !inside;
  }
  return inside;
}

bool FreeSpace::near_building(std::size_t cell, Vec2 p) const {
  for (std::uint32_t k = building_start_[cell]; k < building_start_[cell + 1]; ++k) {
    const Building& b = *buildings_[building_list_[k]];
    if (!b.box.inflated(std::max({envelope_.walls, envelope_.doors, envelope_.windows})).contains(p)) continue;
    for (Vec2 d : b.doors)
      if (geo::distance_squared(p, d) < envelope_.doors * envelope_.doors) return true;
    for (Vec2 w : b.windows)
      if (geo::distance_squared(p, w) < envelope_.windows * envelope_.windows) return true;
    if (!b.box.inflated(envelope_.walls).contains(p)) continue;
    if (geo::contains(b.footprint, p)) return true;
    if (envelope_.walls > 0.0 && geo::distance_to_boundary(b.footprint, p) < envelope_.walls) return true;
  }
  return false;
}

bool FreeSpace::in_active(std::size_t cell, Vec2 p) const {
  switch (active_.kind) {
    case ActiveArea::Kind::whole:
      return true;
    case ActiveArea::Kind::band: {
      const double b = envelope_.lot_edge + active_.band_width;
      for (std::uint32_t k = edge_start_[cell]; k < edge_start_[cell + 1]; ++k) {
        const Segment& s = edges_[edge_list_[k]];
        if (geo::distance_to_segment(p, s.a, s.b) <= b) return true;
      }
      return false;
    }
    case ActiveArea::Kind::circles:
      for (const Circle& c : active_.circles)
        if (geo::distance_squared(p, c.centre) <= c.radius * c.radius) return true;
      return false;
  }
  return false;
}

bool FreeSpace::is_free(Vec2 p) const {
  if (!box_.contains(p)) return false;
  const int i = std::clamp(static_cast<int>((p.x - origin_.x) / cell_), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>((p.y - origin_.y) / cell_), 0, ny_ - 1);
  const std::size_t c = index(i, j);
  switch (state_[c]) {
    case blocked:
      return false;
    case clear:
      return true;
    default:
      break;
  }
  if (!in_active(c, p)) return false;
  if (!in_lot(c, p)) return false;
  if (envelope_.lot_edge > 0.0)
    for (std::uint32_t k = edge_start_[c]; k < edge_start_[c + 1]; ++k) {
      const Segment& s = edges_[edge_list_[k]];
      if (geo::distance_to_segment(p, s.a, s.b) < envelope_.lot_edge) return false;
    }
  for (std::uint32_t k = keep_start_[c]; k < keep_start_[c + 1]; ++k) {
    const KeepOff& s = keep_off_[keep_list_[k]];
    if (geo::distance_to_segment(p, s.a, s.b) < s.clearance) return false;
  }
  return !near_building(c, p);
}

}  // namespace gf::ppm
