// abstract: simplifies a grouped model the way an artist would (thesis 3.5,
// 3.7): the groups of gestalt-group replaced by embracing shapes, fewer
// exemplars or a bas-relief plate (lib/abstraction/abstract.h). Reads the
// model as the groups file says it was read, checks that the file belongs to
// it, and writes the new model (GLB or OBJ), a JSON report of every
// operation and optionally a before/after picture.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <nlohmann/json.hpp>

#include "abstraction/abstract.h"
#include "abstraction/categories.h"
#include "abstraction/gestalt_groups.h"
#include "abstraction/outside.h"
#include "abstraction/preview.h"
#include "abstraction/printing.h"
#include "abstraction/sketch.h"
#include "abstraction/transfer.h"
#include "core/error.h"
#include "core/output.h"
#include "core/paths.h"
#include "core/rng.h"
#include "core/tool.h"
#include "gestalt/groups_json.h"
#include "gestalt/intent.h"
#include "gestalt/proximity.h"
#include "io/geojson.h"
#include "mesh/descriptors.h"
#include "mesh/labels.h"
#include "mesh/read.h"
#include "mesh/read_flags.h"
#include "mesh/write.h"

namespace {

namespace ab = gf::abstraction;
using Json = nlohmann::json;

struct Flags {
  std::string input, groups, output, report, preview, labels;
  std::vector<std::string> ops;
  double strength = 0.5;
  int threads = 0;
  bool transfer = false;
  double print_scale = 0, min_feature_mm = 0;
  bool watertight = false;
  gf::mesh::ReadOptions read;  // --allow-external-uris
  CLI::Option* min_feature_opt = nullptr;
  std::string category, strokes;
  int alternatives = 0;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return lower(path.substr(dot + 1));
}

// GROUP:OP[:k=N][,dir=rows|columns][,depth=D] (':' or ',' between the options).
ab::OperationRequest parse_op(const std::string& text) {
  const std::string where = "--op " + text;
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0) throw gf::UsageError(where, "give GROUP:OP, e.g. 3:summary:k=4");
  ab::OperationRequest q;
  try {
    std::size_t used = 0;
    const long id = std::stol(text.substr(0, colon), &used);
    if (used != colon || id < 0 || id > static_cast<long>(UINT32_MAX)) throw std::invalid_argument("group");
    q.group = static_cast<std::uint32_t>(id);
  } catch (const std::exception&) {
    throw gf::UsageError(where, "'" + text.substr(0, colon) + "' is not a group id");
  }
  std::string rest = text.substr(colon + 1);
  std::replace(rest.begin(), rest.end(), ',', ':');
  std::vector<std::string> parts;
  for (std::size_t b = 0; b <= rest.size();) {
    const std::size_t e = std::min(rest.find(':', b), rest.size());
    parts.push_back(rest.substr(b, e - b));
    b = e + 1;
  }
  if (!ab::parse_operator(parts[0], q.op))
    throw gf::UsageError(where,
                         "unknown operator '" + parts[0] + "' (embrace, box, aabb, obb, hull, wrap, summary, relief)");
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const auto eq = parts[i].find('=');
    const std::string key = parts[i].substr(0, eq), value = eq == std::string::npos ? "" : parts[i].substr(eq + 1);
    try {
      if (key == "k" && q.op == ab::Operator::summary) {
        std::size_t used = 0;
        q.k = std::stoi(value, &used);
        if (used != value.size() || q.k < 1) throw std::invalid_argument("k");
      } else if (key == "dir" && q.op == ab::Operator::summary) {
        if (value == "rows")
          q.direction = ab::SummaryDirection::rows;
        else if (value == "columns")
          q.direction = ab::SummaryDirection::columns;
        else if (value == "auto")
          q.direction = ab::SummaryDirection::automatic;
        else
          throw std::invalid_argument("dir");
      } else if (key == "depth" && q.op == ab::Operator::relief) {
        std::size_t used = 0;
        q.depth = std::stod(value, &used);
        if (used != value.size() || !(q.depth > 0)) throw std::invalid_argument("depth");
      } else {
        throw gf::UsageError(where, "'" + key + "' is not an option of " + parts[0] +
                                        " (summary: k=N, dir=rows|columns; relief: depth=METRES)");
      }
    } catch (const gf::UsageError&) {
      throw;
    } catch (const std::exception&) {
      throw gf::UsageError(where, "bad value '" + value + "' for " + key);
    }
  }
  return q;
}

