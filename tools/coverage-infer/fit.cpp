// coverage-infer train, fit and reconstruct: the learned PPM parameters.
//   train        synthetic pairs from the project's own PPM code -> model file
//   fit          a tree inventory in lots -> each lot's strategy and parameters
//   reconstruct  a coverage map in lots -> the covered regions as lots with
//                the inferred parameters, ready for ppm-place (thesis 5.5.1)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <unordered_map>

#include "core/error.h"
#include "core/output.h"
#include "core/paths.h"
#include "core/rng.h"
#include "coverage/coverage_map.h"
#include "coverage/image_ops.h"
#include "coverage/lot_raster.h"
#include "coverage/raster.h"
#include "coverage/regions.h"
#include "coverage/train.h"
#include "geo/crs.h"
#include "geo/projection.h"
#include "io/geojson.h"
#include "io/vector.h"
#include "ppm/place.h"
#include "ppm/presets.h"
#include "ppm/shard.h"
#include "ppm/site.h"
#include "subcommands.h"

namespace coverage_infer {

namespace {

namespace cov = gf::coverage;
using gf::geo::Vec2;
using gf::io::Json;

constexpr double kPixel = 0.5;  // lot raster pixel, metres (the model was trained on it)

std::string model_path(const std::string& given) {
  return given.empty() ? gf::config_file("ppm-params-model.yml.gz") : given;
}

// The layer as a lots-file strategy object, with the spacing of lattices and
// rows (omega, delta: not in the model) taken from the observed spacing.
Json layer_json(const cov::InferredLot& inferred, double spacing) {
  Json ppm = Json::object();
  for (gf::ppm::Param p : gf::ppm::all_params())
    if (inferred.layer.patch[p]) ppm[gf::ppm::param_info(p).name] = gf::io::round_to(*inferred.layer.patch[p], 3);
  if (spacing > 0.0) {
    if (inferred.layer.strategy == gf::ppm::Strategy::regular)
      ppm["omega"] = gf::io::round_to(std::clamp(spacing, 5.0, 50.0), 2);
    if (inferred.layer.strategy == gf::ppm::Strategy::equidistant)
      ppm["delta"] = gf::io::round_to(std::clamp(spacing, 0.0, 10.0), 2);
  }
  return Json::array({{{"strategy", gf::ppm::strategy_name(inferred.layer.strategy)}, {"ppm", ppm}}});
}

Json probabilities_json(const cov::ParamPrediction& p) {
  Json j = Json::object();
  for (std::size_t s = 0; s < gf::ppm::strategy_count; ++s)
    j[gf::ppm::strategy_name(static_cast<gf::ppm::Strategy>(s))] = gf::io::round_to(p.probability[s], 3);
  return j;
}

// Nearest-neighbour distances of the points, sorted (empty for fewer than
// two): through a grid of about two points a cell, so that a lot of many
// trees costs about their number, not its square.
std::vector<double> nn_distances(const std::vector<Vec2>& pts) {
  std::vector<double> nn;
  if (pts.size() < 2) return nn;
  gf::geo::Box box;
  for (Vec2 p : pts) box.extend(p);
  const double side = std::max({box.width(), box.height(), 1e-9});
  const auto per_side = static_cast<long>(std::clamp(std::sqrt(static_cast<double>(pts.size()) / 2.0), 1.0, 4096.0));
  const double cell = side / static_cast<double>(per_side);
  const long nx = std::max(1L, static_cast<long>(box.width() / cell) + 1),
             ny = std::max(1L, static_cast<long>(box.height() / cell) + 1);
  auto cell_of = [&](Vec2 p) {
    return std::pair<long, long>{std::clamp(static_cast<long>((p.x - box.min.x) / cell), 0L, nx - 1),
                                 std::clamp(static_cast<long>((p.y - box.min.y) / cell), 0L, ny - 1)};
  };
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx * ny));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto [cx, cy] = cell_of(pts[i]);
    cells[static_cast<std::size_t>(cy * nx + cx)].push_back(i);
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto [cx, cy] = cell_of(pts[i]);
    double best = 1e300;
    // Rings of cells outwards; points beyond ring k are at least k cells away.
    auto visit = [&](long x, long y) {
      if (x < 0 || y < 0 || x >= nx || y >= ny) return;
      for (std::size_t j : cells[static_cast<std::size_t>(y * nx + x)])
        if (j != i) best = std::min(best, gf::geo::distance(pts[i], pts[j]));
    };
    for (long k = 0; k <= std::max(nx, ny); ++k) {
      for (long x = cx - k; x <= cx + k; ++x) {
        visit(x, cy - k);
        if (k > 0) visit(x, cy + k);
      }
      for (long y = cy - k + 1; y <= cy + k - 1; ++y) {
        visit(cx - k, y);
        visit(cx + k, y);
      }
      if (best <= static_cast<double>(k) * cell) break;
    }
    nn.push_back(best);
  }
  std::sort(nn.begin(), nn.end());
  return nn;
}

