// ppm-place benchmark (run by scripts/bench; not a test).
//   1. One Central-Park-sized lot (4.1 km x 0.83 km = 3.4 km2) with 150
//      holes, random strategy tuned to about 54k plants, on one thread,
//      with the sampler's quality: minimum distance over the spacing rule,
//      spacing against hexagonal packing of the same density, and the share
//      of the free area where one more plant would still fit.
//   2. A synthetic city of 10,000 lots with a building each, zone presets,
//      on 2 threads: plants per second.
// An argument "park" or "city" runs one of them.
#include <tbb/global_control.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/output.h"
#include "core/paths.h"
#include "core/rng.h"
#include "io/geojson.h"
#include "ppm/free_space.h"
#include "ppm/place.h"
#include "ppm/plant_index.h"
#include "ppm/plant_output.h"

using namespace gf;
using namespace gf::ppm;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

geo::Ring rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

geo::Ring blob(geo::Vec2 c, double r, int n, Rng& rng) {
  geo::Ring ring;
  for (int k = 0; k < n; ++k) {
    const double a = 6.283185307179586 * k / n;
    const double rr = r * (0.75 + 0.25 * rng.uniform());
    ring.push_back({c.x + rr * std::cos(a), c.y + rr * std::sin(a)});
  }
  return ring;
}

struct Timing {
  double seconds = 0;
  std::size_t plants = 0;
};

