#include "growth/grow.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/rng.h"

namespace gf::growth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kSlots = 5;
// Edge of the marker grid's cells as a fraction of the largest perception
// radius: smaller cells fit the perception ball more tightly but cost more
// per scanned row and per cell when the grid is compacted.
constexpr double kMarkerCell = 0.33;
// Marker directions are summed in fixed point (units of 2^-32), exactly and so
// independent of the order of the markers.
constexpr double kDirScale = 4294967296.0;  // per node: terminal bud (0) and up to 4 lateral buds
const Vec3 kUp{0.0, 0.0, 1.0};

// A marker within a bud's perception radius: its squared distance (the key of
// the competition) and the slots whose cone holds it (bit s: slot s).
struct Seen {
  std::uint32_t marker;
  float d2;
  std::uint8_t slots;
};

// A metamer: the internode ending at `pos`, its buds and its place in the tree.
struct Node {
  Vec3 pos, dir;
  std::int32_t parent = -1;
  std::int32_t born = 0;
  double phi = 0.0;        // phyllotactic azimuth of the node's lateral buds, radians
  std::uint8_t order = 0;  // branch order (0 = trunk)
  bool main = true;        // continues the parent's axis
  std::uint8_t buds = 0;   // bit s set: bud in slot s alive
  std::array<Vec3, kSlots> bud_dir{};
  // Colonisation cache: the markers this node's live buds perceive, with the
  // slots that perceive each. Markers are only ever removed and a node's bud
  // directions fixed (both change only at a pruning cut, which clears every
  // cache), so the list is made once and then only filtered.
  std::vector<Seen> seen;
  bool scanned = false;
};

struct PlantState {
  const GrowthPlant* plant = nullptr;
  const GrowthParams* params = nullptr;
  Vec3 base;
  CrownEnvelope env, cut_env;
  int start = 0, cut = -1, cycles = 0;
  bool pruned = false;
  std::vector<Node> nodes;
  Rng rng{0};
  std::size_t created = 0;
  std::vector<Vec3> grown;  // positions of this cycle's new internodes
  double step = 0.0, r_perceive = 0.0, r_occupy = 0.0, cos_perceive = 0.0;
  // Per cycle: light per node; marker count, direction sum and Q per bud slot.
  std::vector<double> light;
  std::vector<int> count;
  std::vector<std::array<std::int64_t, 3>> dir_sum;  // fixed point, kDirScale
};

// Voxel light grid, aligned to multiples of the voxel edge so that a voxel's
// value does not depend on how far the lot reaches.
class LightGrid {
 public:
  void init(double h, double xmin, double ymin, double xmax, double ymax, double zmax) {
    h_ = h;
    i0_ = static_cast<int>(std::floor(xmin / h));
    j0_ = static_cast<int>(std::floor(ymin / h));
    nx_ = static_cast<int>(std::floor(xmax / h)) - i0_ + 1;
    ny_ = static_cast<int>(std::floor(ymax / h)) - j0_ + 1;
    nz_ = static_cast<int>(std::ceil(zmax / h)) + 1;
    const std::size_t n = static_cast<std::size_t>(nx_) * ny_ * nz_;
    solid_.assign(n, 0);
    fixed_.assign(n, 0.0f);
    dynamic_.assign(n, 0.0f);
  }

