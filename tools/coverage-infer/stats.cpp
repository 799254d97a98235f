// coverage-infer stats: pair correlation, Ripley's L, nearest-neighbour
// distances and the Clark-Evans index of a point set (plants or surveyed
// trees) in lots, overall, per lot and per zone; optionally against a second
// point set and against uniform random points of the same count.
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/output.h"
#include "core/rng.h"
#include "coverage/point_stats.h"
#include "coverage/street_stats.h"
#include "io/geojson.h"
#include "io/vector.h"
#include "ppm/osm.h"
#include "ppm/street_lots.h"
#include "subcommands.h"

namespace coverage_infer {

namespace {

namespace cov = gf::coverage;
using gf::geo::Vec2;
using gf::io::Json;

struct WindowLot {
  std::string id, zone;
  gf::geo::MultiPolygon shape;
  gf::geo::Box box;
  double area = 0.0;
};

std::vector<Vec2> read_points(const gf::io::GeoJsonDocument& doc, const gf::geo::Projection& projection,
                              const std::string& where) {
  std::vector<Vec2> out;
  for (const gf::io::Feature& f : gf::io::read_features(doc, projection))
    if ((f.kind == gf::io::GeometryKind::point || f.kind == gf::io::GeometryKind::multipoint) &&
        property_matches(f.properties, where))
      out.insert(out.end(), f.points.begin(), f.points.end());
  return out;
}

std::vector<WindowLot> read_lots(const gf::io::GeoJsonDocument& doc, const gf::geo::Projection& projection) {
  std::vector<WindowLot> lots;
  for (const gf::io::Feature& f : gf::io::read_features(doc, projection)) {
    if (f.polygons.empty()) continue;
    auto text = [&](const char* key, const char* fallback) {
      if (!f.properties.contains(key) || f.properties[key].is_null()) return std::string(fallback);
      if (!f.properties[key].is_string())
        throw gf::InputError(f.where, std::string("\"") + key + "\" must be a string");
      return f.properties[key].get<std::string>();
    };
    if (text("kind", "lot") != "lot") continue;  // buildings and roads of a lots file
    WindowLot lot;
    lot.id = f.id.empty() ? "lot-" + std::to_string(f.index) : f.id;
    lot.zone = text("zone", "other");
    lot.shape = f.polygons;
    lot.box = gf::geo::bounds(lot.shape);
    lot.area = gf::geo::area(lot.shape);
    if (!(lot.area > 0.0) || !std::isfinite(lot.area)) throw gf::InputError(f.where, "a lot has no area");
    lots.push_back(std::move(lot));
  }
  if (lots.empty()) throw gf::InputError(doc.path, "no lot polygons to use as the window");
  return lots;
}

// Uniform random points in the union of lots: a lot by area, then a point
// of its box until one falls inside.
std::vector<Vec2> uniform_points(const std::vector<const WindowLot*>& lots, std::size_t n, gf::Rng& rng) {
  std::vector<double> cumulative;
  double total = 0.0;
  for (const WindowLot* l : lots) cumulative.push_back(total += l->area);
  std::vector<Vec2> out;
  out.reserve(n);
  // A lot that its box hardly covers (a sliver) could take long to hit; the
  // draws are bounded (far beyond what any real lot needs).
  std::size_t misses = 0;
  while (out.size() < n) {
    if (misses > 1000 * (n + 100))
      throw gf::InputError(lots.front()->id, "cannot draw uniform points in the lots (slivers of no width?)");
    const double u = rng.uniform() * total;
    const WindowLot& lot = *lots[std::min<std::size_t>(
        lots.size() - 1,
        static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin()))];
    for (int t = 0; t < 1000; ++t) {
      const Vec2 p{rng.uniform(lot.box.min.x, lot.box.max.x), rng.uniform(lot.box.min.y, lot.box.max.y)};
      if (gf::geo::contains(lot.shape, p)) {
        out.push_back(p);
        break;
      }
      ++misses;
    }
  }
  return out;
}

// Points inside any of `lots`, found through the lots' boxes.
std::vector<Vec2> inside(const std::vector<Vec2>& points, const std::vector<const WindowLot*>& lots) {
  std::vector<Vec2> out;
  for (Vec2 p : points)
    for (const WindowLot* l : lots)
      if (l->box.contains(p) && gf::geo::contains(l->shape, p)) {
        out.push_back(p);
        break;
      }
  return out;
}

gf::geo::MultiPolygon union_shape(const std::vector<const WindowLot*>& lots) {
  gf::geo::MultiPolygon all;
  for (const WindowLot* l : lots) all.insert(all.end(), l->shape.begin(), l->shape.end());
  return all;
}

Json summary(const cov::PointStats& s) {
  return {{"n", s.n},
          {"area", gf::io::round_to(s.area, 2)},
          {"intensity", s.intensity},
          {"nn_mean", gf::io::round_to(s.nn_mean, 4)},
          {"clark_evans", gf::io::round_to(s.clark_evans, 4)},
          {"clark_evans_naive", gf::io::round_to(s.clark_evans_naive, 4)}};
}

Json distance_json(const cov::PatternDistance& d) {
  return {{"pcf_l2", gf::io::round_to(d.pcf_l2, 5)}, {"nn_ks", gf::io::round_to(d.nn_ks, 5)}};
}

}  // namespace