double quantile(const std::vector<double>& sorted, double q) {
  return sorted.empty() ? 0.0 : sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5)];
}

// Mean plant count of the lot planted with `layer` at tau = 1, over a few seeds.
// The lot alone with what ppm-place will keep its plants from: the
// buildings near it and the roads (attached as ppm-place attaches them).
gf::ppm::Site lot_site(const gf::ppm::Lot& lot, const gf::ppm::Site& context) {
  gf::ppm::Site site;
  site.lots.push_back(lot);
  gf::geo::Box reach = lot.box;
  constexpr double margin = 30.0;  // m: wider than any building clearance
  reach.min = reach.min - gf::geo::Vec2{margin, margin};
  reach.max = reach.max + gf::geo::Vec2{margin, margin};
  for (const gf::ppm::Building& b : context.buildings)
    if (b.box.overlaps(reach)) site.buildings.push_back(b);
  site.roads = context.roads;
  gf::ppm::attach_roads(site);
  return site;
}

double full_count(const gf::ppm::Site& lot_alone, const gf::ppm::Layer& layer, const gf::ppm::Presets& presets,
                  const gf::ppm::SpeciesCatalogue& catalogue, std::uint64_t seed) {
  gf::ppm::Site site = lot_alone;
  gf::ppm::Lot& l = site.lots.front();
  gf::ppm::Layer full = layer;
  full.patch[gf::ppm::Param::tau] = 1.0;
  l.layers = std::vector<gf::ppm::Layer>{full};
  l.patch = gf::ppm::ParamPatch{};
  l.patch[gf::ppm::Param::xi] = 0.0;
  gf::ppm::PlacementOptions options;
  options.context = false;
  const auto plans = gf::ppm::plan_lots(site, presets, catalogue, options);
  gf::Progress quiet;
  double total = 0.0;
  const int runs = 4;
  for (int k = 0; k < runs; ++k) {
    options.seed = gf::derive_seed(seed, static_cast<std::uint64_t>(k));
    total += static_cast<double>(gf::ppm::place_plants(site, plans, catalogue, options, quiet).front().size());
  }
  return total / runs;
}

// tau (and mu where needed) by the method of moments: the count of trees is
// known exactly, and the model's tau is a poor guide for sparse inventories.
// When even tau = 1 gives fewer plants than trees, mu shrinks (the count of
// a packing goes with 1 / mu^2); then tau = observed / full count.
void calibrate_count(const gf::ppm::Site& lot, gf::ppm::Layer& layer, std::size_t observed,
                     const gf::ppm::Presets& presets, const gf::ppm::SpeciesCatalogue& catalogue, std::uint64_t seed) {
  const double n = static_cast<double>(observed);
  double full = full_count(lot, layer, presets, catalogue, seed);
  if (layer.strategy == gf::ppm::Strategy::cluster && full < n) {
    // Clusters grow (more and wider discs) before their plants crowd.
    using gf::ppm::Param;
    layer.patch[Param::pi] = 5.0;
    const double kappa = layer.patch[Param::kappa].value_or(10.0);
    layer.patch[Param::kappa] = std::clamp(kappa * std::sqrt(n / std::max(full, 1.0)), kappa, 20.0);
    full = full_count(lot, layer, presets, catalogue, seed);
    if (full < 0.7 * n) {
      // Even the widest clusters of Table 5.1 (5 of 20 m) hold under 70 % of
      // the trees (and their capacity varies much with where the clusters
      // fall): the trees spread wider than clusters can, so random placement
      // describes them better.
      layer.strategy = gf::ppm::Strategy::random;
      layer.patch[Param::kappa].reset();
      layer.patch[Param::pi].reset();
      full = full_count(lot, layer, presets, catalogue, seed);
    }
  }
  for (int k = 0; k < 3 && full < n; ++k) {
    const double mu = layer.patch[gf::ppm::Param::mu].value_or(3.0);
    const double smaller = std::clamp(mu * std::sqrt(std::max(full, 1.0) / n) * 0.95, 1.0, 10.0);
    if (smaller >= mu) break;
    layer.patch[gf::ppm::Param::mu] = smaller;
    full = full_count(lot, layer, presets, catalogue, seed);
  }
  layer.patch[gf::ppm::Param::tau] = full > 0.0 ? std::clamp(n / full, 0.0, 1.0) : 1.0;
}

