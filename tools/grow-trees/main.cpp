// grow-trees: grows the plants placed by ppm-place (thesis 5.4.6) into
// branching skeletons, lot by lot, and writes them as a glTF 2.0 scene (GLB)
// at one or all levels of detail (`all` writes full to -o and
// SCENE-reduced.glb, SCENE-billboard.glb, SCENE-points.glb next to it),
// optionally with the skeletons as JSON and a preview PNG. The output frame,
// nodes, extras and levels of detail: growth/scene.h. Bad plants are errors
// (exit 1, nothing written), or with --skip-invalid skipped with a warning;
// the checks: growth/plants_input.h.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/output.h"
#include "core/paths.h"
#include "core/rng.h"
#include "core/tool.h"
#include "growth/grow.h"
#include "growth/plants_input.h"
#include "growth/scene.h"
#include "growth/skeleton_json.h"
#include "growth/tree_mesh.h"
#include "io/geojson.h"
#include "io/gis_flags.h"
#include "io/vector.h"
#include "ppm/site.h"
#include "ppm/species.h"

namespace {

using gf::io::Json;

constexpr double kObstacleReach = 30.0;  // m: buildings this near a lot are its obstacles

struct Flags {
  std::string input, lots, buildings, output, skeleton_json, preview, species, only;
  std::string lod = "full";
  std::string units = "lonlat";
  gf::io::GisFlags gis;
  std::string id_property;
  bool skip_invalid = false;
  int threads = 0;
  int preview_size = 1200;
  double max_growth_work = gf::growth::kDefaultMaxMarkerCycles;
};

std::string with_suffix(const std::string& path, const std::string& suffix) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return has_ext ? path.substr(0, dot) + suffix + path.substr(dot) : path + suffix + ".glb";
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  return gf::run_tool(
      "grow-trees",
      "Grows the plants placed by ppm-place into branching skeletons, lot by lot, and writes them\n"
      "as a glTF 2.0 binary scene (GLB): one node per plant, named by its id, in the lots' metric frame.",
      argc, argv,
      [&](CLI::App& app, gf::CommonOptions&) {
        const std::string io = "Input and output";
        app.add_option("-i,--input", f.input, "Plants (as written by ppm-place), any vector format")
            ->check(gf::InputPath)
            ->required()
            ->group(io);
        app.add_option("--lots", f.lots, "Lots (e.g. ppm-place --lots-output; may hold buildings), any vector format")
            ->check(gf::InputPath)
            ->required()
            ->group(io);
        app.add_option("--buildings", f.buildings, "Buildings (kind: building, height in m), any vector format")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-o,--output", f.output, "Scene GLB to write ('-' = standard output)")
            ->check(gf::OutputPath)
            ->required()
            ->group(io);
        app.add_option("--lod", f.lod,
                       "Level of detail: full, reduced, billboard, points, or all (full to -o, the others to "
                       "SCENE-reduced.glb, SCENE-billboard.glb, SCENE-points.glb)")
            ->check(CLI::IsMember({"full", "reduced", "billboard", "points", "all"}))
            ->group(io);
        app.add_option("--skeleton-json", f.skeleton_json, "Also write the skeletons (nodes, parents, radii) as JSON")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--preview", f.preview,
                       "Also write a PNG: the grown lots with their buildings, ray-traced (Embree)")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--preview-size", f.preview_size, "Longer side of the preview, pixels")
            ->check(CLI::Range(64, 4096))
            ->group(io);
        app.add_option("--units", f.units,
                       "Coordinates of the inputs: lonlat (in their CRS, WGS 84 lon/lat by default) or metres "
                       "(planar, taken as they are)")
            ->check(CLI::IsMember({"lonlat", "metres"}))
            ->group(io);
        gf::io::add_gis_flags(app, f.gis, io, {},
                              "Layer of the lots in a file with several (default: the only one, or 'lots'); the "
                              "plants and buildings use the layer named plants or buildings");
        const std::string gr = "Growth";
        app.add_option("--species", f.species, "Species catalogue JSON (default: configs/species.json)")
            ->check(gf::InputPath)
            ->group(gr);
        app.add_option("--only", f.only, "Grow only these lots (comma-separated lot ids)")->group(gr);
        app.add_option("--id-property", f.id_property, "Property holding the lot id (default: the feature's id)")
            ->group(gr);
        app.add_flag("--skip-invalid", f.skip_invalid,
                     "Skip a bad plant, lot or building with a warning instead of failing")
            ->group(gr);
        app.add_option("--max-growth-work", f.max_growth_work,
                       "Refuse a lot whose growth would take more than this many marker cycles (attraction "
                       "markers x growth cycles; 1e8 take about 10 s on two cores)")
            ->check(CLI::PositiveNumber)
            ->group(gr);
        app.add_option("--threads", f.threads, "Worker threads (0 = all cores); the output does not depend on it")
            ->check(CLI::Range(0, 1024))
            ->group(gr);
      },
      [&](gf::CommonOptions& common) {
        if (f.output == "-") {
          if (f.lod == "all") throw gf::UsageError("", "--lod all writes several files: give -o SCENE.glb");
          common.quiet = true;
        }
        if (f.lod == "all")  // the files written beside -o are outputs too
          gf::check_paths({{"-i", f.input}, {"--lots", f.lots}, {"--buildings", f.buildings}, {"--species", f.species}},
                          {{"-o", f.output},
                           {"--skeleton-json", f.skeleton_json},
                           {"--preview", f.preview},
                           {"-o (reduced)", with_suffix(f.output, "-reduced")},
                           {"-o (billboard)", with_suffix(f.output, "-billboard")},
                           {"-o (points)", with_suffix(f.output, "-points")}});
        std::unique_ptr<tbb::global_control> threads;
        if (f.threads > 0)
          threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, f.threads);
        auto warn = [&](const std::string& where, const std::string& what) { common.warn(where, what); };