  // Voxel of p relative to the grid; false when outside it.
  bool voxel(Vec3 p, int& i, int& j, int& k) const {
    i = static_cast<int>(std::floor(p.x / h_)) - i0_;
    j = static_cast<int>(std::floor(p.y / h_)) - j0_;
    k = std::max(0, static_cast<int>(std::floor(p.z / h_)));
    return i >= 0 && j >= 0 && i < nx_ && j < ny_ && k < nz_;
  }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny_ + j) * static_cast<std::size_t>(nx_) + i;
  }
  bool solid(Vec3 p) const {
    int i, j, k;
    return voxel(p, i, j, k) && solid_[index(i, j, k)];
  }
  // Light in [0, 1]: 1 under open sky, 0 inside a building.
  double light(Vec3 p) const {
    int i, j, k;
    if (!voxel(p, i, j, k)) return 1.0;
    const std::size_t v = index(i, j, k);
    if (solid_[v]) return 0.0;
    return std::clamp(1.0 - static_cast<double>(fixed_[v]) - static_cast<double>(dynamic_[v]), 0.0, 1.0);
  }
  Vec3 gradient(Vec3 p) const {
    const Vec3 g{light(p + Vec3{h_, 0, 0}) - light(p - Vec3{h_, 0, 0}),
                 light(p + Vec3{0, h_, 0}) - light(p - Vec3{0, h_, 0}),
                 light(p + Vec3{0, 0, h_}) - light(p - Vec3{0, 0, h_})};
    return length(g) > 1e-9 ? normalized(g) : Vec3{};
  }

  void rasterize(const GrowthObstacle& o) {
    const geo::Box b = geo::bounds(o.footprint);
    const int ia = std::max(0, static_cast<int>(std::floor(b.min.x / h_)) - i0_);
    const int ib = std::min(nx_ - 1, static_cast<int>(std::floor(b.max.x / h_)) - i0_);
    const int ja = std::max(0, static_cast<int>(std::floor(b.min.y / h_)) - j0_);
    const int jb = std::min(ny_ - 1, static_cast<int>(std::floor(b.max.y / h_)) - j0_);
    for (int j = ja; j <= jb; ++j)
      for (int i = ia; i <= ib; ++i) {
        const geo::Vec2 c{(i + i0_ + 0.5) * h_, (j + j0_ + 0.5) * h_};
        if (!geo::contains(o.footprint, c)) continue;
        for (int k = 0; k < nz_ && (k + 0.5) * h_ < o.height; ++k) solid_[index(i, j, k)] = 1;
      }
  }

  // Buildings shade what lies below and beside them: a voxel d layers below
  // a solid voxel within a 45-degree pyramid gets strength (1 - d/(depth+1)).
  void shade_obstacles(double strength, int depth) {
    const int inf = 1 << 20;
    std::vector<int> above(static_cast<std::size_t>(nx_) * ny_, inf), here(above.size());
    for (int k = nz_ - 1; k >= 0; --k) {
      for (int j = 0; j < ny_; ++j)
        for (int i = 0; i < nx_; ++i) {
          const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
          if (solid_[index(i, j, k)]) {
            here[c] = 0;
            continue;
          }
          int d = inf;
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              const int ii = i + di, jj = j + dj;
              if (ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_) continue;
              d = std::min(d, above[static_cast<std::size_t>(jj) * nx_ + ii]);
            }
          here[c] = d >= inf ? inf : d + 1;
          if (here[c] <= depth) fixed_[index(i, j, k)] = static_cast<float>(strength * (1.0 - here[c] / (depth + 1.0)));
        }
      std::swap(above, here);
    }
  }

  void clear_dynamic() {
    const std::size_t layer = static_cast<std::size_t>(nx_) * ny_;
    tbb::parallel_for(0, nz_, [&](int k) {
      std::fill(dynamic_.begin() + static_cast<std::ptrdiff_t>(k * layer),
                dynamic_.begin() + static_cast<std::ptrdiff_t>((k + 1) * layer), 0.0f);
    });
  }

  // Shadow propagation (Palubicki et al. 2009, 4.1): every source voxel adds
  // w * b^-q to the (2q+1)^2 voxels q layers below it, q = 1..depth. Sources
  // come sorted by voxel, and each layer below is filled by one task that
  // takes the sources above it in that order: every voxel's sum runs in an
  // order of its own, whatever the thread count.
  void propagate(std::vector<std::pair<std::size_t, float>>& sources, double b, int depth) {
    std::stable_sort(sources.begin(), sources.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<float> falloff(static_cast<std::size_t>(depth) + 1);
    for (int q = 0; q <= depth; ++q) falloff[static_cast<std::size_t>(q)] = static_cast<float>(std::pow(b, -q));
    // Merged sources (one weight per voxel), in voxel order, hence by layer.
    std::vector<std::pair<std::size_t, float>> merged;
    for (std::size_t s = 0; s < sources.size();) {
      const std::size_t v = sources[s].first;
      float w = 0.0f;
      for (; s < sources.size() && sources[s].first == v; ++s) w += sources[s].second;
      merged.emplace_back(v, w);
    }
    const std::size_t layer = static_cast<std::size_t>(nx_) * ny_;
    tbb::parallel_for(0, nz_, [&](int target) {
      // Sources in layers target + 1 .. target + depth.
      const auto first = std::lower_bound(merged.begin(), merged.end(), (static_cast<std::size_t>(target) + 1) * layer,
                                          [](const auto& x, std::size_t v) { return x.first < v; });
      const auto last = std::lower_bound(first, merged.end(), (static_cast<std::size_t>(target) + depth + 1) * layer,
                                         [](const auto& x, std::size_t v) { return x.first < v; });
      for (auto it = first; it != last; ++it) {
        const std::size_t v = it->first;
        const int i = static_cast<int>(v % static_cast<std::size_t>(nx_));
        const int j = static_cast<int>((v / static_cast<std::size_t>(nx_)) % static_cast<std::size_t>(ny_));
        const int q = static_cast<int>(v / layer) - target;
        const float add = it->second * falloff[static_cast<std::size_t>(q)];
        for (int jj = std::max(0, j - q); jj <= std::min(ny_ - 1, j + q); ++jj)
          for (int ii = std::max(0, i - q); ii <= std::min(nx_ - 1, i + q); ++ii)
            dynamic_[index(ii, jj, target)] += add;
      }
    });
  }

 private:
  double h_ = 0.5;
  int i0_ = 0, j0_ = 0, nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint8_t> solid_;
  std::vector<float> fixed_, dynamic_;
};