struct Inputs {
  std::vector<gf::io::GeoJsonDocument> docs;
  gf::geo::Projection projection;                // the lots' (and the output's)
  std::vector<gf::geo::Projection> projections;  // one per document, into the same frame
  gf::ppm::Site site;
  std::vector<Json> passthrough;  // buildings and roads of the lots file, as they were
  int decimals = 7;
};

Inputs read_inputs(const FitFlags& f, gf::CommonOptions& common, const std::string* points_path) {
  (void)gf::io::output_vector_format(f.output, f.gis.format);  // a bad output format before any work
  Inputs in;
  in.docs.push_back(gf::io::load_vector(f.lots, {"", f.gis.layer, "lots"}));
  if (points_path) in.docs.push_back(gf::io::load_vector(*points_path, {"", "", "plants"}));
  std::vector<const gf::io::GeoJsonDocument*> ptrs;
  for (const auto& d : in.docs) ptrs.push_back(&d);
  const gf::geo::Units units = f.units == "metres" ? gf::geo::Units::metres : gf::geo::Units::lonlat;
  in.projections = gf::io::choose_projections(ptrs, units, f.gis.crs);
  in.projection = in.projections.front();
  in.decimals = gf::io::output_decimals(in.docs.front(), in.projection);
  gf::ppm::SiteOptions so{"other", f.skip_invalid, f.id_property};
  gf::ppm::add_features(in.site, gf::io::read_features(in.docs.front(), in.projection), in.docs.front(), in.projection,
                        so, [&](const std::string& w, const std::string& what) { common.warn(w, what); });
  for (const Json& feature : in.docs.front().root["features"]) {
    const std::string kind = feature.contains("properties") && feature["properties"].is_object()
                                 ? feature["properties"].value("kind", std::string("lot"))
                                 : std::string("lot");
    if (kind == "building" || kind == "road") in.passthrough.push_back(feature);
  }
  gf::ppm::check_unique_lot_ids(in.site);
  if (in.site.lots.empty()) throw gf::InputError(f.lots, "no lots");
  return in;
}

// Queues the lots output (with the buildings and roads of the lots file) in the format asked for.
// With a shard record (fit --shard), its generator holds it, the arguments
// without the shard flags, and the buildings and roads as its tail.
void add_lots_output(gf::OutputSet& out, const FitFlags& f, const Inputs& in, std::vector<Json> features,
                     gf::CommonOptions& common, gf::ppm::ShardRecord* shard = nullptr) {
  for (const Json& p : in.passthrough) features.push_back(p);
  Json generator = {{"tool", "coverage-infer"},
                    {"version", gf::version_string()},
                    {"args", shard ? gf::ppm::join_arguments(shard->arguments) : common.command_line},
                    {"seed", common.seed},
                    {"frame", in.projection.describe()}};
  if (shard) {
    shard->tail = in.passthrough.size();
    shard->crs = gf::io::OutputCrs::of(in.projection);
    generator["shard"] = shard->to_json();
  }
  gf::io::add_vector_output(out, f.output, features, generator, in.projection,
                            gf::io::output_vector_format(f.output, f.gis.format),
                            [&](const std::string& w, const std::string& what) { common.warn(w, what); });
}

}  // namespace

