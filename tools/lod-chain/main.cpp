// lod-chain: level-of-detail sets that keep what a person sees (thesis
// 3.7.2): abstract's automatic operators applied level after level
// (lib/lod/chain.h), every level measured against level 0 the way a viewer
// sees it (lib/lod/metrics.h) beside plain decimation to the same triangle
// count (lib/lod/baseline.h). Writes PREFIX-lod0..N and PREFIX.lod.json as
// one set, nothing on failure.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <nlohmann/json.hpp>

#include "abstraction/categories.h"
#include "abstraction/gestalt_groups.h"
#include "abstraction/lasso.h"
#include "core/error.h"
#include "core/output.h"
#include "core/paths.h"
#include "core/tool.h"
#include "gestalt/groups_json.h"
#include "gestalt/intent.h"
#include "gestalt/settings.h"
#include "io/geojson.h"
#include "lod/baseline.h"
#include "lod/chain.h"
#include "lod/countability.h"
#include "lod/metrics.h"
#include "lod/preview.h"
#include "mesh/labels.h"
#include "mesh/read.h"
#include "mesh/read_flags.h"
#include "mesh/write.h"

namespace {

using Json = nlohmann::json;
namespace ab = gf::abstraction;

struct Flags {
  std::string input, groups, output, format = "glb", baseline = "meshopt", labels, category, elements = "auto",
                                     up = "auto", camera, region_box, region_elements, region_lasso,
                                     directions = "auto";
  double step = 0.2, strength = 0.5;
  int levels = 0, views = 32, resolution = 256, threads = 0, coarsen = 5;
  std::size_t target_elements = 0, target_triangles = 0, samples = 50000;
  bool no_metrics = false, preview = false;
  gf::mesh::ReadOptions read;  // --allow-external-uris, --max-elements
};

double r6(double v) { return gf::io::round_to(v, 6); }

// --region-box: level 0's elements whose box centre, in the file's
// coordinates (a y-up file was turned (x, y, z) -> (x, -z, y) when read), lies
// inside the box.
std::vector<bool> region_of_box(const gf::mesh::Model& model, const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(x))
      throw gf::UsageError("--region-box", "expected six finite numbers x0,y0,z0,x1,y1,z1, got '" + text + "'");
    v.push_back(x);
  }
  if (v.size() != 6 || v[0] > v[3] || v[1] > v[4] || v[2] > v[5])
    throw gf::UsageError("--region-box",
                         "expected x0,y0,z0,x1,y1,z1 with x0 <= x1, y0 <= y1, z0 <= z1, got '" + text + "'");
  std::vector<bool> region(model.elements.size(), false);
  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const auto& p = model.elements[i].positions;
    if (p.empty()) continue;
    gf::mesh::Vec3 lo = p[0], hi = p[0];
    for (const auto& q : p)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
    gf::mesh::Vec3 c{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    if (model.up == gf::mesh::Up::y) c = {c[0], c[2], -c[1]};
    region[i] = c[0] >= v[0] && c[0] <= v[3] && c[1] >= v[1] && c[1] <= v[4] && c[2] >= v[2] && c[2] <= v[5];
  }
  return region;
}

// --region-elements: ids or names, comma-separated, or @FILE: a file of them (one per line).
std::vector<bool> region_of_elements(const gf::mesh::Model& model, const std::string& arg) {
  std::vector<std::string> tokens;
  const bool is_file = !arg.empty() && arg[0] == '@';
  std::stringstream in(is_file ? gf::read_file(arg.substr(1)) : arg);
  for (std::string t; std::getline(in, t, is_file ? '\n' : ',');) {
    while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
    while (!t.empty() && t.front() == ' ') t.erase(t.begin());
    if (!t.empty()) tokens.push_back(t);
  }
  const std::string where = is_file ? arg.substr(1) : "--region-elements";
  std::vector<bool> region(model.elements.size(), false);
  for (const std::string& t : tokens) {
    if (t.find_first_not_of("0123456789") == std::string::npos && t.size() < 10) {
      const std::size_t id = std::stoul(t);
      if (id >= model.elements.size())
        throw gf::InputError(where, "element " + t + " does not exist (the model has " +
                                        std::to_string(model.elements.size()) + " elements)");
      region[id] = true;
      continue;
    }
    bool found = false;
    for (std::size_t i = 0; i < model.elements.size(); ++i)
      if (model.elements[i].name == t) region[i] = found = true;
    if (!found) throw gf::InputError(where, "no element is named '" + t + "'");
  }
  return region;
}

