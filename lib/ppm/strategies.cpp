#include "ppm/strategies.h"

#include <cmath>
#include <optional>

#include "ppm/free_space.h"
#include "ppm/poisson_disk.h"

namespace gf::ppm {

using geo::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A uniformly drawn free point, or nothing after `tries` misses.
std::optional<Vec2> random_free_point(const FreeSpace& space, Rng& rng, int tries) {
  std::vector<std::uint32_t> cells;
  for (int j = 0; j < space.rows(); ++j)
    for (int i = 0; i < space.columns(); ++i)
      if (space.cell_may_be_free(i, j)) cells.push_back(static_cast<std::uint32_t>(j) * space.columns() + i);
  if (cells.empty()) return std::nullopt;
  // Cells are all the same size, so a uniform cell then a uniform point in
  // it, kept only when free, is uniform over the free space.
  for (int t = 0; t < tries; ++t) {
    const std::uint32_t c = cells[rng.below(cells.size())];
    const Vec2 o = space.cell_origin(static_cast<int>(c % space.columns()), static_cast<int>(c / space.columns()));
    const Vec2 p{o.x + space.cell_size() * rng.uniform(), o.y + space.cell_size() * rng.uniform()};
    if (space.is_free(p)) return p;
  }
  return std::nullopt;
}

double cell_hint(const Params& params) { return std::max(0.5, params[Param::mu]); }

void place_random(const LayerInput& in, PlantIndex& index, Rng& rng, ActiveArea area) {
  const FreeSpace space(in.lot.shape, in.buildings, in.envelope, std::move(area), cell_hint(in.params),
                        in.lot.keep_off);
  poisson_disk_variable_radii(space, index, RadiusDistribution::of(in.params[Param::mu], in.params[Param::sigma]),
                              in.layer, rng);
}

void place_cluster(const LayerInput& in, PlantIndex& index, Rng& rng) {
  const int max_clusters = static_cast<int>(std::lround(in.params[Param::pi]));
  if (max_clusters <= 0) return;
  const int clusters = 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(max_clusters)));
  const FreeSpace whole(in.lot.shape, in.buildings, in.envelope, ActiveArea{}, cell_hint(in.params), in.lot.keep_off);
  ActiveArea area;
  area.kind = ActiveArea::Kind::circles;
  for (int c = 0; c < clusters; ++c)
    if (const auto p = random_free_point(whole, rng, 200)) area.circles.push_back({*p, in.params[Param::kappa]});
  if (area.circles.empty()) return;
  place_random(in, index, rng, std::move(area));
}

void place_single(const LayerInput& in, PlantIndex& index, Rng& rng) {
  const FreeSpace space(in.lot.shape, in.buildings, in.envelope, ActiveArea{}, cell_hint(in.params), in.lot.keep_off);
  const RadiusDistribution radius = RadiusDistribution::of(in.params[Param::mu], in.params[Param::sigma]);
  for (int t = 0; t < 64; ++t) {
    const auto p = random_free_point(space, rng, 200);
    if (!p) return;
    const double r = radius.draw(rng);
    if (!index.conflicts(*p, r)) {
      index.insert({*p, r, in.layer});
      return;
    }
  }
}

void place_regular(const LayerInput& in, PlantIndex& index, Rng& rng) {
  const FreeSpace space(in.lot.shape, in.buildings, in.envelope, ActiveArea{}, cell_hint(in.params), in.lot.keep_off);
  const RadiusDistribution radius = RadiusDistribution::of(in.params[Param::mu], in.params[Param::sigma]);
  const double omega = in.params[Param::omega], psi = in.params[Param::psi];
  const double eta = in.params[Param::eta] * kPi / 180.0;
  const Vec2 u{std::cos(eta), std::sin(eta)}, v{-std::sin(eta), std::cos(eta)};
  // The lattice is aligned with the lot's bounding box in the turned frame.
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  const Vec2 ref = in.lot.box.min;
  geo::for_each_edge(in.lot.shape, [&](Vec2 a, Vec2) {
    const Vec2 d = a - ref;
    u0 = std::min(u0, geo::dot(d, u));
    u1 = std::max(u1, geo::dot(d, u));
    v0 = std::min(v0, geo::dot(d, v));
    v1 = std::max(v1, geo::dot(d, v));
  });
  const long nu = static_cast<long>(std::ceil((u1 - u0) / omega)), nv = static_cast<long>(std::ceil((v1 - v0) / omega));
  if (nu * nv > 50'000'000L) return;
  for (long j = 0; j < nv; ++j)
    for (long i = 0; i < nu; ++i) {
      // Jitter and radius are drawn for every cell, so that a plant's
      // position does not depend on whether its neighbours were free.
      const double ju = psi * omega * (rng.uniform() - 0.5), jv = psi * omega * (rng.uniform() - 0.5);
      const double r = radius.draw(rng);
      const double cu = u0 + (static_cast<double>(i) + 0.5) * omega + ju;
      const double cv = v0 + (static_cast<double>(j) + 0.5) * omega + jv;
      const Vec2 p = ref + u * cu + v * cv;
      if (space.is_free(p) && !index.conflicts(p, r)) index.insert({p, r, in.layer});
    }
}