CLI::App* add_train_subcommand(CLI::App& app, TrainFlags& f) {
  CLI::App* s = app.add_subcommand(
      "train",
      "Trains the strategy and parameter model on synthetic pairs that the project's PPM code renders\n"
      "(lot coverage raster -> strategy, mu, sigma, tau, beta, kappa, pi), reports its figures on held-out\n"
      "pairs of another seed, and writes the model. Same seeds, same model file.");
  s->fallthrough();
  s->add_option("--model-out", f.model, "Model file to write")->check(gf::OutputPath);
  s->add_option("--pairs", f.pairs, "Training pairs (the thesis used 21k)")->check(CLI::Range(12, 10000000));
  s->add_option("--test-pairs", f.test_pairs, "Held-out pairs")->check(CLI::Range(1, 10000000));
  s->add_option("--test-seed", f.test_seed, "Seed of the held-out pairs (must differ from --seed)");
  s->add_option("--report", f.report, "Also write the figures as JSON")->check(gf::OutputPath);
  return s;
}

void run_train(const TrainFlags& f, gf::CommonOptions& common) {
  cov::TrainOptions options;
  options.seed = common.seed;
  options.pairs = f.pairs;
  options.test_pairs = f.test_pairs;
  options.test_seed = f.test_seed;
  options.model_path = f.model;
  options.pixel = kPixel;
  gf::Progress progress(common.progress_mode());
  const cov::TrainReport r = cov::train_param_model(options, progress);
  Json report = {{"train_pairs", r.train_pairs},
                 {"test_pairs", r.test_pairs},
                 {"accuracy", r.accuracy},
                 {"accuracy_at_least_two_plants", r.accuracy_multi},
                 {"pairs_at_least_two_plants", r.multi_pairs},
                 {"generate_seconds", r.generate_seconds},
                 {"train_seconds", r.train_seconds},
                 {"model_bytes", r.model_bytes}};
  for (std::size_t k = 0; k < cov::model_params.size(); ++k) {
    const char* name = gf::ppm::param_info(cov::model_params[k]).name;
    report["r2"][name] = r.r2[k];
    report["r2_at_least_two_plants"][name] = r.r2_multi[k];
    for (std::size_t st = 0; st < gf::ppm::strategy_count; ++st)
      if (cov::strategy_uses(static_cast<gf::ppm::Strategy>(st), k) && std::isfinite(r.r2_by_strategy[st][k]))
        report["r2_by_strategy"][gf::ppm::strategy_name(static_cast<gf::ppm::Strategy>(st))][name] =
            r.r2_by_strategy[st][k];
  }
  report["tau_bound_r2"] = r.tau_bound_r2;
  for (std::size_t st = 0; st < gf::ppm::strategy_count; ++st)
    if (std::isfinite(r.tau_bound_r2_by_strategy[st]))
      report["tau_bound_r2_by_strategy"][gf::ppm::strategy_name(static_cast<gf::ppm::Strategy>(st))] =
          r.tau_bound_r2_by_strategy[st];
  Json confusion = Json::array();
  for (const auto& row : r.confusion) confusion.push_back(row);
  report["confusion"] = confusion;
  std::printf("%s\n", report.dump(1).c_str());
  if (!f.report.empty()) {
    gf::OutputSet out;
    out.add(f.report, report.dump(1) + "\n");
    out.commit();
  }
}

CLI::App* add_fit_subcommand(CLI::App& app, FitFlags& f) {
  CLI::App* s = app.add_subcommand(
      "fit",
      "Estimates each lot's placement strategy and parameters from a tree inventory (points), with the\n"
      "learned model: the points are drawn as disks of half their median spacing into the lot's raster.\n"
      "tau (and mu, where tau = 1 is not enough) are then set so that the lot planted with the inferred\n"
      "strategy holds as many plants as trees.\n"
      "Writes the lots (and the buildings and roads of the lots file) ready for ppm-place.");
  s->fallthrough();
  s->add_option("-i,--input", f.points, "Tree inventory: GeoJSON points (e.g. OSM natural=tree)")
      ->check(gf::InputPath)
      ->required();
  s->add_option("--lots", f.lots, "Lots (as for ppm-place, any vector format; a lot without a zone is 'other')")
      ->check(gf::InputPath)
      ->required();
  s->add_option("-o,--output", f.output,
                "Lots to write, with strategy and ppm per lot (format by extension or --format)")
      ->check(gf::OutputPath)
      ->required();
  s->add_option("--model", f.model, "Parameter model (default: configs/ppm-params-model.yml.gz)")->check(gf::InputPath);
  s->add_option("--where", f.where, "Use only points whose property KEY equals VALUE (KEY=VALUE)");
  s->add_option("--id-property", f.id_property, "Property holding the lot id");
  s->add_flag("--skip-invalid", f.skip_invalid, "Skip a bad lot with a warning");
  s->add_option("--units", f.units, "Coordinates: lonlat (in their CRS, WGS 84 lon/lat by default) or metres")
      ->check(CLI::IsMember({"lonlat", "metres"}));
  gf::io::add_gis_flags(*s, f.gis, "", {false, true}, "Layer of the lots in a file with several (default: 'lots')");
  CLI::Option* shard = s->add_option("--shard", f.shard,
                                     "Fit only shard K of N (K from 0, as SLURM_ARRAY_TASK_ID): the lots of its tiles "
                                     "(each lot's fit is its own); 'coverage-infer merge' joins the N outputs "
                                     "byte-identical to one run");
  s->add_option("--shard-tile", f.shard_tile,
                "With --shard: edge of the square tiles lots go to by their centre (metres; 0 = by the site and N)")
      ->check(CLI::Range(0.0, 1.0e6))
      ->needs(shard);
  return s;
}