// Uniform grid of points, cells aligned to multiples of the cell edge. Each
// cell's points are stored contiguously (position and id), in the order they
// were given, so that a scan reads memory in sequence.
class PointGrid {
 public:
  void build(const std::vector<Vec3>& points, const std::vector<std::uint32_t>& ids, double cell) {
    cell_ = cell;
    inv_ = 1.0 / cell;
    lo_ = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    hi_ = {std::numeric_limits<int>::min(), std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
    cells_.resize(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const auto c = cell_of(points[ids[k]]);
      for (int a = 0; a < 3; ++a) lo_[a] = std::min(lo_[a], c[a]), hi_[a] = std::max(hi_[a], c[a]);
    }
    if (ids.empty()) lo_ = hi_ = {0, 0, 0};
    for (int a = 0; a < 3; ++a) n_[a] = hi_[a] - lo_[a] + 1;
    start_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      cells_[k] = static_cast<std::uint32_t>(flat(cell_of(points[ids[k]])));
      ++start_[cells_[k] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(ids.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < ids.size(); ++k) items_[fill[cells_[k]]++] = {points[ids[k]], ids[k]};
  }

  // Renumbers the points in the grid's order (id = place in the grid) and
  // writes their positions in that order, so that nearby points get nearby ids.
  void renumber(std::vector<Vec3>& points) {
    points.resize(items_.size());
    for (std::size_t k = 0; k < items_.size(); ++k) {
      items_[k].id = static_cast<std::uint32_t>(k);
      points[k] = items_[k].pos;
    }
  }

  std::size_t size() const { return items_.size(); }

  // Drops the points for which keep(id) is false; the others keep their order.
  template <class Keep>
  void compact(Keep&& keep) {
    std::uint32_t out = 0;
    const std::size_t n_cells = start_.size() - 1;
    std::uint32_t begin = start_[0];
    for (std::size_t c = 0; c < n_cells; ++c) {
      const std::uint32_t end = start_[c + 1];
      start_[c] = out;
      for (std::uint32_t s = begin; s < end; ++s)
        if (keep(items_[s].id)) items_[out++] = items_[s];
      begin = end;
    }
    start_[n_cells] = out;
    items_.resize(out);
  }

  // Calls f(id, position) for every point in the cells that meet the ball of
  // radius `reach` about p (a superset of the points within `reach` of p).
  // Cells are culled exactly against the ball, row by row along x.
  template <class F>
  void near(Vec3 p, double reach, F&& f) const {
    reach = reach * (1.0 + 1e-9) + 1e-9;  // slack for rounding at cell edges: never miss a point
    const double r2 = reach * reach;
    const int za = std::max(lo_[2], cell_index(p.z - reach)), zb = std::min(hi_[2], cell_index(p.z + reach));
    const int ya = std::max(lo_[1], cell_index(p.y - reach)), yb = std::min(hi_[1], cell_index(p.y + reach));
    for (int z = za; z <= zb; ++z) {
      const double gz = gap(p.z, z), rz = r2 - gz * gz;
      if (rz < 0.0) continue;
      for (int y = ya; y <= yb; ++y) {
        const double gy = gap(p.y, y), ry = rz - gy * gy;
        if (ry < 0.0) continue;
        const double rx = std::sqrt(ry);
        const int xa = std::max(lo_[0], cell_index(p.x - rx)), xb = std::min(hi_[0], cell_index(p.x + rx));
        if (xa > xb) continue;
        // Cells of one row along x are adjacent in the flat layout.
        const std::size_t row = flat({xa, y, z});
        const std::uint32_t end = start_[row + static_cast<std::size_t>(xb - xa) + 1];
        for (std::uint32_t s = start_[row]; s < end; ++s) f(items_[s].id, items_[s].pos);
      }
    }
  }

 private:
  struct Item {
    Vec3 pos;
    std::uint32_t id;
  };
  int cell_index(double v) const { return static_cast<int>(std::floor(v * inv_)); }
  // Distance from coordinate v to the slab of cell c along one axis.
  double gap(double v, int c) const {
    const double a = c * cell_, b = a + cell_;
    return v < a ? a - v : (v > b ? v - b : 0.0);
  }
  std::array<int, 3> cell_of(Vec3 p) const { return {cell_index(p.x), cell_index(p.y), cell_index(p.z)}; }
  std::size_t flat(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2] - lo_[2]) * n_[1] + (c[1] - lo_[1])) * n_[0] + (c[0] - lo_[0]);
  }
  double cell_ = 1.0, inv_ = 1.0;
  std::array<int, 3> lo_{}, hi_{}, n_{1, 1, 1};
  std::vector<std::uint32_t> start_, cells_;
  std::vector<Item> items_;
};

// Bud directions around axis d: `count` buds at angle theta from d, starting
// at azimuth phi and spread evenly, each perturbed by the plant's jitter.
void set_lateral_buds(Node& node, const GrowthParams& g, Rng& rng, int count, double theta) {
  const Vec3 d = node.dir;
  const Vec3 ref = std::abs(d.z) < 0.9 ? kUp : Vec3{1.0, 0.0, 0.0};
  const Vec3 u = normalized(cross(d, ref));
  const Vec3 w = cross(d, u);
  for (int s = 0; s < count; ++s) {
    const double az = node.phi + 2.0 * kPi * s / count + rng.normal() * g.jitter * kDeg;
    const double th = std::clamp(theta + rng.normal() * g.jitter * kDeg, 0.0, kPi);
    node.bud_dir[static_cast<std::size_t>(s + 1)] =
        normalized(d * std::cos(th) + (u * std::cos(az) + w * std::sin(az)) * std::sin(th));
    node.buds |= static_cast<std::uint8_t>(1u << (s + 1));
  }
}

void sample_markers(const CrownEnvelope& env, Vec3 base, double density, std::size_t max_markers, Rng& rng,
                    const LightGrid& grid, std::vector<Vec3>& out) {
  const double want = std::min(static_cast<double>(max_markers), density * env.volume());
  const std::size_t n = static_cast<std::size_t>(want);
  if (n == 0 || env.height <= env.base || env.radius <= 0.0) return;
  const std::size_t max_tries = 20 * n + 100;
  std::size_t made = 0;
  for (std::size_t t = 0; t < max_tries && made < n; ++t) {
    const Vec3 rel{rng.uniform(-env.radius, env.radius), rng.uniform(-env.radius, env.radius),
                   rng.uniform(env.base, env.height)};
    if (!env.contains(rel)) continue;
    ++made;
    const Vec3 p = base + rel;
    if (!grid.solid(p)) out.push_back(p);  // markers inside buildings are removed
  }
}

// Removes nodes for which drop(i) holds, with their subtrees; keeps index order.
template <class Drop>
std::size_t remove_nodes(std::vector<Node>& nodes, Drop&& drop) {
  std::vector<std::int32_t> map(nodes.size(), -1);
  std::vector<Node> kept;
  kept.reserve(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::int32_t p = nodes[i].parent;
    if (i > 0 && (map[static_cast<std::size_t>(p)] < 0 || drop(i))) continue;
    map[i] = static_cast<std::int32_t>(kept.size());
    kept.push_back(std::move(nodes[i]));  // drop(i) has already read it
    if (i > 0) kept.back().parent = map[static_cast<std::size_t>(p)];
  }
  const std::size_t removed = nodes.size() - kept.size();
  nodes = std::move(kept);
  return removed;
}