// Indented, sorted keys, with the generator object (which holds the command
// line) alone on one line, so golden comparisons can drop it.
std::string dump_report(Json doc) {
  const Json generator = doc["generator"];
  doc.erase("generator");
  std::string body = doc.dump(1);
  return "{\n \"generator\": " + generator.dump() + (doc.empty() ? "" : ",") + body.substr(1) + "\n";
}

std::size_t triangles(const gf::mesh::Model& m) {
  std::size_t t = 0;
  for (const auto& e : m.elements) t += e.triangle_count();
  return t;
}

Json names_of(const gf::mesh::Model& m, const std::vector<std::uint32_t>& ids) {
  Json out = Json::array();
  for (const std::uint32_t id : ids) out.push_back(m.elements.at(id).name);
  return out;
}

// --transfer: for each request, the configurations like its group (outside
// every group asked for and every match taken before) become groups of
// their own with the same request. The proximity graph is rebuilt as
// gestalt-group built it (the file's k, samples and seed).
void transfer_requests(const gf::mesh::Model& model, const gf::gestalt::GroupsFile& file, std::vector<ab::Group>& list,
                       std::vector<ab::OperationRequest>& requests, const gf::CommonOptions& common) {
  gf::gestalt::ProximityOptions po;
  std::uint64_t seed = 1;
  try {
    const Json& p = file.raw.at("parameters");
    po.k = p.value("k", po.k);
    po.samples = p.value("proximity_samples", po.samples);
    seed = file.raw.contains("generator") ? file.raw.at("generator").value("seed", std::uint64_t{1}) : 1;
  } catch (const nlohmann::json::exception& e) {
    throw gf::InputError("groups file", std::string("parameters or generator malformed: ") + e.what());
  }
  gf::Rng rng(seed);
  const auto descriptors = gf::mesh::describe_all(model, rng);
  const auto edges = gf::gestalt::proximity_graph(model, descriptors, po, rng);
  ab::TransferOptions to;
  to.t_s = file.parameters.t_s > 0 ? file.parameters.t_s : to.t_s;
  to.t_l = file.parameters.t_l > 0 ? file.parameters.t_l : to.t_l;
  to.t_angle = file.parameters.t_angle > 0 ? file.parameters.t_angle : to.t_angle;
  std::vector<std::uint32_t> exclude;
  for (const auto& q : requests)
    exclude.insert(exclude.end(), list[q.group].elements.begin(), list[q.group].elements.end());
  const std::size_t asked = requests.size();
  for (std::size_t r = 0; r < asked; ++r) {
    const ab::Group g = list[requests[r].group];
    const auto matches = ab::like_configurations(descriptors, edges, g.elements, exclude, to);
    common.info(g.display_name() + ": " + std::to_string(matches.size()) + " like configurations");
    for (std::size_t j = 0; j < matches.size(); ++j) {
      exclude.insert(exclude.end(), matches[j].elements.begin(), matches[j].elements.end());
      ab::OperationRequest q = requests[r];
      q.group = static_cast<std::uint32_t>(list.size());
      list.push_back(ab::transferred_group(g, g.elements, matches[j], j + 1));
      requests.push_back(q);
    }
  }
}

// OUT.glb -> OUT.alt<k>.glb
std::string alternative_path(const std::string& output, std::size_t k) {
  const auto dot = output.find_last_of('.');
  return output.substr(0, dot) + ".alt" + std::to_string(k) + output.substr(dot);
}