        const gf::ppm::SpeciesCatalogue catalogue =
            gf::ppm::load_species(f.species.empty() ? gf::config_file("species.json") : f.species);
        // Growth parameters of every species first: a bad "growth" object fails before any work.
        std::vector<gf::growth::GrowthParams> params;
        for (const auto& sp : catalogue.species) params.push_back(gf::growth::growth_params_for(sp));

        // Inputs, all in one frame (the lots' frame: same projection rule as ppm-place).
        std::vector<gf::io::GeoJsonDocument> docs;
        docs.push_back(gf::io::load_vector(f.lots, {"", f.gis.layer, "lots"}));
        docs.push_back(gf::io::load_vector(f.input, {"", "", "plants"}));
        if (!f.buildings.empty()) docs.push_back(gf::io::load_vector(f.buildings, {"", "", "buildings"}));
        std::vector<const gf::io::GeoJsonDocument*> doc_ptrs;
        for (const auto& d : docs) doc_ptrs.push_back(&d);
        // One frame, each file from its own CRS (the plants' bounds lie within the lots').
        const gf::geo::Units units = f.units == "metres" ? gf::geo::Units::metres : gf::geo::Units::lonlat;
        const std::vector<gf::geo::Projection> projections = gf::io::choose_projections(doc_ptrs, units, f.gis.crs);
        const gf::geo::Projection& projection = projections.front();
        common.info("frame: " + projection.describe());

        gf::ppm::Site site;
        const gf::ppm::SiteOptions site_options{"other", f.skip_invalid, f.id_property};
        for (std::size_t k = 0; k < docs.size(); ++k)
          if (k != 1)
            gf::ppm::add_features(site, gf::io::read_features(docs[k], projections[k]), docs[k], projection,
                                  site_options, warn);
        gf::ppm::check_unique_lot_ids(site);
        if (site.lots.empty()) throw gf::InputError(f.lots, "no lots");

        gf::growth::GrowthOptions growth_options;
        growth_options.max_marker_cycles = f.max_growth_work;
        const gf::growth::PlantsInputOptions plants_options{growth_options.max_age, common.seed, f.skip_invalid};
        const auto by_lot = gf::growth::read_plants(gf::io::read_features(docs[1], projections[1]), site, catalogue,
                                                    plants_options, warn);

        // Lots to grow, in file order.
        std::vector<std::size_t> lots;
        if (f.only.empty()) {
          for (std::size_t l = 0; l < site.lots.size(); ++l) lots.push_back(l);
        } else {
          std::set<std::string> wanted;
          std::stringstream ss(f.only);
          for (std::string id; std::getline(ss, id, ',');)
            if (!id.empty()) wanted.insert(id);
          for (std::size_t l = 0; l < site.lots.size(); ++l)
            if (wanted.erase(site.lots[l].id)) lots.push_back(l);
          if (!wanted.empty()) throw gf::UsageError("--only", "no lot '" + *wanted.begin() + "' in " + f.lots);
        }

        // Scene origin: whole metres nearest the centre of all lots and buildings.
        gf::growth::SceneParts parts;
        parts.catalogue = &catalogue;
        parts.origin = gf::growth::scene_origin(site);
        parts.generator = std::string("gestalt-forest grow-trees ") + gf::version_string();
        const Json frame = gf::growth::scene_frame(projection, parts.origin, common.seed);
        parts.asset_extras = frame;

        // Obstacles and buildings shown: those near the lots grown.
        std::vector<std::vector<gf::growth::GrowthObstacle>> obstacles(lots.size());
        std::vector<bool> building_shown(site.buildings.size(), false);
        for (std::size_t k = 0; k < lots.size(); ++k)
          for (std::size_t b = 0; b < site.buildings.size(); ++b) {
            const auto& bl = site.buildings[b];
            if (!site.lots[lots[k]].box.inflated(kObstacleReach).overlaps(bl.box)) continue;
            building_shown[b] = true;
            for (const auto& poly : bl.footprint)
              obstacles[k].push_back({poly, bl.height.value_or(gf::growth::kDefaultBuildingHeight)});
          }
        for (std::size_t b = 0; b < site.buildings.size(); ++b)
          if (f.only.empty() || building_shown[b]) parts.buildings.push_back(&site.buildings[b]);