void validate(const std::vector<GrowthPlant>& plants, const std::vector<GrowthParams>& params, const GrowthOptions& o) {
  if (plants.size() != params.size())
    throw InputError(
        "grow_lot", std::to_string(plants.size()) + " plants but " + std::to_string(params.size()) + " parameter sets");
  if (!(o.voxel > 0.0) || o.max_cycles < 1 || o.regrowth_cycles < 0)
    throw InputError("grow_lot", "options: voxel must be positive and max_cycles at least 1");
  for (std::size_t i = 0; i < plants.size(); ++i) {
    const GrowthPlant& p = plants[i];
    const std::string where = "plant '" + p.id + "'";
    if (!(p.age > 0.0 && p.age <= o.max_age))
      throw InputError(where,
                       "age " + std::to_string(p.age) + " is outside (0, " + std::to_string(o.max_age) + "] years");
    if (!(p.pruning > 0.0 && p.pruning <= 1.0))
      throw InputError(where, "pruning gamma " + std::to_string(p.pruning) + " is outside (0, 1]");
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y)) throw InputError(where, "position is not finite");
    if (!(params[i].internode_length > 0.0) || !(params[i].height_max > 0.0) || !(params[i].crown_radius_max > 0.0))
      throw InputError(where, "growth parameters of species '" + params[i].species + "' are not set");
  }
}

bool valid_footprint(const geo::Polygon& poly) {
  if (poly.outer.size() < 3) return false;
  for (const geo::Vec2& v : poly.outer)
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) return false;
  return geo::area(poly) > 1e-9;
}

}  // namespace

bool CrownEnvelope::contains(Vec3 rel, double t) const {
  const double r2 = rel.x * rel.x + rel.y * rel.y;
  const double depth = height - base;
  if (depth <= 0.0 || radius <= 0.0) return false;
  switch (shape) {
    case EnvelopeShape::ellipsoid: {
      const double c = 0.5 * depth, zc = base + c, rr = radius + t, cc = c + t;
      return r2 / (rr * rr) + (rel.z - zc) * (rel.z - zc) / (cc * cc) <= 1.0;
    }
    case EnvelopeShape::half_ellipsoid: {
      if (rel.z < base - t) return false;
      const double rr = radius + t, cc = depth + t, dz = std::max(0.0, rel.z - base);
      return r2 / (rr * rr) + dz * dz / (cc * cc) <= 1.0;
    }
    case EnvelopeShape::cone:
      if (rel.z < base - t || rel.z > height + t) return false;
      return std::sqrt(r2) <= radius * std::clamp((height - rel.z) / depth, 0.0, 1.0) + t;
  }
  return false;
}

double CrownEnvelope::volume() const {
  const double depth = std::max(0.0, height - base), a = kPi * radius * radius * depth;
  switch (shape) {
    case EnvelopeShape::ellipsoid:
      return a * 2.0 / 3.0;  // 4/3 pi R^2 (depth/2)
    case EnvelopeShape::half_ellipsoid:
      return a * 2.0 / 3.0;
    case EnvelopeShape::cone:
      return a / 3.0;
  }
  return 0.0;
}

CrownEnvelope crown_envelope(const GrowthParams& g, double age, double scale) {
  CrownEnvelope e;
  e.shape = g.envelope;
  e.height = g.height_at(age) * scale;
  e.base = e.height * g.crown_base;
  e.radius = g.crown_radius_at(age) * scale;
  return e;
}

GrowthWork estimate_growth(const std::vector<GrowthPlant>& plants, const std::vector<GrowthParams>& per_plant_params,
                           const GrowthOptions& o) {
  GrowthWork w;
  if (plants.empty() || plants.size() != per_plant_params.size() || !(o.voxel > 0.0)) return w;
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300, zmax = 0.0;
  const double cap = static_cast<double>(o.max_markers);
  for (std::size_t i = 0; i < plants.size(); ++i) {
    const GrowthParams& g = per_plant_params[i];
    const GrowthPlant& p = plants[i];
    const CrownEnvelope env = crown_envelope(g, p.age);
    double markers = std::min(cap, g.marker_density * env.volume());
    if (p.pruning < 1.0) markers += std::min(cap, g.marker_density * crown_envelope(g, p.age, p.pruning).volume());
    if (!(markers >= 0.0)) markers = 2.0 * cap;
    const double cycles = std::clamp(std::round(p.age * g.cycles_per_year), 1.0, static_cast<double>(o.max_cycles)) +
                          (p.pruning < 1.0 ? o.regrowth_cycles : 0);
    w.markers += markers;
    w.marker_cycles += markers * std::max(cycles, kMinWorkCycles);
    w.cycles = std::max(w.cycles, cycles);
    const double reach = env.radius + 2.0 * g.internode_length;
    xmin = std::min(xmin, p.position.x - reach), xmax = std::max(xmax, p.position.x + reach);
    ymin = std::min(ymin, p.position.y - reach), ymax = std::max(ymax, p.position.y + reach);
    zmax = std::max(zmax, env.height + 4.0 * g.internode_length);
  }
  // The light grid of grow_lot: the plants' reach and a shadow margin.
  const double margin = (o.obstacle_shadow_depth + 2) * o.voxel;
  w.voxels = (std::floor((xmax + margin) / o.voxel) - std::floor((xmin - margin) / o.voxel) + 1.0) *
             (std::floor((ymax + margin) / o.voxel) - std::floor((ymin - margin) / o.voxel) + 1.0) *
             (std::ceil((zmax + o.voxel) / o.voxel) + 1.0);
  if (!(w.voxels >= 0.0)) w.voxels = std::numeric_limits<double>::infinity();
  return w;
}

std::string growth_work_problem(const GrowthWork& w, const GrowthOptions& o) {
  char buf[320];
  if (w.voxels > o.max_voxels) {
    std::snprintf(buf, sizeof buf,
                  "the plants spread too far for one light grid: %.3g voxels of %g m, more than the limit of %.3g",
                  w.voxels, o.voxel, o.max_voxels);
    return buf;
  }
  if (w.marker_cycles > o.max_marker_cycles) {
    std::snprintf(buf, sizeof buf,
                  "growth would take about %.3g marker cycles (%.3g attraction markers over up to %.0f cycles), more "
                  "than the limit of %.3g (--max-growth-work); are many plants piled on one spot?",
                  w.marker_cycles, w.markers, w.cycles, o.max_marker_cycles);
    return buf;
  }
  return {};
}