// --strokes: the group the sketch means and its operation become a request.
// A candidate that is not a final group is made to win the cut (eq. 3.9) on
// the grouping rebuilt in memory; the final groups are then the second
// cut's. Returns the report's "sketch" object.
Json sketch_request(const gf::mesh::Model& model, const gf::gestalt::GroupsFile& file, const Flags& f,
                    std::vector<ab::Group>& list, std::vector<ab::OperationRequest>& requests, gf::Progress& progress,
                    std::vector<ab::OperationRequest>& gallery) {
  const ab::Sketch sketch = ab::parse_sketch(gf::io::read_json_file(f.strokes), f.strokes);
  std::vector<ab::Group> choices = list;
  std::vector<std::int32_t> candidate_of(list.size(), -1);
  for (const auto& c : file.candidates) {
    if (std::any_of(list.begin(), list.end(), [&](const ab::Group& g) { return g.elements == c.elements; })) continue;
    ab::Group g = ab::group_of_entry(c);
    g.name = "candidate-" + std::to_string(c.id);
    choices.push_back(g);
    candidate_of.push_back(static_cast<std::int32_t>(c.id));
  }
  ab::SketchIntent intent;
  try {
    intent = ab::interpret_sketch(model, choices, sketch, static_cast<std::size_t>(f.alternatives));
  } catch (const gf::InputError& e) {
    if (!e.where().empty()) throw;
    throw gf::InputError(f.strokes, e.what());
  }
  Json doc = {{"reason", intent.reason},
              {"group", choices[intent.group].display_name()},
              {"operator", ab::operator_name(intent.request.op)}};
  Json sets = Json::array(), ranking = Json::array();
  for (const auto& s : intent.sets) sets.push_back({{"strokes", s.strokes}, {"kind", ab::stroke_kind_name(s.kind)}});
  for (std::size_t i = 0; i < intent.ranking.size() && i <= std::max<std::size_t>(5, f.alternatives); ++i) {
    const auto& m = intent.ranking[i];
    ranking.push_back({{"group", choices[m.group].display_name()},
                       {"precision", gf::io::round_to(m.precision, 6)},
                       {"recall", gf::io::round_to(m.recall, 6)},
                       {"f1", gf::io::round_to(m.f1, 6)}});
  }
  doc["sets"] = sets;
  doc["ranking"] = ranking;
  // The runners-up that are final groups get a model of their own (Fig. 3.9's gallery).
  Json alternatives = Json::array();
  for (const auto& alt : intent.alternatives) {
    Json a = {{"group", choices[alt.group].display_name()},
              {"operator", ab::operator_name(alt.request.op)},
              {"reason", alt.reason}};
    if (candidate_of[alt.group] < 0) {
      a["model"] = alternative_path(f.output, gallery.size() + 1);
      gallery.push_back(alt.request);
    } else {
      a["model"] = nullptr;  // a candidate would change the final groups: draw around it alone to see it
    }
    alternatives.push_back(a);
  }
  doc["alternatives"] = alternatives;
  ab::OperationRequest q = intent.request;
  if (candidate_of[intent.group] < 0) {
    for (const auto& r : requests)
      if (r.group == intent.group)
        throw gf::UsageError("--op",
                             "the strokes and --op name the same group (" + choices[intent.group].display_name() + ")");
    requests.push_back(q);
    return doc;
  }
  // A candidate: make it win the cut again (eq. 3.9). The final groups
  // change, so the runners-up get no models of their own.
  gallery.clear();
  for (auto& a : doc["alternatives"]) a["model"] = nullptr;
  if (!requests.empty())
    throw gf::UsageError("--op",
                         "the strokes pick a candidate that is not a final group, which changes the final groups: "
                         "give --op in a second run");
  const auto c = static_cast<std::uint32_t>(candidate_of[intent.group]);
  const gf::gestalt::Grouping grouping =
      gf::gestalt::group_model(model, gf::gestalt::grouping_options_of(file), progress);
  if (grouping.candidates.size() != file.candidates.size() ||
      grouping.candidates[c].elements != file.candidates[c].elements)
    throw gf::InputError(f.groups,
                         "the grouping cannot be rebuilt as the file was made (other descriptor weights?): "
                         "group the model again with gestalt-group");
  const gf::gestalt::Favoured won = gf::gestalt::favour_candidate(grouping.energy, grouping.labeling, c);
  doc["recut"] = {{"candidate", c}, {"members", won.members}, {"members_won", won.members_won}, {"won", won.won}};
  if (!won.won)
    throw gf::InputError(f.strokes, "the sketched candidate-" + std::to_string(c) +
                                        " still loses the cut: " + std::to_string(won.members_won) + " of its " +
                                        std::to_string(won.members) + " members take it");
  list = ab::groups_of(grouping, &won.groups);
  for (std::size_t i = 0; i < won.groups.size(); ++i)
    if (won.groups[i].candidate == c) q.group = static_cast<std::uint32_t>(i);
  requests.push_back(q);
  return doc;
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  return gf::run_tool(
      "abstract",
      "Simplifies a model grouped by gestalt-group the way an artist would (thesis 3.5): each group replaced\n"
      "by an embracing shape (box, hull, alpha wrap), fewer exemplars of a regular group, or a bas-relief plate.\n"
      "Without --op every final group is abstracted automatically, the hidden ones first and harder.",
      argc, argv,
      [&](CLI::App& app, gf::CommonOptions&) {
        const std::string io = "Input and output";
        app.add_option("-i,--input", f.input, "The model gestalt-group grouped (.obj, .gltf, .glb, .ply, .off)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-g,--groups", f.groups, "Its groups file (gestalt-group -o); says how the model is read")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-o,--output", f.output, "The abstracted model: .glb or .obj")->check(gf::OutputPath)->group(io);
        app.add_option("--report", f.report,
                       "Also write a JSON report: every operation, why, and triangles before and after")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--preview", f.preview,
                       "Also write a PNG: the model before (groups coloured) and after, side by side")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--labels", f.labels,
                       "CSV with a class label per element (columns group and label, or ifc_class); glTF extras.label "
                       "is read anyway. New parts take their members' most common label")
            ->check(gf::InputPath)
            ->group(io);
        gf::mesh::add_external_uris_flag(app, f.read, io);
        const std::string m = "Intent";
        app.add_option("--strength", f.strength,
                       "How far the automatic abstraction goes, 0 (nothing) to 1: summaries keep "
                       "k = max(2, round(n (1 - strength (1 - dominance / 2)))) exemplars")
            ->check(CLI::Range(0.0, 1.0))
            ->capture_default_str()
            ->group(m);
        app.add_option("--op", f.ops,
                       "GROUP:OP[:k=N,dir=rows|columns,depth=D], repeatable: abstract only these final groups. OP is "
                       "embrace (automatic shape), box (upright), aabb, obb, hull, wrap, summary (regularity groups) "
                       "or relief (groups on a plane)")
            ->group(m);
        app.add_flag("--transfer", f.transfer,
                     "Also give each --op's operation to every configuration like its group elsewhere in the model "
                     "(subgraph matching on the proximity graph, confirmed by a rigid fit; thesis 3.5.2)")
            ->group(m);
        app.add_option(
               "--strokes", f.strokes,
               "JSON sketch: a camera and 2D strokes over its image ({\"camera\": {...}, \"strokes\": [{\"points\": "
               "[[x,y],...], \"t\": [s,...]}]}): the group they mean (best F1 of projected areas) and the operation "
               "their shape asks for (thesis 3.5.2-3.5.3); a candidate that lost the cut is made to win it (eq. 3.9)")
            ->check(gf::InputPath)
            ->group(m);
        app.add_option(
               "--alternatives", f.alternatives,
               "With --strokes: also abstract those of the N runners-up that are final groups (Fig. 3.9's gallery) "
               "as the strokes would ask, each alone, written as OUT.alt<k>.<ext> (no --category, printing or "
               "transfer); the report ranks at least 5")
            ->check(CLI::Range(0, 1000))
            ->capture_default_str()
            ->group(m);
        app.add_option(
               "--category", f.category,
               "Keep what makes the building's category (thesis ch. 4; rules in configs/building-categories.json): "
               "OFB, MFB, RT, BWS, OFF or IF. Needs window labels (--labels or glTF extras.label)")
            ->check(CLI::IsMember({"OFB", "MFB", "RT", "BWS", "OFF", "IF"}))
            ->group(m);
        const std::string pr = "3D printing";
        app.add_option(
               "--print-scale", f.print_scale,
               "Print at 1:N: parts thinner than the minimum feature (p5 of inward ray lengths) that an operation "
               "made or that are in no group are thickened (sheets extruded, thin solids stretched up to 3 x, "
               "the rest wrapped; not with --watertight, which wraps the whole); the report lists them and every "
               "part still too thin")
            ->check(CLI::Range(1e-6, 1e9))
            ->group(pr);
        f.min_feature_opt =
            app.add_option("--min-feature", f.min_feature_mm,
                           "Smallest feature the printer makes, millimetres on the print (0.8 with --print-scale)")
                ->check(CLI::Range(1e-6, 1e6))
                ->group(pr);
        app.add_flag(
               "--watertight", f.watertight,
               "Write the result as one closed solid: CGAL's alpha wrap at alpha = the minimum feature (else 1/200 "
               "of the diagonal), offset alpha/2; written only if closed, 2-manifold, outward, free of "
               "self-intersections, with volume and at least 0.9 x the minimum feature thick")
            ->group(pr);
        app.add_option("--threads", f.threads, "Worker threads (0 = all cores); the output does not depend on it")
            ->check(CLI::Range(0, 1024))
            ->capture_default_str()
            ->group("Common");
      },
      [&](gf::CommonOptions& common) {
        std::unique_ptr<tbb::global_control> threads;
        if (f.threads > 0)
          threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, f.threads);
        using clock = std::chrono::steady_clock;
        const auto t0 = clock::now();
        if (f.input.empty() || f.groups.empty() || f.output.empty())
          throw gf::UsageError("", "give -i MODEL -g GROUPS.json -o OUT.glb|OUT.obj");
        const std::string ext = extension(f.output);
        if (ext != "glb" && ext != "obj")
          throw gf::UsageError(f.output, "unknown output extension '." + ext + "': write .glb or .obj");
        std::vector<ab::OperationRequest> requests;
        for (const std::string& op : f.ops) requests.push_back(parse_op(op));
        for (std::size_t i = 0; i < requests.size(); ++i)
          for (std::size_t j = 0; j < i; ++j)
            if (requests[i].group == requests[j].group)
              throw gf::UsageError("--op", "group " + std::to_string(requests[i].group) + " is named twice");

        if (f.transfer && requests.empty())
          throw gf::UsageError("--transfer", "give the operation to transfer with --op");
        if (f.alternatives > 0 && f.strokes.empty())
          throw gf::UsageError("--alternatives", "the runners-up are the sketch's: give --strokes");
        {  // Two outputs on one path would overwrite each other.
          std::vector<std::string> paths{f.output};
          if (!f.report.empty()) paths.push_back(f.report);
          if (!f.preview.empty()) paths.push_back(f.preview);
          for (int k = 1; k <= f.alternatives; ++k)
            paths.push_back(alternative_path(f.output, static_cast<std::size_t>(k)));
          std::sort(paths.begin(), paths.end());
          const auto dup = std::adjacent_find(paths.begin(), paths.end());
          if (dup != paths.end()) throw gf::UsageError(*dup, "is named for two outputs");
        }
        if (f.min_feature_opt->count() && !(f.print_scale > 0))
          throw gf::UsageError("--min-feature", "give the print scale with --print-scale N (1:N)");
        const double min_feature =
            f.print_scale > 0 ? ab::model_length(f.min_feature_opt->count() ? f.min_feature_mm : 0.8, f.print_scale)
                              : 0.0;
        const gf::gestalt::GroupsFile groups = gf::gestalt::read_groups(f.groups);
        const auto mode = gf::mesh::parse_element_mode(
            groups.parameters.elements == "auto" ? "automatic" : groups.parameters.elements);
        gf::mesh::Model model =
            gf::mesh::read_model(f.input, f.read, mode, gf::mesh::parse_up_choice(groups.parameters.up));
        gf::gestalt::check_groups_match_model(groups, model, f.groups);
        if (!f.labels.empty()) gf::mesh::apply_labels_csv(model, f.labels);
        for (const auto& e : model.elements)
          if (e.triangles.empty()) common.warn(f.input, "element '" + e.name + "' has no area");
        for (const auto& q : requests)
          if (q.group >= groups.groups.size())
            throw gf::InputError(f.groups, "--op names group " + std::to_string(q.group) + ", but the file has " +
                                               std::to_string(groups.groups.size()) + " final groups");
        const auto t_read = clock::now();

        std::vector<ab::Group> list;
        for (const auto& g : groups.groups) list.push_back(ab::group_of_entry(g));
        Json sketch_doc = nullptr;
        std::vector<ab::OperationRequest> gallery;  // the sketch's runners-up, one model each
        if (!f.strokes.empty()) {
          gf::Progress progress(common.progress_mode());
          sketch_doc = sketch_request(model, groups, f, list, requests, progress, gallery);
        }
        if (f.transfer) transfer_requests(model, groups, list, requests, common);
        const std::string rules_path = gf::config_file("building-categories.json");
        const ab::CategoryRules rules = ab::parse_category_rules(gf::io::read_json_file(rules_path), rules_path);
        const bool labelled = std::any_of(model.elements.begin(), model.elements.end(),
                                          [&](const auto& e) { return ab::part_class(rules, e.label) == "window"; });
        if (!f.category.empty() && !labelled)
          throw gf::InputError(
              f.input, "--category " + f.category +
                           " needs window labels: give --labels CSV (columns group, label) or glTF extras.label");
        ab::AbstractOptions options;
        options.strength = f.strength;
        options.hidden = ab::hidden_of(groups);
        ab::AbstractResult result;
        std::vector<std::string> category_notes;
        try {
          if (f.category.empty()) {
            options.requests = requests;
            result = ab::abstract_model(model, list, options);
          } else {
            const ab::CategoryRule& rule = rules.categories.at(f.category);
            const std::vector<ab::Group> allowed = ab::constrain_groups(model, list, rules, rule, category_notes);
            // Requests follow their group into its constrained parts.
            for (const auto& q : requests)
              for (std::uint32_t i = 0; i < allowed.size(); ++i)
                if (allowed[i].id == list[q.group].id &&
                    allowed[i].transferred_from == list[q.group].transferred_from &&
                    allowed[i].display_name().rfind(list[q.group].display_name(), 0) == 0) {
                  ab::OperationRequest part = q;
                  part.group = i;
                  options.requests.push_back(part);
                }
            if (!requests.empty() && options.requests.empty()) {
              category_notes.push_back("every asked group is kept whole by the category");
              options.strength = 0;  // nothing asked is left: the model as it is
            }
            result = ab::abstract_in_category(model, allowed, options, rules, rule, category_notes);
          }
        } catch (const gf::InputError& e) {
          if (!e.where().empty()) throw;
          throw gf::InputError(f.groups, e.what());
        }
        for (const auto& n : category_notes) common.info("category " + f.category + ": " + n);
        // Each element's group as abstracted (a sketch may have cut again): for the preview and printing.
        std::vector<std::int32_t> group_of(model.elements.size(), -1);
        for (std::size_t g = 0; g < list.size(); ++g)
          for (const std::uint32_t e : list[g].elements)
            if (group_of[e] < 0) group_of[e] = static_cast<std::int32_t>(g);
        const Json features_doc = labelled ? Json{{"before", ab::features(model, rules).to_json()},
                                                  {"after", ab::features(result.model, rules).to_json()}}
                                           : Json(nullptr);
        const auto t_abstract = clock::now();
        for (const auto& op : result.operations)
          for (const auto& w : op.warnings) common.warn(f.groups, "group " + std::to_string(op.group) + ": " + w);

        // Printing: thin parts, and the watertight solid.
        Json print = nullptr;
        if (f.print_scale > 0 || f.watertight) {
          print = Json::object();
          if (f.print_scale > 0) {
            // Thin parts made printable (3.7.1): what an operation made, and parts in no group.
            Json thickened = Json::array();
            if (!f.watertight) {
              const ab::FrontOf front = ab::sky_side(result.model);
              for (std::size_t i = 0; i < result.model.elements.size(); ++i) {
                gf::mesh::Element& e = result.model.elements[i];
                const bool alone = result.made_by[i] == -1 && e.id < group_of.size() && group_of[e.id] < 0;
                if (result.made_by[i] < 0 && !alone) continue;
                const std::string how = ab::thicken(e, min_feature, front);
                if (!how.empty()) thickened.push_back({{"part", e.name}, {"how", how}});
              }
            }
            print["thickened"] = thickened;
            Json thin = Json::array();
            for (const auto& e : result.model.elements)
              if (ab::part_thickness(e) < (1 - 1e-6) * min_feature)
                thin.push_back(e.name);  // extruded: exactly the minimum
            print["scale"] = f.print_scale;
            print["min_feature_mm"] = f.min_feature_opt->count() ? f.min_feature_mm : 0.8;
            print["min_feature_m"] = gf::io::round_to(min_feature, 6);
            print["thinner_parts"] = thin;
          }
          if (f.watertight) {
            ab::Watertight w;
            try {
              w = ab::watertight(result.model, min_feature);
            } catch (const gf::InputError& e) {
              if (!e.where().empty()) throw;
              throw gf::InputError(f.output, e.what());
            }
            const ab::PrintCheck c = ab::check_print(w.mesh, min_feature);
            print["watertight"] = {{"alpha", gf::io::round_to(w.alpha, 6)},
                                   {"offset", gf::io::round_to(w.offset, 6)},
                                   {"triangles", w.mesh.triangle_count()},
                                   {"closed", c.mesh.closed},
                                   {"manifold", c.mesh.manifold},
                                   {"outward", c.mesh.outward},
                                   {"self_intersecting", c.mesh.self_intersecting},
                                   {"volume", gf::io::round_to(c.mesh.volume, 6)},
                                   {"thickness", gf::io::round_to(c.thickness, 6)},
                                   {"passed", c.passed}};
            if (!c.passed) throw gf::InputError(f.output, "the watertight result cannot be printed: " + c.failure);
            gf::mesh::Element solid;
            solid.name = "watertight";
            solid.positions = w.mesh.positions;
            solid.triangles = w.mesh.triangles;
            result.model.elements.assign(1, solid);
            result.made_by.assign(1, -1);
            result.extras.assign(1, Json{{"operation", "watertight"}});
          }
        }

        gf::OutputSet outputs;
        const std::string generator = "gestalt-forest abstract " + std::string(gf::version_string());
        for (std::size_t k = 0; k < gallery.size(); ++k) {
          if (gallery[k].group >= list.size()) continue;
          ab::AbstractOptions alt;
          alt.strength = f.strength;
          alt.hidden = options.hidden;
          alt.requests = {gallery[k]};
          const ab::AbstractResult r = ab::abstract_model(model, list, alt);
          outputs.add(alternative_path(f.output, k + 1), ext == "glb"
                                                             ? gf::mesh::write_glb(r.model, generator, r.extras)
                                                             : gf::mesh::write_obj(r.model, {model.up, "", ""}));
        }
        if (ext == "glb")
          outputs.add(f.output, gf::mesh::write_glb(result.model, generator, result.extras));
        else
          outputs.add(f.output, gf::mesh::write_obj(result.model, {model.up, "", ""}));
        if (!f.report.empty()) {
          Json ops = Json::array();
          for (const auto& op : result.operations) {
            Json hosts = names_of(model, op.hosts);
            Json entry = {{"group", op.group},
                          {"group_name", op.group_name},
                          {"group_type", op.group_type},
                          {"operator", op.op},
                          {"parameters", op.parameters},
                          {"reason", op.reason},
                          {"sources", names_of(model, op.sources)},
                          {"results", op.results},
                          {"hosts", hosts},
                          {"holes_filled", op.holes_filled},
                          {"triangles_before", op.triangles_before},
                          {"triangles_after", op.triangles_after},
                          {"warnings", op.warnings}};
            if (op.transferred_from >= 0) entry["transferred_from"] = op.transferred_from;
            ops.push_back(std::move(entry));
          }
          Json op_flags = Json::array();
          for (const auto& s : f.ops) op_flags.push_back(s);
          const Json report = {
              {"input",
               {{"model", f.input},
                {"groups", f.groups},
                {"elements", model.elements.size()},
                {"triangles", triangles(model)}}},
              {"output", {{"elements", result.model.elements.size()}, {"triangles", triangles(result.model)}}},
              {"operations", ops},
              {"print", print},
              {"sketch", sketch_doc},
              {"category", f.category.empty() ? Json(nullptr)
                                              : Json{{"code", f.category},
                                                     {"name", rules.categories.at(f.category).name},
                                                     {"notes", category_notes}}},
              {"features", features_doc},
              {"parameters",
               {{"strength", f.strength},
                {"op", op_flags},
                {"labels", f.labels},
                {"transfer", f.transfer},
                {"strokes", f.strokes},
                {"print_scale", f.print_scale},
                {"watertight", f.watertight}}},
              {"generator",
               {{"tool", "abstract"},
                {"version", gf::version_string()},
                {"args", common.command_line},
                {"seed", common.seed}}}};
          outputs.add(f.report, dump_report(report));
        }
        if (!f.preview.empty()) outputs.add(f.preview, ab::abstraction_preview_png(model, group_of, result));
        outputs.commit();
        const auto t_end = clock::now();
        auto ms = [](auto a, auto b) {
          return std::to_string(std::chrono::duration<double, std::milli>(b - a).count()) + " ms";
        };
        common.info(std::to_string(result.operations.size()) + " operations: " + std::to_string(model.elements.size()) +
                    " -> " + std::to_string(result.model.elements.size()) + " elements, " +
                    std::to_string(triangles(model)) + " -> " + std::to_string(triangles(result.model)) + " triangles");
        common.info("read " + ms(t0, t_read) + ", abstract " + ms(t_read, t_abstract) + ", write " +
                    ms(t_abstract, t_end));
      },
      /*presets=*/false);
}