void run_fit(const FitFlags& f, gf::CommonOptions& common) {
  std::optional<gf::ppm::ShardSpec> shard;
  gf::ppm::ShardRecord record;
  if (!f.shard.empty()) {
    shard = gf::ppm::parse_shard(f.shard);
    if (gf::io::output_vector_format(f.output, f.gis.format) != gf::io::VectorFormat::geojson)
      throw gf::UsageError("--shard",
                           "a shard is written as GeoJSON, which the merge reads; choose the format at "
                           "the merge (coverage-infer merge ... -o LOTS.gpkg)");
    record.spec = *shard;
    gf::ppm::shard_arguments(common.arguments, record);
  }
  Inputs in = read_inputs(f, common, &f.points);
  // The lots of this shard: tiles by lot centre, cut by area (a lot's fit
  // costs its raster and its trial plantings, both as its area).
  std::vector<char> own(in.site.lots.size(), 1);
  if (shard) {
    record.tile = gf::ppm::shard_tile(in.site, shard->n, f.shard_tile);
    std::vector<double> work;
    for (const gf::ppm::Lot& lot : in.site.lots) work.push_back(1.0 + lot.area / 100.0);
    const std::vector<std::uint32_t> shard_of =
        gf::ppm::shard_by_tiles(gf::ppm::lot_tiles(in.site, record.tile, -1, in.projection), work, shard->n);
    for (std::size_t l = 0; l < own.size(); ++l) own[l] = shard_of[l] == shard->k;
    record.lot_count = in.site.lots.size();
    record.hash_inputs({f.points, f.lots, model_path(f.model)});
  }
  const cov::ParamModel model = cov::ParamModel::load(model_path(f.model));
  const std::string zones_path = gf::config_file("zones.json");
  const gf::ppm::Presets presets =
      gf::ppm::make_presets(gf::io::read_json_file(zones_path), nullptr, "", {}, zones_path);
  const gf::ppm::SpeciesCatalogue catalogue = gf::ppm::load_species(gf::config_file("species.json"));
  std::vector<Vec2> points;
  for (const gf::io::Feature& feat : gf::io::read_features(in.docs[1], in.projections[1])) {
    if (feat.kind != gf::io::GeometryKind::point && feat.kind != gf::io::GeometryKind::multipoint) continue;
    if (!property_matches(feat.properties, f.where)) continue;
    points.insert(points.end(), feat.points.begin(), feat.points.end());
  }
  std::vector<Json> features;
  std::size_t used = 0;
  gf::Progress progress(common.progress_mode());
  progress.begin("fit", in.site.lots.size());
  // The points in 100 m cells, so that each lot looks only at those near it.
  const double cell = 100.0;
  auto key = [](long i, long j) { return (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint32_t>(j); };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::size_t k = 0; k < points.size(); ++k)
    grid[key(static_cast<long>(std::floor(points[k].x / cell)), static_cast<long>(std::floor(points[k].y / cell)))]
        .push_back(static_cast<std::uint32_t>(k));
  for (std::size_t l = 0; l < in.site.lots.size(); ++l) {
    if (!own[l]) {
      progress.advance();
      continue;
    }
    const gf::ppm::Lot& lot = in.site.lots[l];
    if (shard) record.lots.emplace_back(l, 1);
    std::vector<std::uint32_t> near;
    const gf::geo::Box& b = lot.box;
    const double cells = (std::floor(b.max.x / cell) - std::floor(b.min.x / cell) + 1.0) *
                         (std::floor(b.max.y / cell) - std::floor(b.min.y / cell) + 1.0);
    if (!(cells <= static_cast<double>(grid.size()))) {
      for (std::size_t k = 0; k < points.size(); ++k) near.push_back(static_cast<std::uint32_t>(k));
    } else {
      for (long y = static_cast<long>(std::floor(b.min.y / cell)); y <= static_cast<long>(std::floor(b.max.y / cell));
           ++y)
        for (long x = static_cast<long>(std::floor(b.min.x / cell)); x <= static_cast<long>(std::floor(b.max.x / cell));
             ++x)
          if (const auto it = grid.find(key(x, y)); it != grid.end())
            near.insert(near.end(), it->second.begin(), it->second.end());
      std::sort(near.begin(), near.end());  // file order
    }
    std::vector<Vec2> mine;
    for (std::uint32_t k : near)
      if (lot.box.contains(points[k]) && gf::geo::contains(lot.shape, points[k])) mine.push_back(points[k]);
    used += mine.size();
    Json props = {{"id", lot.id}, {"zone", lot.zone}};
    if (lot.edge_clearance) props["edge_clearance"] = *lot.edge_clearance;
    if (mine.size() < 2) {
      // Nothing to learn from: no tree keeps the lot empty, one tree is a single plant.
      props["strategy"] = mine.empty() ? "random" : "single";
      props["ppm"] = mine.empty() ? Json{{"tau", 0.0}} : Json{{"tau", 1.0}};
      props["inferred"] = {{"points", mine.size()}};
    } else {
      const std::vector<double> nn = nn_distances(mine);
      const double spacing = quantile(nn, 0.5);
      const double disk = std::clamp(0.5 * spacing, 1.0, 6.0);
      const cov::LotRaster raster = cov::render_points(lot, mine, disk, kPixel);
      cov::InferredLot inferred = cov::infer_lot(model, lot, raster);
      const double model_tau = inferred.prediction[gf::ppm::Param::tau];
      const gf::ppm::Site alone = lot_site(lot, in.site);
      calibrate_count(alone, inferred.layer, mine.size(), presets, catalogue, gf::derive_seed(common.seed, lot.id));
      if (inferred.layer.strategy == gf::ppm::Strategy::random && inferred.layer.patch[gf::ppm::Param::mu] &&
          0.5 * quantile(nn, 0.1) < *inferred.layer.patch[gf::ppm::Param::mu]) {
        // Random sampling keeps plants 2 mu apart: with mu at half the median
        // spacing no plant would stand closer than the median tree does. The
        // closest tenth of the trees sets the hard core instead, and tau thins
        // the denser samples to the count again.
        inferred.layer.patch[gf::ppm::Param::mu] = std::max(1.0, 0.5 * quantile(nn, 0.1));
        calibrate_count(alone, inferred.layer, mine.size(), presets, catalogue, gf::derive_seed(common.seed, lot.id));
      }
      props["strategy"] = layer_json(inferred, spacing);
      props["inferred"] = {{"points", mine.size()},
                           {"disk_radius", gf::io::round_to(disk, 3)},
                           {"model_tau", gf::io::round_to(model_tau, 3)},
                           {"probability", probabilities_json(inferred.prediction)}};
    }
    props["ppm"]["xi"] = 0.0;
    features.push_back({{"type", "Feature"},
                        {"geometry", gf::io::polygon_geometry(lot.shape, in.projection, in.decimals)},
                        {"properties", std::move(props)}});
    progress.advance();
  }
  progress.finish();
  gf::OutputSet out;
  add_lots_output(out, f, in, std::move(features), common, shard ? &record : nullptr);
  out.commit();
  common.info(std::to_string(used) + " of " + std::to_string(points.size()) + " points in " +
              std::to_string(shard ? record.lots.size() : in.site.lots.size()) + " lots");
}