bool property_matches(const nlohmann::json& props, const std::string& where) {
  if (where.empty()) return true;
  const auto eq = where.find('=');
  const std::string key = where.substr(0, eq), value = eq == std::string::npos ? "" : where.substr(eq + 1);
  if (!props.contains(key)) return false;
  const nlohmann::json& v = props[key];
  return eq == std::string::npos || (v.is_string() ? v.get<std::string>() == value : v.dump() == value);
}

CLI::App* add_stats_subcommand(CLI::App& app, StatsFlags& f) {
  CLI::App* s = app.add_subcommand(
      "stats",
      "Point-pattern statistics of points in lots: pair correlation g(r), Ripley's L(r), nearest-neighbour\n"
      "distances and the Clark-Evans index (Donnelly's edge correction), overall, per lot and per zone;\n"
      "optionally compared with another point set and with uniform random points of the same count.");
  s->fallthrough();  // the common flags (--seed, -v, ...) stay with the tool
  s->add_option("-i,--input", f.points, "Points GeoJSON (plants of ppm-place, or surveyed trees)")
      ->check(gf::InputPath)
      ->required();
  s->add_option("--lots", f.lots, "Lots GeoJSON: the observation window (buildings and roads in it are ignored)")
      ->check(gf::InputPath)
      ->required();
  s->add_option("-o,--output", f.output, "Statistics JSON to write ('-' = standard output)")
      ->check(gf::OutputPath)
      ->required();
  s->add_option("--plot", f.plot, "Also write a PNG of g(r), L(r) - r and the NN-distance CDF")->check(gf::OutputPath);
  s->add_option("--compare", f.compare, "A second points GeoJSON to compare with (same window)")->check(gf::InputPath);
  s->add_option("--compare-label", f.compare_label, "Its name in the JSON and the plot");
  s->add_flag("--uniform", f.uniform, "Also compare with uniform random points of the same count (seeded by --seed)");
  s->add_flag("--by-zone", f.by_zone, "Also give statistics per zone (the lots' \"zone\" property)");
  s->add_option("--where", f.where, "Use only points whose property KEY equals VALUE (KEY=VALUE), or that have KEY");
  s->add_option("--min-points", f.min_points, "Per-lot statistics for lots with at least this many points")
      ->check(CLI::Range(2, 1000000));
  s->add_option("--r-max", f.r_max, "Largest distance of the curves, metres (0 = automatic)")
      ->check(CLI::Range(0.0, 1e5));
  s->add_option("--bins", f.bins, "Radial bins of the curves")->check(CLI::Range(1, 10000));
  s->add_option("--units", f.units, "Coordinates: lonlat (in their CRS, WGS 84 lon/lat by default) or metres (planar)")
      ->check(CLI::IsMember({"lonlat", "metres"}));
  s->add_option("--highways", f.highways,
                "OSM highways: also count street trees (points in a street's verge) per 100 m of street and their "
                "spacing along the road, for the input and --compare")
      ->check(gf::InputPath);
  gf::io::add_gis_flags(*s, f.gis, "", {}, "");
  return s;
}

