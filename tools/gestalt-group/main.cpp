// gestalt-group: perceptual groups of a building model (thesis ch. 3). Reads
// a model split into elements, finds candidate proximity, similarity and
// regularity groups, weighs them by visibility and resolves their conflicts
// by alpha-expansion on the energy of eq. 3.8 (gestalt/energy.h). Writes the
// groups as JSON (configs/gestalt-groups.schema.json) and optionally a
// ray-traced preview with one colour per group.
#include <cstdio>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/output.h"
#include "core/tool.h"
#include "gestalt/explain.h"
#include "gestalt/grouping.h"
#include "gestalt/groups_json.h"
#include "gestalt/preview.h"
#include "gestalt/settings.h"
#include "io/geojson.h"
#include "mesh/read.h"
#include "mesh/read_flags.h"

namespace {

namespace gs = gf::gestalt;

struct Flags {
  std::string input, output, preview, config, camera, report;
  int explain = -1;  // --explain GROUP
  // Set when given on the command line: they win over --config.
  CLI::Option *k_opt = nullptr, *t_p_opt = nullptr, *t_s_opt = nullptr, *views_opt = nullptr, *rays_opt = nullptr;
  std::string elements = "auto", up = "auto";
  int views = 64, rays = 256, k = 6;
  double t_p = 0, t_s = 0.9;
  bool no_visibility = false;
  gf::mesh::ReadOptions read;  // --allow-external-uris, --max-elements
};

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
        app.add_option("-i,--input", f.input, "Model: .obj, .gltf, .glb, .ply, .off (metres)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-o,--output", f.output, "Groups as JSON ('-' = stdout)")->check(gf::OutputPath)->group(io);
        app.add_option("--preview", f.preview,
                       "Also write a PNG: the model ray-traced, each final group in its own colour, the rest grey")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--report", f.report,
                       "Also write JSON saying why each final group won: its label cost h, members' data costs D, "
                       "Potts weights V inside and across its border, dominance, each member's runner-up label, "
                       "and the energy change if it were dissolved (lib/gestalt/explain.h)")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--explain", f.explain,
                       "Print the --report entry of final group N (its index in the groups file) as text on "
                       "standard output")
            ->check(CLI::NonNegativeNumber)
            ->group(io);
        app.add_option("--elements", f.elements,
                       "What an element is: auto (the file's own parts: OBJ o/g, glTF node primitives; PLY/OFF "
                       "connected components), nodes, groups, components (every part split into connected components)")
            ->check(CLI::IsMember({"auto", "nodes", "groups", "components"}))
            ->capture_default_str()
            ->group(io);
        app.add_option(
               "--up", f.up,
               "Up axis of an OBJ, PLY or OFF file: auto (decided from the model's floors, walls, roofs, ground "
               "and windows, see lib/mesh/up.h; -v prints the choice, parameters.up records it), y (IFC and "
               "AC3D exports) or z (CityGML, CityJSON); glTF is always y up")
            ->check(CLI::IsMember({"auto", "y", "z"}))
            ->capture_default_str()
            ->group(io);
        gf::mesh::add_external_uris_flag(app, f.read, io);
        const std::string m = "Method";
        f.k_opt = app.add_option("--k", f.k, "Neighbours per element in the proximity graph")
                      ->check(CLI::Range(1, 64))
                      ->capture_default_str()
                      ->group(m);
        f.t_p_opt = app.add_option("--t-p", f.t_p,
                                   "Proximity threshold on the Hausdorff distance, metres (0 = 3 % of the model's box "
                                   "diagonal, at most "
                                   "the median element's box diagonal)")
                        ->check(CLI::Range(0.0, 1e9))
                        ->capture_default_str()
                        ->group(m);
        f.t_s_opt = app.add_option("--t-s", f.t_s, "Similarity threshold of similarity groups, in [0, 1]")
                        ->check(CLI::Range(0.0, 1.0))
                        ->capture_default_str()
                        ->group(m);
        f.views_opt = app.add_option("--views", f.views,
                                     "View directions for group dominance: fewer is faster, more is more accurate")
                          ->check(CLI::Range(1, 4096))
                          ->capture_default_str()
                          ->group(m);
        f.rays_opt = app.add_option("--rays", f.rays,
                                    "Rays per element for element visibility: fewer is faster, more is more accurate")
                         ->check(CLI::Range(1, 65536))
                         ->capture_default_str()
                         ->group(m);
        app.add_option("--config", f.config,
                       "JSON file with method settings (proximity, candidates, similarity, energy, visibility; see "
                       "lib/gestalt/settings.h); the flags above win over it")
            ->check(gf::InputPath)
            ->group(m);
        app.add_option("--camera", f.camera,
                       "JSON file with a camera ({\"position\": [x,y,z], \"target\": [x,y,z]} or {\"direction\": "
                       "[x,y,z]}, the output's frame): dominance from that view only (thesis 3.7.3)")
            ->check(gf::InputPath)
            ->group(m);
        gf::mesh::add_max_elements_flag(app, f.read, m,
                                        "Refuse models with more elements (grouping time grows faster than the count: "
                                        "50,000 take about a minute on one core)");
        app.add_flag("--no-visibility", f.no_visibility,
                     "Skip ray casting: every A = 0 and every dominance = 0 (geometry and similarity alone decide)")
            ->group(m);
      },
      [&](gf::CommonOptions& common) {
        if (f.input.empty() || f.output.empty()) throw gf::UsageError("", "give -i MODEL -o GROUPS.json");
        if (f.output == "-") common.quiet = true;
        if (f.output == "-" && f.explain >= 0)
          throw gf::UsageError("--explain", "prints on standard output: give -o a file");
        const auto mode = gf::mesh::parse_element_mode(f.elements == "auto" ? "automatic" : f.elements);
        std::optional<gf::mesh::UpGuess> up_guess;
        const gf::mesh::Model model = gf::mesh::read_model(f.input, f.read, mode, gf::mesh::parse_up_choice(f.up),
                                                           gf::mesh::default_weld_tolerance, &up_guess);
        if (up_guess) common.info(gf::mesh::describe_up_guess(*up_guess));
        const std::size_t n = model.elements.size();
        gf::mesh::check_element_count(model, f.read, f.input);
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

        gs::GroupingOptions options;
        options.settings = settings;
        options.visibility = !f.no_visibility;
        options.seed = common.seed;
        const gs::Grouping grouping = gs::group_model(model, options, progress);
        common.info(std::to_string(n) + " elements, " + std::to_string(grouping.edges.size()) + " proximity edges, " +
                    std::to_string(grouping.candidates.size()) + " candidates (t_p " + std::to_string(grouping.t_p) +
                    " m)");
        common.info(std::to_string(grouping.groups.size()) + " groups, energy " +
                    std::to_string(grouping.labeling.energy) + " after " + std::to_string(grouping.labeling.sweeps) +
                    " sweeps");

        gs::GroupsDocumentInfo info;
        info.elements = f.elements;
        info.up = gf::mesh::up_name(model.up);  // as read: never "auto"
        info.version = gf::version_string();
        info.args = common.command_line;
        info.seed = common.seed;
        nlohmann::json report;
        if (!f.report.empty() || f.explain >= 0) {
          report = gs::explain_groups(model, grouping);
          if (f.explain >= 0 && static_cast<std::size_t>(f.explain) >= grouping.groups.size())
            throw gf::InputError(f.input, "--explain " + std::to_string(f.explain) + ": the model has " +
                                              std::to_string(grouping.groups.size()) + " final groups (0.." +
                                              std::to_string(static_cast<long>(grouping.groups.size()) - 1) + ")");
          report["generator"] = {{"tool", "gestalt-group"},
                                 {"version", gf::version_string()},
                                 {"args", common.command_line},
                                 {"seed", common.seed}};
        }
        gf::OutputSet outputs;
        outputs.add(f.output, gs::dump_groups(gs::groups_document(model, grouping, info)));
        if (!f.report.empty()) outputs.add(f.report, report.dump(1) + "\n");
        if (!f.preview.empty())
          outputs.add(f.preview, gs::group_preview_png(model, grouping.descriptors, grouping.group_of));
        outputs.commit();
        if (f.explain >= 0)
          std::fputs(gs::explain_text(report["groups"][static_cast<std::size_t>(f.explain)]).c_str(), stdout);
      },
      /*presets=*/false);
}