CLI::App* add_reconstruct_subcommand(CLI::App& app, FitFlags& f) {
  CLI::App* s = app.add_subcommand(
      "reconstruct",
      "Stencils a coverage map (255 = vegetation; e.g. from coverage-infer -o) with each lot, infers the\n"
      "lot's strategy and parameters with the learned model, and writes the covered regions of every lot\n"
      "as lots (random strategy with the inferred mu, sigma, tau) so that ppm-place plants only where the\n"
      "image shows vegetation (thesis 5.5.1). The map must be georeferenced, in any CRS PROJ knows\n"
      "(EPSG:2056, 3857, a UTM zone...); for lots given with --units metres, in the lots' own planar CRS.");
  s->fallthrough();
  s->add_option("-i,--input", f.image, "Coverage map (one band, 0 / 255), georeferenced")
      ->check(gf::InputPath)
      ->required();
  s->add_option("--lots", f.lots, "Lots, any vector format")->check(gf::InputPath)->required();
  s->add_option("-o,--output", f.output,
                "Lots to write: the covered regions with their parameters (format by extension or --format)")
      ->check(gf::OutputPath)
      ->required();
  s->add_option("--model", f.model, "Parameter model (default: configs/ppm-params-model.yml.gz)")->check(gf::InputPath);
  s->add_option("--id-property", f.id_property, "Property holding the lot id");
  s->add_flag("--skip-invalid", f.skip_invalid, "Skip a bad lot with a warning");
  s->add_option("--units", f.units,
                "Coordinates of the lots: lonlat (in their CRS, WGS 84 lon/lat by default) or metres")
      ->check(CLI::IsMember({"lonlat", "metres"}));
  gf::io::add_gis_flags(*s, f.gis, "", {false, true}, "Layer of the lots in a file with several (default: 'lots')");
  s->add_option("--preview", f.preview, "Also write a PNG: coverage tinted, lot outlines, predicted strategy per lot")
      ->check(gf::OutputPath);
  s->add_option("--image", f.background, "The RGB image the map was made from, as the preview's background")
      ->check(gf::InputPath);
  return s;
}