std::vector<Skeleton> grow_lot(const std::vector<GrowthPlant>& plants, const std::vector<GrowthObstacle>& obstacles,
                               const std::vector<GrowthParams>& per_plant_params, const GrowthOptions& o) {
  validate(plants, per_plant_params, o);
  if (const std::string problem = growth_work_problem(estimate_growth(plants, per_plant_params, o), o);
      !problem.empty())
    throw InputError("grow_lot", problem);
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (!std::isfinite(obstacles[i].height) || obstacles[i].height < 0.0)
      throw InputError("obstacle " + std::to_string(i), "height must be a finite number of metres >= 0");
  if (plants.empty()) return {};

  // Plants, their envelopes and their timelines: all end together; a plant of
  // fewer cycles starts later, a pruned one is cut regrowth_cycles before the end.
  std::vector<PlantState> ps(plants.size());
  int total_cycles = 0;
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300, zmax = 0.0, max_perceive = 0.0;
  for (std::size_t i = 0; i < plants.size(); ++i) {
    PlantState& s = ps[i];
    s.plant = &plants[i];
    s.params = &per_plant_params[i];
    const GrowthParams& g = *s.params;
    s.base = {plants[i].position.x, plants[i].position.y, 0.0};
    s.env = crown_envelope(g, plants[i].age);
    s.cut_env = crown_envelope(g, plants[i].age, plants[i].pruning);
    s.cycles = std::clamp(static_cast<int>(std::lround(plants[i].age * g.cycles_per_year)), 1, o.max_cycles);
    s.rng = Rng(derive_seed(plants[i].seed, "growth"));
    s.step = g.internode_length;
    s.r_perceive = g.perception_radius * g.internode_length;
    s.r_occupy = g.occupancy_radius * g.internode_length;
    s.cos_perceive = std::cos(g.perception_angle * kDeg);
    const int regrow = plants[i].pruning < 1.0 ? o.regrowth_cycles : 0;
    total_cycles = std::max(total_cycles, s.cycles + regrow);
    const double reach = s.env.radius + 2.0 * s.step;
    xmin = std::min(xmin, s.base.x - reach), xmax = std::max(xmax, s.base.x + reach);
    ymin = std::min(ymin, s.base.y - reach), ymax = std::max(ymax, s.base.y + reach);
    zmax = std::max(zmax, s.env.height + 4.0 * s.step);
    max_perceive = std::max(max_perceive, s.r_perceive);
  }
  for (PlantState& s : ps) {
    const int regrow = s.plant->pruning < 1.0 ? o.regrowth_cycles : 0;
    s.start = total_cycles - s.cycles - regrow;
    s.cut = regrow > 0 ? s.start + s.cycles : -1;
  }

  LightGrid grid;
  const double margin = (o.obstacle_shadow_depth + 2) * o.voxel;
  grid.init(o.voxel, xmin - margin, ymin - margin, xmax + margin, ymax + margin, zmax + o.voxel);
  for (const GrowthObstacle& ob : obstacles)
    if (valid_footprint(ob.footprint) && ob.height > 0.0) grid.rasterize(ob);
  grid.shade_obstacles(o.obstacle_shadow, o.obstacle_shadow_depth);

  // One marker set for the lot, each plant's markers drawn from its own seed.
  std::vector<Vec3> markers;
  for (PlantState& s : ps) {
    Rng r(derive_seed(s.plant->seed, "markers"));
    sample_markers(s.env, s.base, s.params->marker_density, o.max_markers, r, grid, markers);
  }
  std::vector<std::uint8_t> alive(markers.size(), 1);

  // Initial plants: a bare trunk up to the crown base, then a terminal bud;
  // shrubs start with `stems` buds at the base.
  for (PlantState& s : ps) {
    const GrowthParams& g = *s.params;
    Node root;
    root.pos = s.base;
    root.dir = kUp;
    root.bud_dir[0] = kUp;
    s.nodes.push_back(root);
    const int trunk = static_cast<int>(std::floor(s.env.base / s.step));
    for (int k = 0; k < trunk; ++k) {
      Node n;
      n.pos = s.base + kUp * (s.step * (k + 1));
      n.dir = kUp;
      n.parent = k;
      n.bud_dir[0] = kUp;
      s.nodes.push_back(n);
      ++s.created;
    }
    Node& top = s.nodes.back();
    top.buds = 1;
    top.phi = s.rng.uniform(0.0, 2.0 * kPi);
    if (g.stems > 1) set_lateral_buds(top, g, s.rng, std::min(g.stems - 1, kSlots - 1), 30.0 * kDeg);
  }

  std::vector<std::uint32_t> marker_ids;
  // Per marker: the closest perceiving bud so far, as one key (squared
  // distance as float bits << 32 | bud number) so that the lowest key wins:
  // the lower distance, then the lower (plant, node, slot). Reset by the
  // winner after each cycle's tally, so no pass over all markers is needed.
  // Atomic: nodes compete in parallel; a minimum does not depend on order.
  constexpr std::uint64_t kNone = ~std::uint64_t{0};
  std::vector<std::atomic<std::uint64_t>> best;
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> contested;  // markers bid for this cycle
  struct Chunk {
    std::size_t plant, first, last;  // nodes [first, last) of one plant
  };
  std::vector<Chunk> chunks;
  std::vector<std::uint32_t> flat;              // the contested markers of all threads
  std::vector<std::uint64_t> slot0(ps.size());  // per plant: number of its first bud slot
  PointGrid marker_grid;

  std::atomic<std::size_t> taken{0};  // markers taken since the grid was last compacted
  auto rebuild_marker_grid = [&]() {
    taken = 0;
    marker_ids.clear();
    for (std::size_t m = 0; m < markers.size(); ++m)
      if (alive[m]) marker_ids.push_back(static_cast<std::uint32_t>(m));
    marker_grid.build(markers, marker_ids, kMarkerCell * max_perceive);
    // Dead markers are dropped and the rest numbered in grid order: a bud's
    // markers then lie close together in the per-marker arrays. Results do
    // not depend on the numbering (marker directions are summed exactly).
    marker_grid.renumber(markers);
    alive.assign(markers.size(), 1);
    best = std::vector<std::atomic<std::uint64_t>>(markers.size());
    for (auto& b : best) b.store(kNone, std::memory_order_relaxed);
  };
  auto occupy = [&](Vec3 p, double r) {
    const double r2 = r * r;
    marker_grid.near(p, r, [&](std::uint32_t m, Vec3 q) {
      const Vec3 d = q - p;
      if (dot(d, d) < r2 && std::atomic_ref<std::uint8_t>(alive[m]).exchange(0, std::memory_order_relaxed))
        taken.fetch_add(1, std::memory_order_relaxed);
    });
  };

  for (int cycle = 0; cycle < total_cycles; ++cycle) {
    // Pruning cuts: remove what lies outside the scaled envelope (the trunk
    // below the crown is kept), give cut ends a bud and fresh markers inside.
    bool markers_added = false;
    for (PlantState& s : ps) {
      if (cycle != s.cut) continue;
      std::vector<std::uint8_t> lost(s.nodes.size(), 0);
      auto outside = [&](std::size_t i) {
        const Vec3 rel = s.nodes[i].pos - s.base;
        const bool trunk = rel.z <= s.cut_env.base + 1e-9 && rel.x * rel.x + rel.y * rel.y <= s.step * s.step;
        return !trunk && !s.cut_env.contains(rel);
      };
      for (std::size_t i = 1; i < s.nodes.size(); ++i)
        if (outside(i)) lost[static_cast<std::size_t>(s.nodes[i].parent)] = 1;
      for (std::size_t i = 0; i < s.nodes.size(); ++i)
        if (lost[i] && !outside(i)) {
          s.nodes[i].buds |= 1;
          s.nodes[i].bud_dir[0] = s.nodes[i].dir;
        }
      remove_nodes(s.nodes, outside);
      s.pruned = true;
      Rng r(derive_seed(s.plant->seed, "regrowth"));
      sample_markers(s.cut_env, s.base, s.params->marker_density, o.max_markers, r, grid, markers);
      alive.resize(markers.size(), 1);
      markers_added = true;
    }
    if (markers_added || cycle == 0) {
      rebuild_marker_grid();
      if (markers_added) {
        for (PlantState& s : ps)
          if (cycle == s.cut)
            for (const Node& n : s.nodes) occupy(n.pos, s.r_occupy);
        rebuild_marker_grid();
        // New markers and new buds: every cached perception is stale.
        for (PlantState& s : ps)
          for (Node& n : s.nodes) n.scanned = false;
      }
    }

    // Light: buds cast shadow, grouped by their propagation parameters.
    grid.clear_dynamic();
    {
      std::vector<std::pair<double, int>> groups;
      for (const PlantState& s : ps)
        if (cycle >= s.start) groups.emplace_back(s.params->shadow_b, s.params->shadow_depth);
      std::sort(groups.begin(), groups.end());
      groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
      std::vector<std::pair<std::size_t, float>> sources;
      for (const auto& [b, depth] : groups) {
        sources.clear();
        for (const PlantState& s : ps) {
          if (cycle < s.start || s.params->shadow_b != b || s.params->shadow_depth != depth) continue;
          for (const Node& n : s.nodes) {
            if (!n.buds) continue;
            int i, j, k;
            if (grid.voxel(n.pos, i, j, k))
              sources.emplace_back(grid.index(i, j, k), static_cast<float>(s.params->shadow_a * std::popcount(n.buds)));
          }
        }
        grid.propagate(sources, b, depth);
      }
    }

    // Shedding of badly lit lateral branches (Palubicki 4.3). Plants are
    // independent here (the light field is only read): in parallel.
    tbb::parallel_for(std::size_t{0}, ps.size(), [&](std::size_t pi) {
      PlantState& s = ps[pi];
      if (cycle < s.start) return;
      const std::size_t n = s.nodes.size();
      std::vector<double> sum(n);
      std::vector<int> cnt(n, 1);
      for (std::size_t i = 0; i < n; ++i) sum[i] = grid.light(s.nodes[i].pos);
      for (std::size_t i = n; i-- > 1;) {
        const std::size_t p = static_cast<std::size_t>(s.nodes[i].parent);
        sum[p] += sum[i];
        cnt[p] += cnt[i];
      }
      const double thr = s.params->shed_threshold;
      remove_nodes(s.nodes, [&](std::size_t i) {
        const Node& nd = s.nodes[i];
        return !nd.main && cycle - nd.born >= 3 && sum[i] / cnt[i] < thr;
      });
      s.light.resize(s.nodes.size());
      for (std::size_t i = 0; i < s.nodes.size(); ++i) s.light[i] = grid.light(s.nodes[i].pos);
    });

    // Space colonisation: every marker goes to the closest bud that perceives
    // it (within its radius and cone); ties go to the lower (plant, slot).
    // Each node keeps the markers its buds perceive (Node::seen).
    {
      std::uint64_t slots = 0;
      for (std::size_t pi = 0; pi < ps.size(); ++pi) {
        slot0[pi] = slots;
        if (cycle >= ps[pi].start) slots += ps[pi].nodes.size() * kSlots;
      }
      if (slots > 0xffffffffu) throw std::length_error("grow_lot: too many buds in one lot");
    }
    // Lists of nodes are independent: made, filtered and competed for in
    // parallel (one pass per list; the winner per marker is a minimum), in
    // chunks of up to 64 nodes over all the lot's plants at once.
    chunks.clear();
    for (std::size_t pi = 0; pi < ps.size(); ++pi)
      if (cycle >= ps[pi].start)
        for (std::size_t b = 0; b < ps[pi].nodes.size(); b += 64)
          chunks.push_back({pi, b, std::min(b + 64, ps[pi].nodes.size())});
    tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t c) {
      const auto [pi, first, last] = chunks[c];
      PlantState& s = ps[pi];
      const double r2 = s.r_perceive * s.r_perceive;
      auto scan = [&](Node& nd) {
        if (!nd.buds) {
          if (!nd.seen.empty()) std::vector<Seen>().swap(nd.seen);  // buds do not come back (but at a cut)
          nd.scanned = true;
          return;
        }
        if (!nd.scanned) {
          nd.scanned = true;
          nd.seen.clear();
          marker_grid.near(nd.pos, s.r_perceive, [&](std::uint32_t m, Vec3 q) {
            if (!alive[m]) return;  // taken, not yet compacted away
            const Vec3 d = q - nd.pos;
            const double d2 = dot(d, d);
            if (d2 >= r2) return;
            const double limit = s.cos_perceive * std::sqrt(d2);
            std::uint8_t mask = 0;
            for (int slot = 0; slot < kSlots; ++slot)
              if ((nd.buds >> slot & 1) && dot(d, nd.bud_dir[static_cast<std::size_t>(slot)]) >= limit)
                mask |= static_cast<std::uint8_t>(1u << slot);
            if (mask) nd.seen.push_back({m, static_cast<float>(d2), mask});
          });
        }
      };
      for (std::size_t i = first; i != last; ++i) {
        Node& nd = s.nodes[i];
        const bool fresh = !nd.scanned;
        scan(nd);
        const std::uint64_t id0 = slot0[pi] + i * kSlots;
        std::size_t kept = 0;
        for (std::size_t j = 0; j < nd.seen.size(); ++j) {
          const Seen e = nd.seen[j];
          // An old list drops the markers taken since, and those that only
          // dead buds perceived.
          if (!fresh && (!alive[e.marker] || !(e.slots & nd.buds))) continue;
          nd.seen[kept++] = e;
          // The lowest live slot that perceives it stands for the node.
          const std::uint64_t key = (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(e.d2)) << 32) + id0 +
                                    static_cast<std::uint64_t>(std::countr_zero<unsigned>(e.slots & nd.buds));
          std::atomic<std::uint64_t>& b = best[e.marker];
          std::uint64_t cur = b.load(std::memory_order_relaxed);
          while (key < cur)
            if (b.compare_exchange_weak(cur, key, std::memory_order_relaxed)) {
              if (cur == kNone) contested.local().push_back(e.marker);  // first bid this cycle
              break;
            }
        }
        nd.seen.resize(kept);
      }
    });
    for (PlantState& s : ps) {
      if (cycle < s.start) continue;
      s.count.assign(s.nodes.size() * kSlots, 0);
      s.dir_sum.assign(s.nodes.size() * kSlots, {0, 0, 0});
    }
    // Tally per bud: one pass over the markers some bud bid for this cycle
    // (each listed once, by the thread that made the first bid), fewer than
    // the list entries (a marker is in the list of every bud that perceives
    // it). The key's low bits are the winning bud's number: plant by slot0,
    // then node and slot. Each entry is reset for the next cycle. Counts and
    // sums are of integers, added atomically in parallel: their order does
    // not matter.
    flat.clear();
    for (std::vector<std::uint32_t>& list : contested) flat.insert(flat.end(), list.begin(), list.end()), list.clear();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, flat.size(), 1024), [&](const auto& range) {
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        const std::uint32_t m = flat[k];
        const std::uint64_t bud = best[m].load(std::memory_order_relaxed) & 0xffffffffu;
        best[m].store(kNone, std::memory_order_relaxed);
        const std::size_t pi =
            static_cast<std::size_t>(std::upper_bound(slot0.begin(), slot0.end(), bud) - slot0.begin()) - 1;
        PlantState& s = ps[pi];
        const std::size_t slot = static_cast<std::size_t>(bud - slot0[pi]);
        std::atomic_ref<int>(s.count[slot]).fetch_add(1, std::memory_order_relaxed);
        const Vec3 u = normalized(markers[m] - s.nodes[slot / kSlots].pos);
        std::array<std::int64_t, 3>& sum = s.dir_sum[slot];
        std::atomic_ref<std::int64_t>(sum[0]).fetch_add(std::llround(u.x * kDirScale), std::memory_order_relaxed);
        std::atomic_ref<std::int64_t>(sum[1]).fetch_add(std::llround(u.y * kDirScale), std::memory_order_relaxed);
        std::atomic_ref<std::int64_t>(sum[2]).fetch_add(std::llround(u.z * kDirScale), std::memory_order_relaxed);
      }
    });

    // Resource: Q = light where a bud has space, gathered basipetally and
    // distributed acropetally by Borchert-Honda (Palubicki eq. 3-4).
    // Each plant reads only its own state and the fixed obstacles (the
    // light field and the markers are not changed here): in parallel.
    tbb::parallel_for(std::size_t{0}, ps.size(), [&](std::size_t pi) {
      PlantState& s = ps[pi];
      s.grown.clear();
      if (cycle < s.start) return;
      const GrowthParams& g = *s.params;
      const std::size_t n = s.nodes.size();
      std::vector<double> qm(n, 0.0), ql(n, 0.0), qsub(n), v(n, 0.0), unit_m(n, 0.0), unit_l(n, 0.0);
      auto bud_q = [&](std::size_t slot) { return s.count[slot] > 0 ? s.light[slot / kSlots] : 0.0; };
      for (std::size_t i = 0; i < n; ++i)
        for (int slot = 0; slot < kSlots; ++slot)
          if (s.nodes[i].buds >> slot & 1) (slot == 0 ? qm[i] : ql[i]) += bud_q(i * kSlots + slot);
      for (std::size_t i = n; i-- > 0;) {
        qsub[i] = qm[i] + ql[i];
        if (i == 0) break;
        const std::size_t p = static_cast<std::size_t>(s.nodes[i].parent);
        (s.nodes[i].main ? qm[p] : ql[p]) += qsub[i];
      }
      const double lambda = g.apical_lambda;
      v[0] = g.bh_alpha * qsub[0];
      for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) {
          const std::size_t p = static_cast<std::size_t>(s.nodes[i].parent);
          v[i] = (s.nodes[i].main ? unit_m[p] : unit_l[p]) * qsub[i];
        }
        const double denom = lambda * qm[i] + (1.0 - lambda) * ql[i];
        if (denom > 0.0) unit_m[i] = v[i] * lambda / denom, unit_l[i] = v[i] * (1.0 - lambda) / denom;
      }

      // Bud fate: floor(v) new internodes along the blended direction.
      const std::size_t before = n;
      for (std::size_t i = 0; i < before; ++i) {
        for (int slot = 0; slot < kSlots; ++slot) {
          if (!(s.nodes[i].buds >> slot & 1)) continue;
          const std::size_t sid = i * kSlots + slot;
          const double vb = (slot == 0 ? unit_m[i] : unit_l[i]) * bud_q(sid);
          const int shoot = std::min(static_cast<int>(std::floor(vb)), g.max_shoot_internodes);
          if (shoot < 1) continue;
          const auto& ds = s.dir_sum[sid];
          const Vec3 marker_dir =
              normalized(Vec3{static_cast<double>(ds[0]), static_cast<double>(ds[1]), static_cast<double>(ds[2])});
          const Vec3 photo = grid.gradient(s.nodes[i].pos);
          Vec3 d = s.nodes[i].bud_dir[static_cast<std::size_t>(slot)];
          std::size_t cur = i;
          int made = 0;
          for (int k = 0; k < shoot && s.nodes.size() < o.max_internodes; ++k) {
            const bool first_lateral = slot > 0 && k == 0;
            const int order = s.nodes[cur].order + (first_lateral ? 1 : 0);
            const double tropism = order == 0 ? 0.5 + std::max(0.0, g.gravitropism) : g.gravitropism;
            d = normalized(d * g.default_weight + marker_dir * g.marker_weight + photo * g.phototropism +
                           kUp * tropism);
            const Vec3 p = s.nodes[cur].pos + d * s.step;
            if (p.z < 0.02 || grid.solid(p) || (s.pruned && !s.cut_env.contains(p - s.base))) break;
            Node nd;
            nd.pos = p;
            nd.dir = d;
            nd.parent = static_cast<std::int32_t>(cur);
            nd.born = cycle;
            nd.order = static_cast<std::uint8_t>(std::min(order, 255));
            nd.main = !first_lateral;
            nd.phi = first_lateral ? s.rng.uniform(0.0, 2.0 * kPi) : s.nodes[cur].phi + g.divergence_angle * kDeg;
            set_lateral_buds(nd, g, s.rng, g.buds_per_node, g.branch_angle * kDeg);
            s.nodes.push_back(std::move(nd));
            s.grown.push_back(p);
            cur = s.nodes.size() - 1;
            ++made;
            ++s.created;
          }
          s.nodes[i].buds &= static_cast<std::uint8_t>(~(1u << slot));  // grown, or blocked: gone
          if (made > 0) {
            s.nodes[cur].buds |= 1;
            s.nodes[cur].bud_dir[0] = d;
          }
        }
      }
    });
    // New internodes take the markers in their occupancy zones (each write
    // sets alive to 0, so their order does not matter).
    tbb::parallel_for(std::size_t{0}, ps.size(), [&](std::size_t pi) {
      for (const Vec3& p : ps[pi].grown) occupy(p, ps[pi].r_occupy);
    });
    // Taken markers leave the grid once they are an eighth of it (scans skip
    // them until then, so when this happens does not change the result).
    if (8 * taken.load() > marker_grid.size()) {
      marker_grid.compact([&](std::uint32_t m) { return alive[m] != 0; });
      taken = 0;
    }
  }

  // Skeletons with pipe-model radii (r^e = sum of the children's r^e).
  std::vector<Skeleton> out(ps.size());
  for (std::size_t pi = 0; pi < ps.size(); ++pi) {
    const PlantState& s = ps[pi];
    const GrowthParams& g = *s.params;
    Skeleton& sk = out[pi];
    sk.plant_id = s.plant->id;
    sk.species = s.plant->species;
    sk.base = s.base;
    const std::size_t n = s.nodes.size();
    sk.position.resize(n);
    sk.parent.resize(n);
    sk.leaf.assign(n, 1);
    std::vector<double> sum(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      sk.position[i] = s.nodes[i].pos;
      sk.parent[i] = s.nodes[i].parent;
      if (i > 0) sk.leaf[static_cast<std::size_t>(s.nodes[i].parent)] = 0;
    }
    sk.radius.assign(n, 0.0);
    const double e = g.pipe_exponent;
    for (std::size_t i = n; i-- > 0;) {
      sk.radius[i] = sk.leaf[i] ? g.tip_radius : std::pow(sum[i], 1.0 / e);
      if (i > 0) sum[static_cast<std::size_t>(s.nodes[i].parent)] += std::pow(sk.radius[i], e);
    }
    sk.cycles = s.cycles + (s.cut >= 0 ? o.regrowth_cycles : 0);
    sk.internodes_created = s.created;
  }
  return out;
}

Skeleton grow_plant(const GrowthPlant& plant, const GrowthParams& params, const GrowthOptions& options) {
  return grow_lot({plant}, {}, {params}, options).front();
}

}  // namespace gf::growth