        // Grow the lots in parallel; results land in lot order.
        std::size_t plant_count = 0;
        for (std::size_t l : lots) plant_count += by_lot[l].size();
        common.info("growing " + std::to_string(plant_count) + " plants in " + std::to_string(lots.size()) + " lots");
        // Each lot's plants and parameters, and its work checked before any lot grows.
        std::vector<std::vector<gf::growth::GrowthPlant>> lot_plants(lots.size());
        std::vector<std::vector<gf::growth::GrowthParams>> lot_params(lots.size());
        double most_work = 0.0;
        char work_line[160] = "none";
        for (std::size_t k = 0; k < lots.size(); ++k) {
          for (const gf::growth::PlantInput& p : by_lot[lots[k]]) {
            lot_plants[k].push_back(p.plant);
            lot_params[k].push_back(params[static_cast<std::size_t>(p.species)]);
          }
          const auto work = gf::growth::estimate_growth(lot_plants[k], lot_params[k], growth_options);
          if (const std::string problem = gf::growth::growth_work_problem(work, growth_options); !problem.empty())
            throw gf::InputError(site.lots[lots[k]].where, problem);
          if (work.marker_cycles > most_work) {
            most_work = work.marker_cycles;
            std::snprintf(work_line, sizeof work_line, "%.3g marker cycles (%.3g markers, %.3g voxels)",
                          work.marker_cycles, work.markers, work.voxels);
          }
        }
        common.info(std::string("growth work of the largest lot: ") + work_line);
        std::vector<std::vector<gf::growth::Skeleton>> skeletons(lots.size());
        std::vector<std::vector<gf::growth::TreeMeshes>> meshes(lots.size());
        gf::Progress progress(common.progress_mode());
        progress.begin("grow", plant_count);
        tbb::parallel_for(std::size_t{0}, lots.size(), [&](std::size_t k) {
          const auto& in = by_lot[lots[k]];
          if (in.empty()) return;
          skeletons[k] = gf::growth::grow_lot(lot_plants[k], obstacles[k], lot_params[k], growth_options);
          if (skeletons[k].size() != in.size())
            throw gf::InputError(site.lots[lots[k]].where, "growth returned a different number of plants");
          for (std::size_t i = 0; i < in.size(); ++i) {
            gf::growth::MeshOptions mo;
            mo.seed = gf::derive_seed(in[i].plant.seed, "mesh");
            meshes[k].push_back(gf::growth::mesh_tree(skeletons[k][i], mo));
          }
          progress.advance(in.size());
        });
        progress.finish();

        std::vector<gf::growth::Grown> grown;
        for (std::size_t k = 0; k < lots.size(); ++k)
          for (std::size_t i = 0; i < skeletons[k].size(); ++i)
            grown.push_back({&by_lot[lots[k]][i], &skeletons[k][i], std::move(meshes[k][i])});

        gf::OutputSet outputs;
        using gf::growth::build_scene;
        using gf::growth::Lod;
        if (f.lod == "all") {
          outputs.add(f.output, build_scene(Lod::full, grown, parts));
          outputs.add(with_suffix(f.output, "-reduced"), build_scene(Lod::reduced, grown, parts));
          outputs.add(with_suffix(f.output, "-billboard"), build_scene(Lod::billboard, grown, parts));
          outputs.add(with_suffix(f.output, "-points"), build_scene(Lod::points, grown, parts));
        } else {
          const Lod lod = f.lod == "reduced"     ? Lod::reduced
                          : f.lod == "billboard" ? Lod::billboard
                          : f.lod == "points"    ? Lod::points
                                                 : Lod::full;
          outputs.add(f.output, build_scene(lod, grown, parts));
        }
        if (!f.skeleton_json.empty()) {
          std::vector<const gf::growth::Skeleton*> list;
          for (const gf::growth::Grown& g : grown) list.push_back(g.skeleton);
          Json skeleton_frame = frame;
          skeleton_frame["frame"] =
              "the lots' frame, metres: x east (easting), y north (northing), z up from the ground";
          outputs.add(f.skeleton_json, gf::growth::skeletons_to_json(list, skeleton_frame));
        }
        if (!f.preview.empty()) outputs.add(f.preview, gf::growth::render_preview(grown, parts, f.preview_size));
        outputs.commit();
        common.info("grew " + std::to_string(grown.size()) + " plants in " + std::to_string(lots.size()) + " lots");
      },
      /*presets=*/false);
}