void run_reconstruct(const FitFlags& f, gf::CommonOptions& common) {
  Inputs in = read_inputs(f, common, nullptr);
  const cov::Raster map = cov::read_raster(f.image, f.max_pixels);
  cov::refuse_no_data(map, "a coverage map");
  const cov::GeoReference& g = map.georef;
  if (!g.valid) throw gf::InputError(f.image, "is not georeferenced (GeoTIFF tags or a world file are needed)");
  if (g.rotated()) throw gf::InputError(f.image, "rotated georeferences are not supported");
  // A point of the lots' frame in the map's coordinates. Projected lots are
  // in the UTM zone of their centre (or --work-crs); a map in another CRS is
  // reached through WGS 84 lon/lat by PROJ. Lots in --units metres share the
  // map's CRS.
  std::function<Vec2(Vec2)> to_map = [](Vec2 p) { return p; };
  if (in.projection.units() == gf::geo::Units::lonlat) {
    if (g.crs.empty())
      throw gf::InputError(f.image,
                           "its CRS is unknown, so it cannot be related to the lots: give the lots in the "
                           "map's CRS with --units metres");
    const gf::geo::Crs crs = gf::geo::Crs::parse(g.crs, f.image);
    const int utm = in.projection.utm_epsg();
    const bool same_frame = utm != 0 && crs.equivalent(gf::geo::Crs::parse("EPSG:" + std::to_string(utm), f.image));
    if (!same_frame) {
      auto lonlat_to_map = std::make_shared<gf::geo::CrsTransform>(gf::geo::Crs::wgs84_lonlat(), crs);
      to_map = [lonlat_to_map, &in](Vec2 p) { return lonlat_to_map->forward(in.projection.lonlat(p)); };
    }
  }
  const cov::ParamModel model = cov::ParamModel::load(model_path(f.model));
  auto covered_at = [&](Vec2 lots_point) {
    const Vec2 p = to_map(lots_point);
    const double col = (p.x - g.origin_x) / g.pixel_x, row = (p.y - g.origin_y) / g.pixel_y;
    if (!(col >= 0 && row >= 0 && col < map.width && row < map.height)) return false;  // NaN too
    return map.at(static_cast<int>(col), static_cast<int>(row), 0) >= 0.5f;
  };
  std::vector<Json> features;
  std::size_t regions_total = 0;
  cov::PreviewStyle style;
  gf::Progress progress(common.progress_mode());
  progress.begin("reconstruct", in.site.lots.size());
  for (const gf::ppm::Lot& lot : in.site.lots) {
    const cov::LotRaster raster = cov::stencil(lot, covered_at, kPixel);
    const cov::InferredLot inferred = cov::infer_lot(model, lot, raster);
    // The covered pixels of the lot as polygons, in the lot raster's frame.
    std::vector<std::uint8_t> mask(raster.covered.size());
    for (std::size_t k = 0; k < mask.size(); ++k) mask[k] = raster.covered[k] && raster.inside[k] ? 255 : 0;
    cov::GeoReference lg;
    lg.valid = true;
    lg.origin_x = raster.origin.x;
    lg.origin_y = raster.origin.y + raster.h * raster.pixel;
    lg.pixel_x = raster.pixel;
    lg.pixel_y = -raster.pixel;
    cov::RegionOptions ro;
    ro.min_area_px = 4.0;  // a square metre
    const cov::RegionSet regions = cov::mask_regions(mask, raster.w, raster.h, lg, ro);
    Json ppm = Json::object();
    for (gf::ppm::Param p : {gf::ppm::Param::mu, gf::ppm::Param::sigma, gf::ppm::Param::tau})
      ppm[gf::ppm::param_info(p).name] = gf::io::round_to(inferred.prediction[p], 3);
    ppm["xi"] = 0.0;
    int k = 0;
    for (const cov::Region& region : regions.regions) {
      Json props = {
          {"id", lot.id + "/veg-" + std::to_string(k++)},
          {"zone", lot.zone},
          {"lot_id", lot.id},
          {"strategy", "random"},
          {"ppm", ppm},
          {"inferred",
           {{"strategy", gf::ppm::strategy_name(inferred.prediction.strategy)},
            {"probability", probabilities_json(inferred.prediction)},
            {"covered_fraction", gf::io::round_to(inferred.features.size() > 3 ? inferred.features[3] : 0.0, 4)}}}};
      features.push_back(
          {{"type", "Feature"},
           {"geometry", gf::io::polygon_geometry(gf::geo::MultiPolygon{region.polygon}, in.projection, in.decimals)},
           {"properties", std::move(props)}});
    }
    regions_total += regions.regions.size();
    cov::PreviewLot drawn;
    drawn.label = gf::ppm::strategy_name(inferred.prediction.strategy);
    for (const gf::geo::Polygon& part : lot.shape) {
      std::vector<std::array<double, 2>> ring;
      for (Vec2 q : part.outer) {
        const Vec2 p = to_map(q);
        ring.push_back({(p.x - g.origin_x) / g.pixel_x, (p.y - g.origin_y) / g.pixel_y});
      }
      drawn.rings.push_back(std::move(ring));
    }
    style.lots.push_back(std::move(drawn));
    progress.advance();
  }
  progress.finish();
  gf::OutputSet out;
  add_lots_output(out, f, in, std::move(features), common);
  if (!f.preview.empty()) {
    // Background: the RGB image when given (same size), else the map in grey.
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(map.width) * map.height * 3);
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(map.width) * map.height);
    cov::Raster back;
    if (!f.background.empty()) {
      back = cov::read_raster(f.background, f.max_pixels);
      cov::refuse_no_data(back, "a background");
      if (back.width != map.width || back.height != map.height || back.channels < 3)
        throw gf::InputError(f.background, "must be an RGB image of the map's size");
    }
    for (int y = 0; y < map.height; ++y)
      for (int x = 0; x < map.width; ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * map.width + x;
        mask[k] = map.at(x, y, 0) >= 0.5f ? 255 : 0;
        for (int c = 0; c < 3; ++c)
          rgb[3 * k + c] = static_cast<std::uint8_t>(std::lround(
              255.0f * std::clamp(back.width ? back.at(x, y, c) : 0.35f + 0.3f * map.at(x, y, 0), 0.0f, 1.0f)));
      }
    out.add(f.preview, cov::render_coverage_preview(rgb, mask, map.width, map.height, style));
  }
  out.commit();
  common.info(std::to_string(regions_total) + " covered regions in " + std::to_string(in.site.lots.size()) + " lots");
}

}  // namespace coverage_infer