// Countability of level 0's window walls in `level` (lod/countability.h); null without window labels.
Json countability_json(const gf::mesh::Model& level, const std::vector<gf::lod::CountGroup>& groups,
                       const gf::abstraction::CategoryRules& rules) {
  if (groups.empty()) return nullptr;
  Json counts = Json::array(), cvs = Json::array();
  int countable = 0;
  for (const auto& g : groups) {
    const gf::lod::Count c = gf::lod::count_in(level, g, rules);
    counts.push_back(c.count);
    cvs.push_back(r6(c.cv));
    countable += c.countable ? 1 : 0;
  }
  return {{"groups", groups.size()}, {"countable", countable}, {"counts", counts}, {"cv", cvs}};
}

// Level 0's box diagonal, metres (the distances' unit; at least 1e-9).
double box_diagonal(const gf::mesh::Model& m) {
  gf::mesh::Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const auto& e : m.elements)
    for (const auto& p : e.positions)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  return std::max(1e-9, std::sqrt(d2));
}

// The camera's own view (--camera): silhouette IoU against level 0 there, framed as the other views.
struct CameraView {
  gf::lod::ViewSet view;  // one direction; no direction without a camera
  std::vector<std::vector<std::uint8_t>> masks0;
};

Json metrics_json(const gf::mesh::Model& level, const gf::mesh::Model& level0, double diagonal,
                  const gf::lod::ViewSet& views, const std::vector<gf::lod::ViewBuffers>& buffers0, std::size_t samples,
                  const std::vector<gf::lod::CountGroup>& count_groups, const gf::abstraction::CategoryRules& rules,
                  const CameraView* camera = nullptr) {
  const gf::lod::Distances d = gf::lod::surface_distances(level0, level, samples);
  const std::vector<gf::lod::ViewBuffers> buffers = gf::lod::view_buffers(level, views);
  std::vector<std::vector<std::uint8_t>> masks0, masks;
  for (const auto& b : buffers0) masks0.push_back(b.hit);
  for (const auto& b : buffers) masks.push_back(b.hit);
  const gf::lod::SilhouetteStats s = gf::lod::silhouette_iou(masks0, masks);
  const gf::lod::BufferStats c = gf::lod::compare_buffers(buffers0, buffers, diagonal);
  return {{"hausdorff_pct", r6(100.0 * d.hausdorff / diagonal)},
          {"mean_pct", r6(100.0 * d.mean / diagonal)},
          {"hausdorff_m", r6(d.hausdorff)},
          {"silhouette", {{"mean", r6(s.mean)}, {"p5", r6(s.p5)}, {"min", r6(s.min)}}},
          {"depth_share", r6(c.depth_share)},
          {"n10", r6(c.n10)},
          {"normal_mean_deg", r6(c.normal_mean_deg)},
          {"edge_f1", r6(c.edge_f1)},
          {"countability", countability_json(level, count_groups, rules)},
          {"camera_silhouette",
           camera && !camera->view.directions.empty()
               ? Json(r6(gf::lod::silhouette_iou(camera->masks0, gf::lod::silhouettes(level, camera->view)).mean))
               : Json(nullptr)}};
}

}  // namespace