void place_equidistant(const LayerInput& in, PlantIndex& index, Rng& rng) {
  if (!in.medial_axis) return;
  const FreeSpace space(in.lot.shape, in.buildings, in.envelope, ActiveArea{}, cell_hint(in.params), in.lot.keep_off);
  const RadiusDistribution radius = RadiusDistribution::of(in.params[Param::mu], in.params[Param::sigma]);
  // After a plant the walk jumps delta; after a refusal (spacing rule,
  // building envelope) it creeps on in small steps until a plant fits.
  const double creep = 0.25;
  const double jump = std::max(in.params[Param::delta], creep);
  for (const geo::MedialBranch& branch : *in.medial_axis) {
    double r = radius.draw(rng);
    if (branch.points.size() == 1) {
      if (space.is_free(branch.points[0]) && !index.conflicts(branch.points[0], r))
        index.insert({branch.points[0], r, in.layer});
      continue;
    }
    double s = 0.0;  // arc length of the next candidate
    double walked = 0.0;
    for (std::size_t k = 0; k + 1 < branch.points.size(); ++k) {
      const Vec2 a = branch.points[k], b = branch.points[k + 1];
      const double len = geo::distance(a, b);
      while (s <= walked + len) {
        const double t = len > 0.0 ? (s - walked) / len : 0.0;
        const Vec2 p = a + (b - a) * t;
        if (space.is_free(p) && !index.conflicts(p, r)) {
          index.insert({p, r, in.layer});
          r = radius.draw(rng);
          s += jump;
        } else {
          s += creep;
        }
      }
      walked += len;
    }
  }
}

}  // namespace

std::vector<geo::MedialBranch> lot_medial_axis(const Lot& lot) {
  std::vector<geo::MedialBranch> all;
  for (const geo::Polygon& part : lot.shape) {
    std::vector<geo::MedialBranch> b = geo::medial_axis(part);
    all.insert(all.end(), std::make_move_iterator(b.begin()), std::make_move_iterator(b.end()));
  }
  return all;
}

std::size_t place_layer(const LayerInput& in, PlantIndex& index, Rng& rng) {
  const std::size_t before = index.plants().size();
  switch (in.strategy) {
    case Strategy::random:
      place_random(in, index, rng, ActiveArea{});
      break;
    case Strategy::boundary: {
      if (in.params[Param::beta] <= 0.0) break;
      ActiveArea band;
      band.kind = ActiveArea::Kind::band;
      band.band_width = in.params[Param::beta];
      place_random(in, index, rng, std::move(band));
      break;
    }
    case Strategy::cluster:
      place_cluster(in, index, rng);
      break;
    case Strategy::equidistant:
      place_equidistant(in, index, rng);
      break;
    case Strategy::single:
      place_single(in, index, rng);
      break;
    case Strategy::regular:
      place_regular(in, index, rng);
      break;
  }
  // tau: every new sample stays active with probability tau (thesis 5.4.3).
  const double tau = in.params[Param::tau];
  if (tau < 1.0 && index.plants().size() > before) {
    std::vector<PlacedPlant> kept(index.plants().begin(), index.plants().begin() + static_cast<std::ptrdiff_t>(before));
    for (std::size_t k = before; k < index.plants().size(); ++k)
      if (rng.chance(tau)) kept.push_back(index.plants()[k]);
    index.assign(std::move(kept));
  }
  return index.plants().size() - before;
}

}  // namespace gf::ppm
