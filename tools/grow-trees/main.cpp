// grow-trees: grows the plants placed by ppm-place (thesis 5.4.6) into
// branching skeletons, lot by lot, and writes them as a glTF 2.0 scene (GLB)
// at one or all levels of detail (`all` writes full to -o and
// SCENE-reduced.glb, SCENE-billboard.glb, SCENE-points.glb next to it),
// optionally with the skeletons as JSON and a preview PNG. The output frame,
// nodes, extras and levels of detail: growth/scene.h. Bad plants are errors
// (exit 1, nothing written), or with --skip-invalid skipped with a warning;
// the checks: growth/plants_input.h. --tiles DIR writes an OGC 3D Tiles
// tileset (growth/tiles.h); with --shard K/N only one shard's tiles, and
// `grow-trees merge --tiles DIR` writes the tileset of all shards.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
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
#include "growth/tiles.h"
#include "growth/tree_mesh.h"
#include "io/geojson.h"
#include "io/gis_flags.h"
#include "io/vector.h"
#include "ppm/shard.h"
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
  std::string tiles, shard;
  double tile_size = gf::growth::kDefaultTileSize;
};

struct MergeFlags {
  std::string tiles;
};

std::string with_suffix(const std::string& path, const std::string& suffix) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return has_ext ? path.substr(0, dot) + suffix + path.substr(dot) : path + suffix + ".glb";
}

}  // namespace

void run_merge(const MergeFlags& m, gf::CommonOptions& common) {
  std::size_t tiles = 0, shards = 0;
  const std::string tileset = gf::growth::merge_tile_records(m.tiles, tiles, shards);
  gf::OutputSet outputs;
  outputs.add((std::filesystem::path(m.tiles) / "tileset.json").string(), tileset);
  outputs.commit();
  common.info("tileset of " + std::to_string(tiles) + " tiles from " + std::to_string(shards) + " shards");
}

