// gestalt-group: perceptual groups of a building model (thesis ch. 3). Reads
// a model split into elements, finds candidate proximity, similarity and
// regularity groups, weighs them by visibility and resolves their conflicts
// by alpha-expansion on the energy of eq. 3.8 (gestalt/energy.h). Writes the
// groups as JSON (configs/gestalt-groups.schema.json) and optionally a
// ray-traced preview with one colour per group.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/output.h"
#include "core/rng.h"
#include "core/tool.h"
#include "gestalt/candidates.h"
#include "gestalt/energy.h"
#include "gestalt/graph_cut.h"
#include "gestalt/preview.h"
#include "gestalt/proximity.h"
#include "gestalt/settings.h"
#include "gestalt/visibility.h"
#include "io/geojson.h"
#include "mesh/descriptors.h"
#include "mesh/read.h"

namespace {

namespace gs = gf::gestalt;
using Json = nlohmann::json;

struct Flags {
  std::string input, output, preview, config, camera;
  // Set when given on the command line: they win over --config.
  CLI::Option *k_opt = nullptr, *t_p_opt = nullptr, *t_s_opt = nullptr, *views_opt = nullptr, *rays_opt = nullptr;
  std::string elements = "auto", up = "z";
  int views = 64, rays = 256, k = 6;
  double t_p = 0, t_s = 0.9;
  bool no_visibility = false;
};

double r6(double v) { return gf::io::round_to(v, 6); }
Json vec(const gs::Vec3& v) { return Json::array({r6(v[0]), r6(v[1]), r6(v[2])}); }

// Candidates packed greedily into layers of pairwise disjoint ones: one
// element_visibility call per layer gives A(p, g) for every member of every
// candidate in it (members of one candidate do not block each other; the
// other candidates of the layer block as any element does).
std::vector<std::vector<double>> visibility_in_groups(const gf::mesh::Model& model,
                                                      const std::vector<gs::CandidateGroup>& candidates,
                                                      const gs::VisibilityOptions& vo, gf::Progress& progress) {
  const std::size_t n = model.elements.size();
  std::vector<std::vector<std::int32_t>> layers;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    std::size_t l = 0;
    for (; l < layers.size(); ++l)
      if (std::all_of(candidates[c].elements.begin(), candidates[c].elements.end(),
                      [&](std::uint32_t e) { return layers[l][e] < 0; }))
        break;
    if (l == layers.size()) layers.emplace_back(n, -1);
    for (std::uint32_t e : candidates[c].elements) layers[l][e] = static_cast<std::int32_t>(c);
  }
  std::vector<std::vector<double>> a(candidates.size());
  for (const auto& group_of : layers) {
    const std::vector<double> v = gs::element_visibility(model, group_of, vo, progress);
    for (std::size_t e = 0; e < n; ++e)
      if (group_of[e] >= 0) a[static_cast<std::size_t>(group_of[e])].push_back(v[e]);
  }
  return a;  // members in increasing id order = `elements` order
}

Json group_json(std::size_t id, const gs::CandidateGroup& c, std::uint32_t candidate,
                const std::vector<std::uint32_t>& elements, double dominance, double cost) {
  std::vector<std::uint32_t> order;
  for (std::uint32_t e : c.order)
    if (std::binary_search(elements.begin(), elements.end(), e)) order.push_back(e);
  return {{"id", id},
          {"candidate", candidate},
          {"type", gs::group_type_name(c.type)},
          {"elements", elements},
          {"order", order},
          {"spacing", r6(c.spacing)},
          {"rows", c.rows},
          {"columns", c.columns},
          {"dominance", r6(dominance)},
          {"cost", r6(cost)}};
}