// lod-chain summary: one line per model and level from the manifests (for make table).
void print_summary(const std::vector<std::string>& manifests) {
  std::printf("%-28s %5s %8s %9s %8s %8s %8s  %-24s %9s %8s %8s\n", "model", "level", "elements", "triangles",
              "sil.mean", "sil.p5", "haus.%", "baseline", "triangles", "sil.mean", "haus.%");
  for (const std::string& path : manifests) {
    const Json m = gf::io::read_json_file(path);
    std::string name = path.substr(path.find_last_of('/') + 1);
    if (name.size() > 9 && name.substr(name.size() - 9) == ".lod.json") name.resize(name.size() - 9);
    if (name == "lod.json") {  // out/<model>/lod.json (examples/03-lod-sets): the folder names the model
      const std::string dir = path.substr(0, path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/'));
      name = dir.substr(dir.find_last_of('/') + 1);
    }
    if (!m.contains("levels") || !m.at("levels").is_array())
      throw gf::InputError(path, "not a lod-chain manifest (no levels)");
    for (const auto& l : m.at("levels")) {
      const Json& x = l.contains("metrics") ? l.at("metrics") : Json::object();
      const Json& b = l.contains("baseline") ? l.at("baseline") : Json::object();
      auto num = [](const Json& j, const char* a, const char* c = nullptr) {
        const Json* v = j.contains(a) ? &j.at(a) : nullptr;
        if (v && c) v = v->contains(c) ? &v->at(c) : nullptr;
        return v && v->is_number() ? v->get<double>() : NAN;
      };
      std::printf("%-28s %5d %8d %9d %8.3f %8.3f %8.3f  %-24s %9s %8.3f %8.3f\n", name.c_str(), l.value("level", 0),
                  l.value("elements", 0), l.value("triangles", 0), num(x, "silhouette", "mean"),
                  num(x, "silhouette", "p5"), num(x, "hausdorff_pct"), b.value("method", std::string("-")).c_str(),
                  b.contains("triangles") ? std::to_string(b.at("triangles").get<long long>()).c_str() : "-",
                  num(b.contains("metrics") ? b.at("metrics") : Json::object(), "silhouette", "mean"),
                  num(b.contains("metrics") ? b.at("metrics") : Json::object(), "hausdorff_pct"));
    }
  }
}

// lod-chain score LEVEL0 MODEL...: every model against level 0, beside the baseline at its triangle count.
void score_models(const Flags& f, const std::vector<std::string>& paths, gf::CommonOptions& common) {
  if (f.output.empty() || f.output == "-") throw gf::UsageError("-o", "give the scores' file: -o SCORES.json");
  std::vector<gf::PathUse> inputs;
  for (const auto& p : paths) inputs.push_back({"score", p});
  gf::check_paths(inputs, {{"-o", f.output}});
  std::optional<gf::mesh::UpGuess> up_guess;
  const gf::mesh::Model level0 =
      gf::mesh::read_model(paths[0], f.read, gf::mesh::ElementMode::automatic, gf::mesh::parse_up_choice(f.up),
                           gf::mesh::default_weld_tolerance, &up_guess);
  if (up_guess) common.info(gf::mesh::describe_up_guess(*up_guess));
  const std::size_t t0 = gf::lod::triangle_count(level0);
  if (t0 == 0) throw gf::InputError(paths[0], "has no triangles: nothing to score against");
  const double diagonal = box_diagonal(level0);
  const gf::lod::ViewSet views = gf::lod::make_views(level0, f.views, f.resolution, common.seed);
  const std::vector<gf::lod::ViewBuffers> buffers0 = gf::lod::view_buffers(level0, views);
  const gf::abstraction::CategoryRules none;
  Json models = Json::array();
  std::printf("%-32s %8s %9s %8s %8s %8s %8s  %-24s %9s %8s %8s %8s\n", "model", "elements", "triangles", "sil.mean",
              "sil.p5", "haus.%", "n10", "baseline", "triangles", "sil.mean", "haus.%", "n10");
  for (std::size_t i = 0; i < paths.size(); ++i) {
    // Every model in level 0's frame: its up axis, whatever the file's own cues say.
    const gf::mesh::Model m = i == 0 ? level0
                                     : gf::mesh::read_model(paths[i], f.read, gf::mesh::ElementMode::automatic,
                                                            gf::mesh::parse_up_choice(gf::mesh::up_name(level0.up)));
    const std::size_t tris = gf::lod::triangle_count(m);
    const std::string name = paths[i].substr(paths[i].find_last_of('/') + 1);
    Json entry = {{"file", name},
                  {"elements", m.elements.size()},
                  {"triangles", tris},
                  {"metrics", metrics_json(m, level0, diagonal, views, buffers0, f.samples, {}, none)}};
    Json base = nullptr;
    if (i > 0 && f.baseline != "none" && tris > 0 && tris < t0) {
      const gf::lod::BaselineResult b = gf::lod::decimate(
          level0, tris, f.baseline == "meshopt" ? gf::lod::BaselineMethod::meshopt : gf::lod::BaselineMethod::openmesh);
      base = {{"method", b.method},
              {"triangles", b.triangles},
              {"metrics", metrics_json(b.model, level0, diagonal, views, buffers0, f.samples, {}, none)}};
    }
    entry["baseline"] = base;
    const Json& x = entry["metrics"];
    std::printf("%-32s %8zu %9zu %8.3f %8.3f %8.3f %8.3f  %-24s %9s %8.3f %8.3f %8.3f\n", name.c_str(),
                m.elements.size(), tris, x["silhouette"]["mean"].get<double>(), x["silhouette"]["p5"].get<double>(),
                x["hausdorff_pct"].get<double>(), x["n10"].get<double>(),
                base.is_null() ? "-" : base["method"].get<std::string>().c_str(),
                base.is_null() ? "-" : std::to_string(base["triangles"].get<std::size_t>()).c_str(),
                base.is_null() ? NAN : base["metrics"]["silhouette"]["mean"].get<double>(),
                base.is_null() ? NAN : base["metrics"]["hausdorff_pct"].get<double>(),
                base.is_null() ? NAN : base["metrics"]["n10"].get<double>());
    models.push_back(std::move(entry));
  }
  const Json doc = {{"level0", paths[0].substr(paths[0].find_last_of('/') + 1)},
                    {"diagonal_m", r6(diagonal)},
                    {"models", models},
                    {"parameters",
                     {{"views", f.views},
                      {"resolution", f.resolution},
                      {"samples", f.samples},
                      {"baseline", f.baseline},
                      {"up", gf::mesh::up_name(level0.up)}}},
                    {"generator",
                     {{"tool", "lod-chain"},
                      {"version", gf::version_string()},
                      {"args", common.command_line},
                      {"seed", common.seed}}}};
  gf::OutputSet out;
  out.add(f.output, doc.dump(1) + "\n");
  out.commit();
}

int main(int argc, char** argv) {
  Flags f;
  std::vector<std::string> manifests;
  CLI::App* summary = nullptr;
  CLI::App* score = nullptr;
  std::vector<std::string> scored;
  return gf::run_tool(
      "lod-chain",
      "Level-of-detail sets that keep what a person sees (thesis 3.7.2): gestalt-group's groups abstracted\n"
      "by abstract's automatic rules level after level, each level made from the one before, every level\n"
      "measured against level 0 beside plain decimation (meshoptimizer) at the same triangle count.",
      argc, argv,
      [&](CLI::App& app, gf::CommonOptions&) {
        summary = app.add_subcommand("summary",
                                     "Print one line per model and level of lod-chain manifests (PREFIX.lod.json)");
        summary->add_option("manifests", manifests, "Manifests to tabulate")->required();
        score = app.add_subcommand(
            "score",
            "Score models against a level 0 (e.g. hand-made LoDs: 3DBAG's LoD1.2 and LoD1.3 against "
            "its LoD2.2): the metrics of every model, each beside the baseline decimation of level 0 "
            "to its triangle count; -o SCORES.json, --views, --resolution, --samples, --baseline and "
            "--up as for a chain (read in level 0's frame), and a table on standard output");
        score->add_option("models", scored, "LEVEL0 MODEL...: level 0 first")
            ->required()
            ->expected(2, 1 << 20)
            ->check(gf::InputPath);
        score->fallthrough();
        const std::string io = "Input and output";
        app.add_option("-i,--input", f.input, "Model: .obj, .gltf, .glb, .ply, .off (metres)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-g,--groups", f.groups,
                       "Level 0's groups (gestalt-group -o); without it level 0 is grouped here")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-o,--output", f.output, "Prefix: writes PREFIX-lod0.., PREFIX.lod.json")->group(io);
        app.add_flag(
               "--preview", f.preview,
               "Also write PREFIX.lod.png: a contact sheet, one row per level, the chain's model beside the baseline's "
               "at the same triangle count, one camera framed on level 0")
            ->group(io);
        app.add_option("--format", f.format, "Level files")
            ->check(CLI::IsMember({"glb", "obj"}))
            ->capture_default_str()
            ->group(io);
        app.add_option("--elements", f.elements, "Without -g: what an element is (as gestalt-group)")
            ->check(CLI::IsMember({"auto", "nodes", "groups", "components"}))
            ->capture_default_str()
            ->group(io);
        app.add_option(
               "--up", f.up,
               "Without -g: up axis of an OBJ, PLY or OFF file, as gestalt-group (auto: decided from the model, "
               "-v prints the choice); with -g the groups file's; glTF is always y up")
            ->check(CLI::IsMember({"auto", "y", "z"}))
            ->capture_default_str()
            ->group(io);
        gf::mesh::add_max_elements_flag(app, f.read, io, "Refuse models with more elements (as gestalt-group)");
        app.add_option("--labels", f.labels,
                       "CSV with a class label per element (columns group and label, or ifc_class)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option(
               "--category", f.category,
               "Keep what makes the building's category on every level, as abstract --category (thesis ch. 4; "
               "configs/building-categories.json): OFB, MFB, RT, BWS, OFF or IF, its tolerances held to level 0. "
               "Needs window labels")
            ->check(CLI::IsMember({"OFB", "MFB", "RT", "BWS", "OFF", "IF"}))
            ->group(io);
        app.add_option("--camera", f.camera,
                       "JSON camera ({\"position\": [x,y,z], \"target\": [x,y,z]} or {\"direction\": [x,y,z]}, the "
                       "model's frame): every level's dominance from that view only (thesis 3.7.3), so the parts it "
                       "cannot see are abstracted first; level 0 is grouped again unless -g was made with a camera")
            ->check(gf::InputPath)
            ->group(io);
        gf::mesh::add_external_uris_flag(app, f.read, io);
        const std::string rg = "Region (at most one)";
        auto* box = app.add_option("--region-box", f.region_box,
                                   "x0,y0,z0,x1,y1,z1 in the file's coordinates: only elements whose box centre lies "
                                   "inside are abstracted; the rest stays as it is in every level")
                        ->group(rg);
        app.add_option("--region-elements", f.region_elements,
                       "Level 0's elements to abstract: ids or names, comma-separated, or @FILE with one per line; "
                       "the rest stays as it is in every level")
            ->excludes(box)
            ->group(rg);
        app.add_option("--region-lasso", f.region_lasso,
                       "JSON {\"camera\": {...}, \"lasso\": [[x, y], ...]}: a closed polyline in the camera's pixels; "
                       "the parts the camera sees inside it are abstracted, the rest stays as it is in every level "
                       "(lib/abstraction/lasso.h)")
            ->check(gf::InputPath)
            ->excludes(box)
            ->excludes("--region-elements")
            ->group(rg);
        const std::string c = "Chain";
        app.add_option("--step", f.step, "Share of the elements each level removes, in (0, 0.9]")
            ->capture_default_str()
            ->group(c);
        app.add_option("--levels", f.levels, "Levels after level 0 (0 = until a target or a step that removes nothing)")
            ->check(CLI::Range(0, 64))
            ->capture_default_str()
            ->group(c);
        app.add_option("--coarsen", f.coarsen,
                       "Forced steps: times the proximity threshold may double on a level whose groups cannot "
                       "make the step (0 = never; lib/lod/chain.h)")
            ->check(CLI::Range(0, 8))
            ->capture_default_str()
            ->group(c);
        app.add_option("--target-elements", f.target_elements, "Stop at this many elements or fewer")->group(c);
        app.add_option("--target-triangles", f.target_triangles, "Stop at this many triangles or fewer")->group(c);
        app.add_option(
               "--directions", f.directions,
               "Lattice direction of the summaries per level, comma-separated (the last one goes on): auto (the "
               "one with more cells), horizontal, vertical, rows or columns (Fig. 3.20)")
            ->capture_default_str()
            ->group(c);
        app.add_option("--strength", f.strength, "abstract's strength (how many exemplars summaries keep)")
            ->check(CLI::Range(0.0, 1.0))
            ->capture_default_str()
            ->group(c);
        const std::string m = "Metrics";
        app.add_flag("--no-metrics", f.no_metrics, "Skip the metrics and the baseline")->group(m);
        app.add_option("--baseline", f.baseline, "Decimation to compare with at each level's triangle count")
            ->check(CLI::IsMember({"meshopt", "openmesh", "none"}))
            ->capture_default_str()
            ->group(m);
        app.add_option("--views", f.views, "Orthographic views (plus one along each large wall)")
            ->check(CLI::Range(1, 1024))
            ->capture_default_str()
            ->group(m);
        app.add_option("--resolution", f.resolution, "Pixels a side of each view")
            ->check(CLI::Range(16, 4096))
            ->capture_default_str()
            ->group(m);
        app.add_option("--samples", f.samples, "Surface samples per model for the distances")
            ->capture_default_str()
            ->group(m);
        app.add_option("--threads", f.threads, "Worker threads (0 = all cores); the output does not depend on it")
            ->check(CLI::Range(0, 1024))
            ->capture_default_str()
            ->group("Common");
      },
      [&](gf::CommonOptions& common) {
        if (summary->parsed()) return print_summary(manifests);
        if (score->parsed()) return score_models(f, scored, common);
        std::unique_ptr<tbb::global_control> threads;
        if (f.threads > 0)
          threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, f.threads);
        if (f.input.empty() || f.output.empty()) throw gf::UsageError("", "give -i MODEL -o PREFIX");
        if (!(f.step > 0 && f.step <= 0.9)) throw gf::UsageError("--step", "must lie in (0, 0.9]");
        if (f.output == "-") throw gf::UsageError("-o", "a level set cannot go to standard output: give a prefix");
        // Before any work: no file the set may write (any level up to --levels) overwrites an input.
        std::vector<gf::PathUse> set = {{"-o", f.output + ".lod.json"}};
        if (f.preview) set.push_back({"-o", f.output + ".lod.png"});
        for (int k = 0; k <= (f.levels > 0 ? f.levels : 64); ++k)
          set.push_back({"-o", f.output + "-lod" + std::to_string(k) + "." + f.format});
        gf::check_paths({{"-i", f.input},
                         {"-g", f.groups},
                         {"--labels", f.labels},
                         {"--camera", f.camera},
                         {"--region-lasso", f.region_lasso}},
                        set);

        // Level 0 as the groups file says it was read, or as the flags say.
        gf::gestalt::GroupsFile file;
        std::vector<ab::Group> first;
        std::string elements = f.elements, up = f.up;
        if (!f.groups.empty()) {
          file = gf::gestalt::read_groups(f.groups);
          elements = file.parameters.elements, up = file.parameters.up;
        }
        // A groups file holds the axis the model was grouped with, y or z.
        std::optional<gf::mesh::UpGuess> up_guess;
        gf::mesh::Model model = gf::mesh::read_model(
            f.input, f.read, gf::mesh::parse_element_mode(elements == "auto" ? "automatic" : elements),
            gf::mesh::parse_up_choice(up), gf::mesh::default_weld_tolerance, &up_guess);
        if (up_guess) common.info(gf::mesh::describe_up_guess(*up_guess));
        gf::mesh::check_element_count(model, f.read, f.input);
        if (model.elements.size() < 2)
          throw gf::InputError(f.input, "has " + std::to_string(model.elements.size()) +
                                            " element: nothing to abstract (try --elements components)");
        if (!f.groups.empty()) {
          gf::gestalt::check_groups_match_model(file, model, f.groups);
          for (const auto& g : file.groups) first.push_back(ab::group_of_entry(g));
        }
        if (!f.labels.empty()) gf::mesh::apply_labels_csv(model, f.labels);
        const std::size_t n0 = model.elements.size(), t0 = gf::lod::triangle_count(model);
        if (f.target_elements > 0 && f.target_elements >= n0)
          throw gf::UsageError("--target-elements", std::to_string(f.target_elements) + " is not below level 0's " +
                                                        std::to_string(n0) + " elements");
        if (f.target_triangles > 0 && f.target_triangles >= t0)
          throw gf::UsageError("--target-triangles", std::to_string(f.target_triangles) + " is not below level 0's " +
                                                         std::to_string(t0) + " triangles");

        // The region the chain may change, on level 0's elements.
        std::vector<bool> region;
        Json region_json = nullptr;
        if (!f.region_box.empty()) {
          region = region_of_box(model, f.region_box);
          region_json = {{"box", f.region_box}};
        } else if (!f.region_elements.empty()) {
          region = region_of_elements(model, f.region_elements);
          region_json = {{"elements", f.region_elements}};
        } else if (!f.region_lasso.empty()) {
          region = ab::lasso_region(model, ab::parse_lasso(gf::io::read_json_file(f.region_lasso), f.region_lasso));
          region_json = {{"lasso", f.region_lasso.substr(f.region_lasso.find_last_of('/') + 1)}};
        }
        if (!region.empty()) {
          const auto inside = std::count(region.begin(), region.end(), true);
          if (inside == 0)
            throw gf::InputError(!f.region_lasso.empty() ? f.region_lasso
                                 : f.region_box.empty()  ? f.region_elements
                                                         : "--region-box",
                                 "the region selects no element of " + f.input);
          common.info("region: " + std::to_string(inside) + " of " + std::to_string(region.size()) + " elements");
        }

        // View-dependent (3.7.3): the camera decides dominance on every level it groups.
        bool first_grouped = !f.groups.empty();
        gf::gestalt::VisibilityOptions camera;
        if (!f.camera.empty()) {
          gf::gestalt::apply_camera(gf::io::read_json_file(f.camera), f.camera, camera);
          bool same = file.parameters.has_camera;
          for (int k = 0; k < 3; ++k)
            same = same && std::abs(file.parameters.camera[k] - camera.camera_direction[k]) < 1e-6;
          if (first_grouped && !same) {
            common.warn(f.groups, std::string(file.parameters.has_camera ? "grouped from another camera"
                                                                         : "grouped without a camera") +
                                      ": level 0 is grouped again from " + f.camera);
            first_grouped = false;
          }
        }
        const std::string rules_path = gf::config_file("building-categories.json");
        const gf::abstraction::CategoryRules rules =
            gf::abstraction::parse_category_rules(gf::io::read_json_file(rules_path), rules_path);
        gf::lod::ChainOptions o;
        if (!f.category.empty()) {
          const bool labelled = std::any_of(model.elements.begin(), model.elements.end(),
                                            [&](const auto& e) { return ab::part_class(rules, e.label) == "window"; });
          if (!labelled)
            throw gf::InputError(
                f.input, "--category " + f.category +
                             " needs window labels: give --labels CSV (columns group, label) or glTF extras.label");
          o.rules = &rules;
          o.category = &rules.categories.at(f.category);
        }
        o.step = f.step;
        o.levels = f.levels;
        o.target_elements = f.target_elements;
        o.target_triangles = f.target_triangles;
        o.strength = f.strength;
        o.coarsen = f.coarsen;
        o.grouping = f.groups.empty() ? gf::gestalt::GroupingOptions{} : gf::gestalt::grouping_options_of(file);
        o.region = region;
        if (first_grouped) o.first_hidden = ab::hidden_of(file);
        {
          std::stringstream list(f.directions);
          for (std::string d; std::getline(list, d, ',');) {
            ab::AbstractOptions::Direction dir{};
            if (!ab::parse_summary_preference(d, dir))
              throw gf::UsageError("--directions",
                                   "expected auto, horizontal, vertical, rows or columns, got '" + d + "'");
            o.directions.push_back(dir);
          }
          if (o.directions.empty()) throw gf::UsageError("--directions", "give at least one direction");
        }
        o.grouping.seed = f.groups.empty() ? common.seed : o.grouping.seed;
        if (!f.camera.empty()) {
          o.grouping.settings.visibility.has_camera = true;
          for (int k = 0; k < 3; ++k) o.grouping.settings.visibility.camera_direction[k] = camera.camera_direction[k];
        }
        gf::Progress progress(common.progress_mode());
        const gf::lod::Chain chain = gf::lod::build_chain(model, first, first_grouped, o, progress);

        // Metrics against level 0, ours and the baseline's at the same triangle count.
        const gf::mesh::Model& level0 = chain.levels.front().model;
        const double diagonal = box_diagonal(level0);
        gf::lod::ViewSet views;
        std::vector<gf::lod::ViewBuffers> masks0;
        std::vector<gf::lod::CountGroup> count_groups;
        if (!f.no_metrics) {
          views = gf::lod::make_views(level0, f.views, f.resolution, common.seed);
          masks0 = gf::lod::view_buffers(level0, views);
          count_groups = gf::lod::count_groups(level0, rules);
        }
        CameraView camera_view;
        if (!f.no_metrics && o.grouping.settings.visibility.has_camera) {
          camera_view.view = views;
          const auto& d = o.grouping.settings.visibility.camera_direction;
          camera_view.view.directions = {{d[0], d[1], d[2]}};
          camera_view.masks0 = gf::lod::silhouettes(level0, camera_view.view);
        }

        gf::OutputSet outputs;
        const std::string generator = "gestalt-forest lod-chain " + std::string(gf::version_string());
        Json levels = Json::array();
        std::vector<gf::mesh::Model> baselines(chain.levels.size());  // for the contact sheet
        std::vector<bool> has_baseline(chain.levels.size(), false);
        for (std::size_t k = 0; k < chain.levels.size(); ++k) {
          const gf::lod::Level& L = chain.levels[k];
          const std::string file_name = f.output + "-lod" + std::to_string(k) + "." + f.format;
          const std::string bytes = f.format == "glb" ? gf::mesh::write_glb(L.model, generator, L.extras)
                                                      : gf::mesh::write_obj(L.model, {model.up, "", ""});
          outputs.add(file_name, bytes);
          std::size_t vertices = 0;
          for (const auto& e : L.model.elements) vertices += e.positions.size();
          std::map<std::string, int> ops;
          for (const auto& op : L.operations)
            if (op.op != "none") ++ops[op.op];
          const std::size_t tris = gf::lod::triangle_count(L.model);
          Json level = {{"level", k},
                        {"file", file_name.substr(file_name.find_last_of('/') + 1)},
                        {"elements", L.model.elements.size()},
                        {"triangles", tris},
                        {"vertices", vertices},
                        {"bytes", bytes.size()},
                        {"operations", ops},
                        {"groups", L.groups}};
          if (k > 0) level["proximity_scale"] = L.proximity_scale;
          if (!f.category.empty() && k > 0) level["category_notes"] = L.category_notes;
          if (!f.no_metrics) {
            const Json ours =
                metrics_json(L.model, level0, diagonal, views, masks0, f.samples, count_groups, rules, &camera_view);
            level["metrics"] = ours;
            level["geometric_error"] = ours["hausdorff_m"];
            if (f.baseline != "none" && k > 0) {
              const gf::lod::BaselineResult b = gf::lod::decimate(
                  level0, tris,
                  f.baseline == "meshopt" ? gf::lod::BaselineMethod::meshopt : gf::lod::BaselineMethod::openmesh);
              level["baseline"] = {{"method", b.method},
                                   {"triangles", b.triangles},
                                   {"metrics", metrics_json(b.model, level0, diagonal, views, masks0, f.samples,
                                                            count_groups, rules, &camera_view)}};
              if (f.preview) baselines[k] = b.model, has_baseline[k] = true;
            }
          }
          common.info("level " + std::to_string(k) + ": " + std::to_string(L.model.elements.size()) + " elements, " +
                      std::to_string(tris) + " triangles");
          levels.push_back(level);
        }
        if (f.preview) {
          // Without metrics the baseline is made for the sheet alone.
          std::vector<const gf::mesh::Model*> ours, theirs;
          for (std::size_t k = 0; k < chain.levels.size(); ++k) {
            if (!has_baseline[k] && k > 0 && f.baseline != "none") {
              baselines[k] = gf::lod::decimate(level0, gf::lod::triangle_count(chain.levels[k].model),
                                               f.baseline == "meshopt" ? gf::lod::BaselineMethod::meshopt
                                                                       : gf::lod::BaselineMethod::openmesh)
                                 .model;
              has_baseline[k] = true;
            }
            ours.push_back(&chain.levels[k].model);
            theirs.push_back(has_baseline[k] ? &baselines[k] : nullptr);
          }
          outputs.add(f.output + ".lod.png", gf::lod::contact_sheet_png(ours, theirs));
        }
        const Json manifest = {
            {"preview", f.preview ? Json(f.output.substr(f.output.find_last_of('/') + 1) + ".lod.png") : Json(nullptr)},
            {"levels", levels},
            {"stop", chain.stop},
            {"diagonal_m", r6(diagonal)},
            {"parameters",
             {{"step", f.step},
              {"levels", f.levels},
              {"coarsen", f.coarsen},
              {"target_elements", f.target_elements},
              {"target_triangles", f.target_triangles},
              {"strength", f.strength},
              {"baseline", f.no_metrics ? "none" : f.baseline},
              {"views", f.views},
              {"resolution", f.resolution},
              {"samples", f.samples},
              {"metrics", !f.no_metrics},
              {"groups", f.groups},
              {"region", region_json},
              {"category", f.category.empty() ? Json(nullptr) : Json(f.category)},
              {"directions", f.directions},
              {"camera", !o.grouping.settings.visibility.has_camera
                             ? Json(nullptr)
                             : Json::array({r6(o.grouping.settings.visibility.camera_direction[0]),
                                            r6(o.grouping.settings.visibility.camera_direction[1]),
                                            r6(o.grouping.settings.visibility.camera_direction[2])})}}},
            {"generator",
             {{"tool", "lod-chain"},
              {"version", gf::version_string()},
              {"args", common.command_line},
              {"seed", common.seed}}}};
        // Indented, sorted keys, the generator (the command line) alone on one line.
        Json body = manifest;
        body.erase("generator");
        const std::string text =
            "{\n \"generator\": " + manifest["generator"].dump() + "," + body.dump(1).substr(1) + "\n";
        outputs.add(f.output + ".lod.json", text);
        outputs.commit();
        common.info(std::to_string(chain.levels.size()) + " levels, stopped by " + chain.stop);
      },
      /*presets=*/false);
}