int main(int argc, char** argv) {
  Flags f;
  MergeFlags merge_flags;
  CLI::App* merge_command = nullptr;
  return gf::run_tool(
      "grow-trees",
      "Grows the plants placed by ppm-place into branching skeletons, lot by lot, and writes them\n"
      "as a glTF 2.0 binary scene (GLB): one node per plant, named by its id, in the lots' metric frame.",
      argc, argv,
      [&](CLI::App& app, gf::CommonOptions&) {
        const std::string io = "Input and output";
        app.add_option("-i,--input", f.input, "Plants (as written by ppm-place), any vector format (required)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("--lots", f.lots,
                       "Lots (e.g. ppm-place --lots-output; may hold buildings), any vector format (required)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("--buildings", f.buildings, "Buildings (kind: building, height in m), any vector format")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("-o,--output", f.output, "Scene GLB to write ('-' = standard output); needed unless --tiles")
            ->check(gf::OutputPath)
            ->group(io);
        CLI::Option* tiles_flag =
            app.add_option("--tiles", f.tiles,
                           "Also (or instead) write an OGC 3D Tiles 1.1 tileset into this folder: tileset.json and "
                           "tiles/X_Y/{points,billboard,reduced,full}.glb, lots in square tiles by their centre")
                ->group(io);
        app.add_option("--tile-size", f.tile_size, "With --tiles: edge of the tiles, metres in the lots' frame")
            ->check(CLI::Range(8.0, 100000.0))
            ->needs(tiles_flag)
            ->group(io);
        app.add_option("--shard", f.shard,
                       "With --tiles: grow only shard K of N (K from 0, as SLURM_ARRAY_TASK_ID): the lots of its "
                       "tiles; writes those tiles and a record of them, 'merge --tiles DIR' writes tileset.json")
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
        merge_command = app.add_subcommand(
            "merge",
            "Writes DIR/tileset.json from the records the N shards of a --tiles DIR --shard K/N run left in\n"
            "DIR/shards: the tileset of the one-machine run, byte for byte.");
        merge_command->fallthrough();
        merge_command->add_option("--tiles", merge_flags.tiles, "The --tiles folder the shards wrote")->required();
      },
      [&](gf::CommonOptions& common) {
        if (merge_command->parsed()) return run_merge(merge_flags, common);
        if (f.input.empty()) throw gf::UsageError("--input", "is required: the plants to grow (-i PLANTS.geojson)");
        if (f.lots.empty()) throw gf::UsageError("--lots", "is required: the lots of the plants (--lots LOTS.geojson)");
        namespace fs = std::filesystem;
        std::optional<gf::ppm::ShardSpec> shard;
        if (!f.shard.empty()) {
          shard = gf::ppm::parse_shard(f.shard);
          if (f.tiles.empty()) throw gf::UsageError("--shard", "needs --tiles DIR (the shards write tiles)");
          if (!f.output.empty() || !f.skeleton_json.empty() || !f.preview.empty())
            throw gf::UsageError("--shard",
                                 "-o, --skeleton-json and --preview are whole-scene outputs: with "
                                 "--shard only --tiles is written");
        }
        if (f.output.empty() && f.tiles.empty()) throw gf::UsageError("--output", "is required (or --tiles DIR)");
        if (!f.tiles.empty() && fs::exists(f.tiles) && !fs::is_directory(f.tiles))
          throw gf::UsageError("--tiles", f.tiles + " is not a folder");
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

        // 3D Tiles: the tile of every lot grown; with --shard, only the
        // lots of this shard's tiles (Morton order, cut by plants).
        std::vector<gf::growth::TileKey> lot_tile;
        if (!f.tiles.empty()) {
          for (std::size_t l : lots) lot_tile.push_back(gf::growth::tile_of(site.lots[l].centre, f.tile_size));
          if (shard) {
            std::vector<std::pair<double, double>> tile_of;
            std::vector<double> work;
            for (std::size_t k = 0; k < lots.size(); ++k) {
              tile_of.emplace_back(static_cast<double>(lot_tile[k].x), static_cast<double>(lot_tile[k].y));
              work.push_back(static_cast<double>(by_lot[lots[k]].size()) + 1.0);
            }
            const std::vector<std::uint32_t> shard_of = gf::ppm::shard_by_tiles(tile_of, work, shard->n);
            std::vector<std::size_t> mine;
            std::vector<gf::growth::TileKey> mine_tiles;
            for (std::size_t k = 0; k < lots.size(); ++k)
              if (shard_of[k] == shard->k) {
                mine.push_back(lots[k]);
                mine_tiles.push_back(lot_tile[k]);
              }
            common.info("shard " + f.shard + ": " + std::to_string(mine.size()) + " of " + std::to_string(lots.size()) +
                        " lots");
            lots = std::move(mine);
            lot_tile = std::move(mine_tiles);
          }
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
        std::vector<std::size_t> grown_lot;  // index into `lots`
        for (std::size_t k = 0; k < lots.size(); ++k)
          for (std::size_t i = 0; i < skeletons[k].size(); ++i) {
            grown.push_back({&by_lot[lots[k]][i], &skeletons[k][i], std::move(meshes[k][i])});
            grown_lot.push_back(k);
          }

        if (!f.tiles.empty()) {
          // Tile by tile, each its four levels committed together; the
          // tileset (or a shard's record of its tiles) last, as the manifest.
          const fs::path dir(f.tiles);
          gf::growth::SceneParts tile_parts = parts;
          tile_parts.buildings.clear();
          std::map<gf::growth::TileKey, std::vector<std::size_t>> by_tile;
          for (std::size_t g = 0; g < grown.size(); ++g) by_tile[lot_tile[grown_lot[g]]].push_back(g);
          std::vector<gf::growth::TileRecord> records;
          for (const auto& [key, members] : by_tile) {
            std::vector<gf::growth::Grown> subset;
            gf::growth::TileRecord record;
            record.key = key;
            for (std::size_t g : members) {
              subset.push_back(grown[g]);
              record.add(grown[g], parts.origin);
            }
            fs::create_directories(dir / "tiles" / key.name());
            gf::OutputSet tile_outputs;
            for (gf::growth::Lod lod :
                 {gf::growth::Lod::points, gf::growth::Lod::billboard, gf::growth::Lod::reduced, gf::growth::Lod::full})
              tile_outputs.add((dir / gf::growth::tile_file(key, lod)).string(),
                               gf::growth::build_scene(lod, subset, tile_parts));
            tile_outputs.commit();
            records.push_back(record);
          }
          gf::growth::TilesetFrame tileset_frame;
          tileset_frame.tile_size = f.tile_size;
          tileset_frame.generator = parts.generator;
          tileset_frame.asset_extras = frame;
          if (projection.units() == gf::geo::Units::lonlat)
            tileset_frame.transform = projection.local_to_ecef(parts.origin);
          gf::OutputSet manifest;
          if (shard) {
            std::vector<std::string> files = {f.input, f.lots};
            for (const std::string* path : {&f.buildings, &f.species})
              if (!path->empty()) files.push_back(*path);
            if (f.species.empty()) files.push_back(gf::config_file("species.json"));
            Json record = gf::growth::tile_records_json(records, tileset_frame);
            record["shard"] = {
                {"k", shard->k},
                {"n", shard->n},
                {"input", gf::ppm::shard_input_hash(files, gf::ppm::without_shard_flags(common.arguments))}};
            fs::create_directories(dir / "shards");
            manifest.add(
                (dir / "shards" / (std::to_string(shard->k) + "-of-" + std::to_string(shard->n) + ".json")).string(),
                record.dump(1) + "\n");
          } else {
            manifest.add((dir / "tileset.json").string(), gf::growth::tileset_json(records, tileset_frame));
          }
          manifest.commit();
          common.info("tiles: " + std::to_string(records.size()) + " in " + f.tiles);
        }

        gf::OutputSet outputs;
        using gf::growth::build_scene;
        using gf::growth::Lod;
        if (f.output.empty()) {
          // --tiles only.
        } else if (f.lod == "all") {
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