// Sorted keys, one array item per line, the generator alone on its line.
std::string dump_groups(const Json& doc) {
  std::string out = "{\n";
  bool first = true;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += Json(it.key()).dump() + ":";
    if (it->is_array()) {
      out += "[";
      for (std::size_t i = 0; i < it->size(); ++i) out += (i ? ",\n" : "\n") + (*it)[i].dump();
      out += it->empty() ? "]" : "\n]";
    } else {
      out += it->dump();
    }
  }
  return out + "\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  return gf::run_tool(
      "gestalt-group",
      "Finds perceptual (Gestalt) groups in a building model split into elements: candidate proximity,\n"
      "similarity and regularity groups, weighed by visibility, conflicts resolved by a graph cut (eq. 3.8).\n"
      "Writes the groups as JSON (schema: configs/gestalt-groups.schema.json).",
      argc, argv,
      [&](CLI::App& app, gf::CommonOptions&) {
        const std::string io = "Input and output";
        app.add_option("-i,--input", f.input, "Model: .obj, .gltf, .glb, .ply, .off (metres)")->group(io);
        app.add_option("-o,--output", f.output, "Groups as JSON ('-' = stdout)")->group(io);
        app.add_option("--preview", f.preview,
                       "Also write a PNG: the model ray-traced, each final group in its own colour, the rest grey")
            ->group(io);
        app.add_option("--elements", f.elements,
                       "What an element is: auto (the file's own parts: OBJ o/g, glTF node primitives; PLY/OFF "
                       "connected components), nodes, groups, components (every part split into connected components)")
            ->check(CLI::IsMember({"auto", "nodes", "groups", "components"}))->capture_default_str()->group(io);
        app.add_option("--up", f.up, "Up axis of the file (glTF is always y up)")
            ->check(CLI::IsMember({"y", "z"}))->capture_default_str()->group(io);
        const std::string m = "Method";
        f.k_opt = app.add_option("--k", f.k, "Neighbours per element in the proximity graph")
            ->check(CLI::Range(1, 64))->capture_default_str()->group(m);
        f.t_p_opt = app.add_option("--t-p", f.t_p,
                       "Proximity threshold on the Hausdorff distance, metres (0 = 3 % of the model's box diagonal, at most "
                       "the median element's box diagonal)")
            ->check(CLI::Range(0.0, 1e9))->capture_default_str()->group(m);
        f.t_s_opt = app.add_option("--t-s", f.t_s, "Similarity threshold of similarity groups, in [0, 1]")
            ->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(m);
        f.views_opt = app.add_option("--views", f.views,
                       "View directions for group dominance: fewer is faster, more is more accurate")
            ->check(CLI::Range(1, 4096))->capture_default_str()->group(m);
        f.rays_opt = app.add_option("--rays", f.rays, "Rays per element for element visibility: fewer is faster, more is more accurate")
            ->check(CLI::Range(1, 65536))->capture_default_str()->group(m);
        app.add_option("--config", f.config,
                       "JSON file with method settings (proximity, candidates, similarity, energy, visibility; see "
                       "lib/gestalt/settings.h); the flags above win over it")
            ->group(m);
        app.add_option("--camera", f.camera,
                       "JSON file with a camera ({\"position\": [x,y,z], \"target\": [x,y,z]} or {\"direction\": "
                       "[x,y,z]}, the output's frame): dominance from that view only (thesis 3.7.3)")
            ->group(m);
        app.add_flag("--no-visibility", f.no_visibility,
                     "Skip ray casting: every A = 0 and every dominance = 0 (geometry and similarity alone decide)")
            ->group(m);
      },
      [&](gf::CommonOptions& common) {
        if (f.input.empty() || f.output.empty()) throw gf::UsageError("", "give -i MODEL -o GROUPS.json");
        if (f.output == "-") common.quiet = true;
        const auto mode = gf::mesh::parse_element_mode(f.elements == "auto" ? "automatic" : f.elements);
        const gf::mesh::Model model = gf::mesh::read_model(f.input, mode, gf::mesh::parse_up(f.up));
        const std::size_t n = model.elements.size();
        if (n < 2)
          throw gf::InputError(f.input, "has " + std::to_string(n) +
                                            " element: nothing to group (try --elements components to split it)");
        gf::Progress progress(common.progress_mode());

        // Settings: defaults, then --config, then the flags given.
        gs::GroupingSettings settings;
        if (!f.config.empty()) gs::apply_grouping_config(gf::io::read_json_file(f.config), f.config, settings);
        if (!f.camera.empty()) gs::apply_camera(gf::io::read_json_file(f.camera), f.camera, settings.visibility);
        if (f.k_opt->count()) settings.proximity.k = f.k;
        if (f.t_p_opt->count()) settings.candidates.t_p = f.t_p;
        if (f.t_s_opt->count()) settings.candidates.t_s = f.t_s;
        if (f.views_opt->count()) settings.visibility.views = f.views;
        if (f.rays_opt->count()) settings.visibility.rays_per_element = f.rays;

        gf::Rng rng(common.seed);
        progress.begin("descriptors", n);
        const auto descriptors = gf::mesh::describe_all(model, rng, {}, [&] { progress.advance(); });
        progress.finish();
        const gs::ProximityOptions po = settings.proximity;
        const auto edges = gs::proximity_graph(model, descriptors, po, rng);
        gs::CandidateOptions co = settings.candidates;
        const double t_p = gs::proximity_threshold(descriptors, co);
        co.t_p = t_p;
        const auto candidates = gs::candidate_groups(model, descriptors, edges, co);
        common.info(std::to_string(n) + " elements, " + std::to_string(edges.size()) + " proximity edges, " +
                    std::to_string(candidates.size()) + " candidates (t_p " + std::to_string(t_p) + " m)");

        std::vector<std::vector<double>> in_group;
        std::vector<double> alone, dominance;
        gs::VisibilityOptions vo = settings.visibility;
        vo.seed = gf::derive_seed(common.seed, "visibility");
        if (!f.no_visibility) {
          alone = gs::element_visibility(model, std::vector<std::int32_t>(n, -1), vo, progress);
          in_group = visibility_in_groups(model, candidates, vo, progress);
          std::vector<std::vector<std::uint32_t>> lists;
          for (const auto& c : candidates) lists.push_back(c.elements);
          dominance = gs::group_dominance(model, lists, vo, progress);
        }

        std::vector<std::vector<gs::Vec3>> points;
        points.reserve(n);
        for (const auto& e : model.elements) points.push_back(e.positions);
        gs::EnergyOptions eo = settings.energy;
        eo.smoothness_scale = t_p;
        gs::EnergyInput ei{points, descriptors, edges, candidates, alone, in_group, dominance};
        const gs::GroupingEnergy energy = gs::grouping_energy(ei, eo);
        const gs::LabelingResult labeling = gs::alpha_expansion(energy.problem);
        const auto finals = gs::final_groups(energy, labeling.label);
        common.info(std::to_string(finals.size()) + " groups, energy " + std::to_string(labeling.energy) + " after " +
                    std::to_string(labeling.sweeps) + " sweeps");

        // Dominance of the final groups: the candidate's, unless the group kept only some of its members.
        std::vector<double> final_dominance(finals.size(), 0.0);
        if (!f.no_visibility) {
          std::vector<std::vector<std::uint32_t>> partial;
          std::vector<std::size_t> partial_index;
          for (std::size_t g = 0; g < finals.size(); ++g) {
            if (finals[g].elements == candidates[finals[g].candidate].elements)
              final_dominance[g] = dominance[finals[g].candidate];
            else
              partial.push_back(finals[g].elements), partial_index.push_back(g);
          }
          if (!partial.empty()) {
            const auto d = gs::group_dominance(model, partial, vo, progress);
            for (std::size_t i = 0; i < d.size(); ++i) final_dominance[partial_index[i]] = d[i];
          }
        }

        std::vector<std::int32_t> group_of(n, -1);
        for (std::size_t g = 0; g < finals.size(); ++g)
          for (std::uint32_t e : finals[g].elements) group_of[e] = static_cast<std::int32_t>(g);
        Json elements = Json::array();
        for (std::size_t e = 0; e < n; ++e) {
          const auto& d = descriptors[e];
          // A(p) with p's final group: the value from that candidate's layer.
          double a = alone.empty() ? 0.0 : alone[e];
          if (group_of[e] >= 0 && !in_group.empty()) {
            const auto& c = candidates[finals[static_cast<std::size_t>(group_of[e])].candidate];
            const auto it = std::lower_bound(c.elements.begin(), c.elements.end(), static_cast<std::uint32_t>(e));
            a = in_group[finals[static_cast<std::size_t>(group_of[e])].candidate][static_cast<std::size_t>(it - c.elements.begin())];
          }
          elements.push_back({{"id", model.elements[e].id},
                              {"name", model.elements[e].name},
                              {"group", group_of[e]},
                              {"centroid", vec(d.centroid)},
                              {"bbox", Json::array({vec(d.aabb_min), vec(d.aabb_max)})},
                              {"axes", Json::array({vec(d.axes[0]), vec(d.axes[1]), vec(d.axes[2])})},
                              {"visibility", r6(a)}});
        }
        Json groups = Json::array(), cands = Json::array();
        for (std::size_t g = 0; g < finals.size(); ++g)
          groups.push_back(group_json(g, candidates[finals[g].candidate], finals[g].candidate, finals[g].elements,
                                      final_dominance[g], finals[g].cost));
        for (std::size_t c = 0; c < candidates.size(); ++c)
          cands.push_back(group_json(c, candidates[c], static_cast<std::uint32_t>(c), candidates[c].elements,
                                     dominance.empty() ? 0.0 : dominance[c],
                                     gs::candidate_cost(energy, static_cast<std::uint32_t>(c))));
        Json parameters = {
            {"elements", f.elements},
            {"up", f.up},
            {"k", po.k},
            {"proximity_samples", po.samples},
            {"t_p", r6(t_p)},
            {"t_s", r6(co.t_s)},
            {"t_l", r6(co.t_l)},
            {"t_angle", r6(co.t_angle)},
            {"visibility", !f.no_visibility},
            {"views", vo.views},
            {"rays", vo.rays_per_element},
            {"energy",
             {{"singleton_cost", r6(eo.singleton_cost)},
              {"visibility_floor", r6(eo.visibility_floor)},
              {"proximity_dissimilarity", r6(eo.proximity_dissimilarity)},
              {"type_cost", {r6(eo.type_cost[0]), r6(eo.type_cost[1]), r6(eo.type_cost[2])}},
              {"smoothness", r6(eo.smoothness)},
              {"smoothness_scale", r6(eo.smoothness_scale)},
              {"group_cost", r6(eo.group_cost)},
              {"singleton_label_cost", r6(eo.singleton_label_cost)},
              {"total", r6(labeling.energy)},
              {"sweeps", labeling.sweeps}}}};
        if (vo.has_camera)
          parameters["camera"] = {r6(vo.camera_direction[0]), r6(vo.camera_direction[1]), r6(vo.camera_direction[2])};
        const Json doc = {{"elements", elements},
                          {"groups", groups},
                          {"candidates", cands},
                          {"parameters", parameters},
                          {"generator",
                           {{"tool", "gestalt-group"},
                            {"version", gf::version_string()},
                            {"args", common.command_line},
                            {"seed", common.seed}}}};
        gf::OutputSet outputs;
        outputs.add(f.output, dump_groups(doc));
        if (!f.preview.empty()) outputs.add(f.preview, gs::group_preview_png(model, descriptors, group_of));
        outputs.commit();
      },
      /*presets=*/false);
}