void run_stats(const StatsFlags& f, gf::CommonOptions& common) {
  if (f.output == "-") common.quiet = true;
  std::vector<gf::io::GeoJsonDocument> docs;
  docs.push_back(gf::io::load_vector(f.points, {"", "", "plants"}));
  docs.push_back(gf::io::load_vector(f.lots, {"", "", "lots"}));
  if (!f.compare.empty()) docs.push_back(gf::io::load_vector(f.compare, {"", "", "plants"}));
  if (!f.highways.empty()) docs.push_back(gf::io::load_vector(f.highways, {"", "", "highways"}));
  std::vector<const gf::io::GeoJsonDocument*> ptrs;
  for (const auto& d : docs) ptrs.push_back(&d);
  // One frame; the lots' projection first, as the frame the curves are in.
  std::swap(ptrs[0], ptrs[1]);
  const auto projections = gf::io::choose_projections(
      ptrs, f.units == "metres" ? gf::geo::Units::metres : gf::geo::Units::lonlat, f.gis.crs);
  const gf::geo::Projection& projection = projections[0];

  const std::vector<WindowLot> lots = read_lots(docs[1], projections[0]);
  std::vector<const WindowLot*> all_lots;
  for (const WindowLot& l : lots) all_lots.push_back(&l);
  const std::vector<Vec2> points = inside(read_points(docs[0], projections[1], f.where), all_lots);
  if (points.size() < 2) throw gf::InputError(f.points, "fewer than 2 points lie inside the lots");
  std::vector<Vec2> other;
  if (!f.compare.empty()) other = inside(read_points(docs[2], projections[2], f.where), all_lots);

  cov::PointStatsOptions options;
  options.r_max = f.r_max;
  options.bins = f.bins;
  gf::Rng rng(gf::derive_seed(common.seed, "uniform"));

  // One group of lots: the input's statistics, the comparisons.
  struct Group {
    Json json;
    std::vector<cov::PointStats> curves;  // input, compare, uniform (those present)
    std::vector<std::string> labels;
  };
  auto analyse = [&](const std::vector<const WindowLot*>& window_lots) {
    Group g;
    const gf::geo::MultiPolygon window = union_shape(window_lots);
    const std::vector<Vec2> mine = window_lots.size() == all_lots.size() ? points : inside(points, window_lots);
    const cov::PointStats s = cov::point_stats(mine, window, options);
    cov::PointStatsOptions same = options;
    same.r_max = s.r_max;  // compare curves on one r grid
    same.bandwidth = s.bandwidth;
    g.json["input"] = cov::to_json(s);
    g.curves.push_back(s);
    g.labels.push_back("input");
    if (!f.compare.empty()) {
      const std::vector<Vec2> theirs = window_lots.size() == all_lots.size() ? other : inside(other, window_lots);
      if (theirs.size() >= 2) {
        const cov::PointStats c = cov::point_stats(theirs, window, same);
        g.json[f.compare_label] = cov::to_json(c);
        g.json["distance"][f.compare_label] = distance_json(cov::pattern_distance(s, c));
        g.curves.push_back(c);
        g.labels.push_back(f.compare_label);
      }
    }
    if (f.uniform) {
      const cov::PointStats u = cov::point_stats(uniform_points(window_lots, mine.size(), rng), window, same);
      g.json["uniform"] = cov::to_json(u);
      g.json["distance"]["uniform"] = distance_json(cov::pattern_distance(s, u));
      if (g.curves.size() > 1)
        g.json["distance"][f.compare_label + "_to_uniform"] = distance_json(cov::pattern_distance(g.curves[1], u));
      g.curves.push_back(u);
      g.labels.push_back("uniform");
    }
    return g;
  };

  Json out = {{"generator",
               {{"tool", "coverage-infer"},
                {"version", gf::version_string()},
                {"args", common.command_line},
                {"seed", common.seed},
                {"frame", projection.describe()}}}};
  Group overall = analyse(all_lots);
  out["all"] = overall.json;

  if (f.by_zone) {
    std::map<std::string, std::vector<const WindowLot*>> zones;
    for (const WindowLot* l : all_lots) zones[l->zone].push_back(l);
    for (const auto& [zone, zone_lots] : zones) {
      if (inside(points, zone_lots).size() < static_cast<std::size_t>(f.min_points)) continue;
      out["zones"][zone] = analyse(zone_lots).json;
    }
  }
  Json per_lot = Json::array();
  for (const WindowLot* l : all_lots) {
    const std::vector<Vec2> mine = inside(points, {l});
    if (mine.size() < static_cast<std::size_t>(f.min_points)) continue;
    Json j = summary(cov::point_stats(mine, l->shape, options));
    j["id"] = l->id;
    j["zone"] = l->zone;
    per_lot.push_back(std::move(j));
  }
  out["lots"] = std::move(per_lot);

  if (!f.highways.empty()) {
    // Street trees: all points along the streets, inside the lots or not.
    std::vector<cov::StreetLine> streets;
    for (const gf::io::Feature& h : gf::io::read_features(docs.back(), projections.back()))
      if (gf::ppm::is_block_road(h.properties) && gf::ppm::takes_street_trees(h.properties))
        for (const auto& line : h.lines) streets.push_back({line, gf::ppm::carriageway_half_width(h.properties)});
    Json st = {{"input", cov::to_json(cov::street_tree_stats(streets, read_points(docs[0], projections[1], f.where)))}};
    if (!f.compare.empty())
      st[f.compare_label] =
          cov::to_json(cov::street_tree_stats(streets, read_points(docs[2], projections[2], f.where)));
    out["streets"] = std::move(st);
  }

  gf::OutputSet outputs;
  outputs.add(f.output, out.dump(1) + "\n");
  if (!f.plot.empty()) {
    std::vector<const cov::PointStats*> curves;
    for (const auto& c : overall.curves) curves.push_back(&c);
    outputs.add(f.plot, cov::plot_point_stats(curves, overall.labels));
  }
  outputs.commit();
  common.info(std::to_string(points.size()) + " points in " + std::to_string(lots.size()) + " lots, Clark-Evans R " +
              std::to_string(overall.curves.front().clark_evans));
}

}  // namespace coverage_infer