Timing run(const Site& site, const std::vector<LotPlan>& plans, const SpeciesCatalogue& cat,
           std::vector<std::vector<Plant>>* out, int repeats) {
  Progress progress;
  Timing best{1e30, 0};
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    auto plants = place_plants(site, plans, cat, PlacementOptions{}, progress);
    const double s = seconds_since(t0);
    std::size_t n = 0;
    for (const auto& p : plants) n += p.size();
    if (s < best.seconds) best = {s, n};
    if (out) *out = std::move(plants);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string only = argc > 1 ? argv[1] : "";
  const Presets presets = make_presets(nlohmann::json::parse(read_file(config_file("zones.json"))), nullptr, "", {});
  const SpeciesCatalogue cat = load_species(config_file("species.json"));

  // 1. Central Park.
  if (only.empty() || only == "park") {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    Site site;
    Lot lot;
    lot.id = "central-park";
    lot.zone = "other";
    lot.shape = {geo::Polygon{rect(0, 0, 4100, 830), {}}};
    Rng rng(42);
    for (int k = 0; k < 150; ++k) {
      const geo::Vec2 c{60 + (k % 30) * 133.0 + 30 * rng.uniform(), 80 + (k / 30) * 160.0 + 30 * rng.uniform()};
      lot.shape[0].holes.push_back(blob(c, 12 + 20 * rng.uniform(), 24, rng));
    }
    lot.layers = std::vector<Layer>{Layer{Strategy::random, {}}};
    lot.patch[Param::mu] = 3.4;
    lot.patch[Param::sigma] = 0.3;
    lot.patch[Param::tau] = 1.0;
    lot.patch[Param::xi] = 0.0;
    lot.area = geo::area(lot.shape);
    lot.box = geo::bounds(lot.shape);
    lot.centre = geo::centroid(lot.shape);
    site.lots.push_back(lot);
    const auto plans = plan_lots(site, presets, cat, PlacementOptions{});
    std::vector<std::vector<Plant>> plants;
    const Timing t = run(site, plans, cat, &plants, 3);
    const auto& ps = plants[0];

    // Quality: spacing rule margin, hexagonal comparison, maximality.
    PlantIndex index(lot.box.inflated(10), 3.4);
    for (const Plant& p : ps) index.insert({p.position, p.radius, 0});
    double worst = 1e30, mean_nn = 0;
    for (const Plant& p : ps) {
      double nn = 1e30, ratio = 1e30;
      for (const Plant& q : ps) {
        if (&p == &q || std::abs(q.position.x - p.position.x) > 20) continue;
        const double d = geo::distance(p.position, q.position);
        if (d < nn) nn = d;
        ratio = std::min(ratio, d / (p.radius + q.radius));
      }
      worst = std::min(worst, ratio);
      mean_nn += nn;
    }
    mean_nn /= static_cast<double>(ps.size());
    const double hex = std::sqrt(2.0 * lot.area / (std::sqrt(3.0) * static_cast<double>(ps.size())));
    const FreeSpace space(lot.shape, {}, plans[0].envelope, ActiveArea{}, 3.4);
    Rng probe(7);
    std::size_t free_points = 0, fits = 0;
    while (free_points < 200000) {
      const geo::Vec2 p{lot.box.min.x + lot.box.width() * probe.uniform(),
                        lot.box.min.y + lot.box.height() * probe.uniform()};
      if (!space.is_free(p)) continue;
      ++free_points;
      if (!index.conflicts(p, 3.4)) ++fits;
    }
    std::printf("central-park  lot 3.4 km2, 150 holes, random mu 3.4 sigma 0.3, 1 thread\n");
    std::printf("  plants              %zu\n", t.plants);
    std::printf("  time                %.3f s (best of 3)\n", t.seconds);
    std::printf("  plants/s            %.0f\n", static_cast<double>(t.plants) / t.seconds);
    std::printf("  min |y-x|/(r(x)+r(y))  %.4f (>= 1: spacing rule holds)\n", worst);
    std::printf("  mean nearest / hexagonal spacing at the same density  %.3f\n", mean_nn / hex);
    std::printf("  free area where one more plant (r = mu) still fits    %.4f\n",
                static_cast<double>(fits) / static_cast<double>(free_points));

    // The writer: the plants as ppm-place writes them (GeoJSON text), one
    // string a feature as the output takes them, best of 3.
    const geo::Projection planar;
    double write_s = 1e30;
    std::size_t bytes = 0;
    for (int r = 0; r < 3; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      io::FeatureText text;
      for (std::size_t n = 0; n < ps.size(); ++n) append_plant_feature(text.next(), lot, n, ps[n], cat, planar, 3);
      const std::string file = io::dump_feature_collection(text, nlohmann::json::object());
      write_s = std::min(write_s, seconds_since(t0));
      bytes = file.size();
    }
    std::printf("  written             %.0f plants/s (%.1f MB of GeoJSON in %.3f s; aim >= 1e6 plants/s)\n",
                static_cast<double>(ps.size()) / write_s, static_cast<double>(bytes) / 1e6, write_s);
  }

  // 2. Synthetic city.
  if (only.empty() || only == "city") {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    Site site;
    const char* zones[] = {"residential", "commercial", "industrial", "other", "residential"};
    for (int j = 0; j < 100; ++j)
      for (int i = 0; i < 100; ++i) {
        Lot lot;
        lot.id = "lot-" + std::to_string(j * 100 + i);
        lot.zone = zones[(i * 7 + j * 3) % 5];
        const double x = i * 50.0, y = j * 40.0;
        lot.shape = {geo::Polygon{rect(x, y, x + 45, y + 35), {}}};
        lot.area = geo::area(lot.shape);
        lot.box = geo::bounds(lot.shape);
        lot.centre = geo::centroid(lot.shape);
        site.lots.push_back(lot);
        Building b;
        b.footprint = {geo::Polygon{rect(x + 12, y + 10, x + 30, y + 24), {}}};
        b.box = geo::bounds(b.footprint);
        site.buildings.push_back(b);
      }
    const auto plans = plan_lots(site, presets, cat, PlacementOptions{});
    const Timing t = run(site, plans, cat, nullptr, 3);
    std::printf("city          10,000 lots of 45 m x 35 m with a building each, zone presets, 2 threads\n");
    std::printf("  plants              %zu\n", t.plants);
    std::printf("  time                %.3f s (best of 3)\n", t.seconds);
    std::printf("  plants/s            %.0f\n", static_cast<double>(t.plants) / t.seconds);
  }
  return 0;
}
