// ppm-place: fills city lots with plants by procedural placement models
// (thesis 5.3-5.4). Reads lots and buildings (GeoJSON, GeoPackage, Shapefile,
// FlatGeobuf, in any CRS) or OpenStreetMap layers, writes one point per plant
// in the inputs' CRS and optionally a preview PNG.
#include <tbb/global_control.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "core/error.h"
#include "core/output.h"
#include "core/paths.h"
#include "core/tool.h"
#include "io/geojson.h"
#include "io/gis_flags.h"
#include "io/vector.h"
#include "ppm/merge_command.h"
#include "ppm/osm.h"
#include "ppm/place.h"
#include "ppm/plant_output.h"
#include "ppm/preview.h"
#include "ppm/shard.h"

namespace {

using gf::io::Json;

struct Flags {
  std::string input, buildings, output, preview, lots_output;
  std::string osm_buildings, osm_areas, osm_highways;
  std::string units = "lonlat";
  gf::io::GisFlags gis;
  std::string default_zone;
  std::string species;
  std::string id_property;
  bool skip_invalid = false;
  bool no_context = false, independent_lots = false;
  int threads = 0;
  int preview_size = 1600;
  double road_clearance = 5.0;
  gf::ppm::StreetLotOptions street;
  bool no_street_lots = false;
  double max_plants = gf::ppm::kDefaultMaxPlants;
  std::string shard;
  double shard_tile = 0.0;  // 0: by the site and N (ppm/shard.h shard_tile)
  int shard_zoom = -1;      // >= 0: Web-Mercator tiles of this zoom instead
};

void print_params() {
  std::printf("%-8s %-9s %-6s %s\n", "name", "range", "unit", "meaning (thesis Table 5.1)");
  for (gf::ppm::Param p : gf::ppm::all_params()) {
    const auto& i = gf::ppm::param_info(p);
    char range[32];
    std::snprintf(range, sizeof range, "%g-%g", i.lo, i.hi);
    std::printf("%-8s %-9s %-6s %s%s\n", i.name, range, i.unit, i.meaning, i.integer ? " (whole number)" : "");
  }
}

Json lot_feature(const gf::ppm::Lot& lot, const gf::ppm::LotPlan& plan, const gf::geo::Projection& projection,
                 int decimals) {
  Json ppm = Json::object();
  // The parameters as used, so that the file plants the same again: whole
  // numbers (pi, lambda) rounded as the strategies round them, and xi = 0
  // because the context smoothing is already applied.
  for (gf::ppm::Param p : gf::ppm::all_params()) {
    const auto& info = gf::ppm::param_info(p);
    ppm[info.name] = info.integer ? std::round(plan.params[p]) : gf::io::round_to(plan.params[p], 4);
  }
  ppm["xi"] = 0.0;
  Json layers = Json::array();
  for (const gf::ppm::Layer& l : plan.layers) {
    Json layer = {{"strategy", gf::ppm::strategy_name(l.strategy)}};
    for (gf::ppm::Param p : gf::ppm::all_params())
      if (l.patch[p]) layer["ppm"][gf::ppm::param_info(p).name] = *l.patch[p];
    layers.push_back(std::move(layer));
  }
  Json props = {{"id", lot.id}, {"zone", lot.zone}, {"strategy", layers}, {"ppm", ppm}};
  if (lot.edge_clearance) props["edge_clearance"] = *lot.edge_clearance;
  if (!lot.species.empty()) props["species"] = lot.species;
  return {{"type", "Feature"},
          {"geometry", gf::io::polygon_geometry(lot.shape, projection, decimals)},
          {"properties", std::move(props)}};
}

Json road_feature(const gf::ppm::Road& road, const gf::geo::Projection& projection, int decimals) {
  Json line = Json::array();
  for (gf::geo::Vec2 p : road.line) {
    const gf::geo::Vec2 q = projection.reverse(p);
    line.push_back({gf::io::round_to(q.x, decimals), gf::io::round_to(q.y, decimals)});
  }
  return {{"type", "Feature"},
          {"geometry", {{"type", "LineString"}, {"coordinates", std::move(line)}}},
          {"properties", {{"kind", "road"}, {"clearance", road.clearance}}}};
}

Json building_feature(const gf::ppm::Building& b, const gf::geo::Projection& projection, int decimals) {
  Json props = {{"kind", "building"}};
  if (!b.id.empty()) props["id"] = b.id;
  if (b.height) props["height"] = *b.height;
  // Doors and windows too: they keep plants off (the building envelope).
  auto positions = [&](const std::vector<gf::geo::Vec2>& points) {
    Json list = Json::array();
    for (gf::geo::Vec2 p : points) list.push_back(gf::io::point_geometry(p, projection, decimals)["coordinates"]);
    return list;
  };
  if (!b.doors.empty()) props["doors"] = positions(b.doors);
  if (!b.windows.empty()) props["windows"] = positions(b.windows);
  return {{"type", "Feature"},
          {"geometry", gf::io::polygon_geometry(b.footprint, projection, decimals)},
          {"properties", std::move(props)}};
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  gf::ppm::MergeFlags merge_flags;
  CLI::App* merge_command = nullptr;
  return gf::run_tool(
      "ppm-place",
      "Places urban vegetation in city lots with procedural placement models.\n"
      "Lots: a GeoJSON of lot polygons (id, zone, optional strategy and ppm parameters) and buildings\n"
      "(kind: building), or OpenStreetMap layers (--osm-*), whose street blocks become the lots.\n"
      "At city scale: --shard K/N places one shard; 'ppm-place merge -i SHARD... -o PLANTS' joins them.",
      argc, argv,
      [&](CLI::App& app, gf::CommonOptions&) {
        const std::string io = "Input and output";
        app.add_option("-i,--input", f.input,
                       "Lots: GeoJSON, GeoPackage, Shapefile, FlatGeobuf (may also hold the buildings)")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("--buildings", f.buildings, "Buildings (polygons; height, doors, windows), any vector format")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("--osm-highways", f.osm_highways, "OSM highways GeoJSON: street blocks become lots")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("--osm-areas", f.osm_areas, "OSM landuse/leisure areas GeoJSON: zones of the blocks")
            ->check(gf::InputPath)
            ->group(io);
        app.add_option("--osm-buildings", f.osm_buildings, "OSM buildings GeoJSON")->check(gf::InputPath)->group(io);
        app.add_option("--road-clearance", f.road_clearance,
                       "With --osm-highways: metres kept free on each side of a road centre line")
            ->check(CLI::Range(0.0, 50.0))
            ->group(io);
        app.add_flag("--no-street-lots", f.no_street_lots,
                     "With --osm-highways: no street lots; each block is one lot kept --road-clearance off the "
                     "roads")
            ->group(io);
        app.add_option("--verge", f.street.verge,
                       "With --osm-highways: metres from the kerb to the property line, the street lots' width")
            ->check(CLI::Range(0.5, 20.0))
            ->group(io);
        app.add_option("--junction-clearance", f.street.junction_clearance,
                       "With --osm-highways: metres along the road from a junction kept free of street trees")
            ->check(CLI::Range(0.0, 100.0))
            ->group(io);
        app.add_option("-o,--output", f.output,
                       "Plants to write, format by extension or --format ('-' = GeoJSON on standard output)")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--preview", f.preview, "Also write a top-down PNG of lots, envelopes and plants")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--preview-size", f.preview_size, "Longer side of the preview, pixels")
            ->check(CLI::Range(64, 8192))
            ->group(io);
        app.add_option("--lots-output", f.lots_output,
                       "Also write the lots as placed (zone, layers, smoothed ppm), the buildings and roads")
            ->check(gf::OutputPath)
            ->group(io);
        app.add_option("--units", f.units,
                       "Coordinates of the inputs: lonlat (in their CRS, WGS 84 lon/lat by default) or metres "
                       "(planar, taken as they are)")
            ->check(CLI::IsMember({"lonlat", "metres"}))
            ->group(io);
        gf::io::add_gis_flags(app, f.gis, io, {true, true},
                              "Layer of the lots in a file with several (default: the only one, or 'lots'); other "
                              "inputs use the layer named buildings, highways or areas");
        const std::string pl = "Placement";
        app.add_option("--species", f.species, "Species catalogue JSON (default: configs/species.json)")
            ->check(gf::InputPath)
            ->group(pl);
        app.add_option("--default-zone", f.default_zone,
                       "Zone for lots that have none (default: such a lot is an error)")
            ->check(CLI::IsMember({"residential", "commercial", "industrial", "street", "other"}))
            ->group(pl);
        app.add_option("--id-property", f.id_property, "Property holding the lot id (default: the feature's id)")
            ->group(pl);
        app.add_flag("--skip-invalid", f.skip_invalid, "Skip a bad lot or building with a warning instead of failing")
            ->group(pl);
        app.add_flag("--no-context", f.no_context, "Do not smooth parameters between neighbouring lots (eq. 5.4)")
            ->group(pl);
        app.add_flag(
               "--independent-lots", f.independent_lots,
               "Keep the spacing rule within each lot only; by default a plant closer than r(x) + r(y) to one "
               "of a neighbouring lot is dropped, a street lot, else the lot with the smaller id, keeping the spot")
            ->group(pl);
        app.add_option("--max-plants", f.max_plants,
                       "Refuse inputs that would need more plants than this (estimated from the lots' areas and mu "
                       "before any work)")
            ->check(CLI::Range(1.0, 1e12))
            ->group(pl);
        app.add_option("--threads", f.threads, "Worker threads (0 = all cores); the output does not depend on it")
            ->check(CLI::Range(0, 1024))
            ->group(pl);
        const std::string cs = "City scale";
        CLI::Option* shard_flag =
            app.add_option("--shard", f.shard,
                           "Place only shard K of N (K from 0, as SLURM_ARRAY_TASK_ID): the lots of its tiles, with "
                           "the halo their plants depend on; 'merge' joins the N outputs byte-identical to one run")
                ->group(cs);
        app.add_option("--shard-tile", f.shard_tile,
                       "With --shard: edge of the square tiles lots go to by their centre (metres in the work "
                       "frame; 0 = the largest of 16, 32 ... 1024 m that gives 8 N tiles); tiles go to shards in "
                       "Morton order, cut by estimated work")
            ->check(CLI::Range(0.0, 1.0e6))
            ->needs(shard_flag)
            ->group(cs);
        app.add_option("--shard-zoom", f.shard_zoom,
                       "With --shard: Web-Mercator (slippy map) tiles of this zoom level instead of --shard-tile "
                       "(lon/lat data)")
            ->check(CLI::Range(0, 30))
            ->needs(shard_flag)
            ->excludes("--shard-tile")
            ->group(cs);
        merge_command = gf::ppm::add_merge_subcommand(app, merge_flags, "plants", "ppm-place --shard K/N");
        app.add_flag_callback(
               "--help-params",
               [] {
                 print_params();
                 throw CLI::Success();
               },
               "List the PPM parameters with their ranges and exit")
            ->group(pl);
      },
      [&](gf::CommonOptions& common) {
        if (merge_command->parsed()) return gf::ppm::run_merge(merge_flags, common, "ppm-place", "plants");
        if (f.output.empty())
          throw gf::UsageError("--output", "is required: name the plants to write (-o PLANTS.geojson)");
        const bool osm = !f.osm_highways.empty();
        if (osm == !f.input.empty())
          throw gf::UsageError("", "give either -i LOTS.geojson or --osm-highways (with --osm-areas, --osm-buildings)");
        if (!osm && (!f.osm_areas.empty() || !f.osm_buildings.empty()))
          throw gf::UsageError("", "--osm-areas and --osm-buildings need --osm-highways");
        if (f.output == "-") common.quiet = true;
        const gf::io::VectorFormat output_format = gf::io::output_vector_format(f.output, f.gis.format);
        const gf::io::VectorFormat lots_format =
            f.lots_output.empty() ? output_format : gf::io::output_vector_format(f.lots_output, f.gis.format);
        std::optional<gf::ppm::ShardSpec> shard;
        gf::ppm::ShardRecord record;
        if (!f.shard.empty()) {
          shard = gf::ppm::parse_shard(f.shard);
          if (output_format != gf::io::VectorFormat::geojson)
            throw gf::UsageError("--shard",
                                 "a shard is written as GeoJSON, which the merge reads; choose the "
                                 "format at the merge (ppm-place merge ... -o PLANTS.gpkg)");
          if (!f.preview.empty())
            throw gf::UsageError("--shard", "--preview draws the whole site: write it from a run without --shard");
          record.spec = *shard;
          gf::ppm::shard_arguments(common.arguments, record);
        }
        auto warn = [&](const std::string& where, const std::string& what) { common.warn(where, what); };
        std::unique_ptr<tbb::global_control> threads;
        if (f.threads > 0)
          threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, f.threads);

        // Presets and species.
        const std::string zones_path = gf::config_file("zones.json");
        const Json builtin = gf::io::read_json_file(zones_path);
        const Json user = common.config.empty() ? Json() : gf::io::read_json_file(common.config);
        const gf::ppm::Presets presets = gf::ppm::make_presets(builtin, common.config.empty() ? nullptr : &user,
                                                               common.config, common.sets, zones_path);
        const gf::ppm::SpeciesCatalogue catalogue =
            gf::ppm::load_species(f.species.empty() ? gf::config_file("species.json") : f.species);

        // Inputs, all in one frame, each from its own CRS; output in the first's.
        std::vector<gf::io::GeoJsonDocument> docs;
        const std::pair<const std::string*, const char*> inputs[] = {{&f.input, "lots"},
                                                                     {&f.buildings, "buildings"},
                                                                     {&f.osm_highways, "highways"},
                                                                     {&f.osm_areas, "areas"},
                                                                     {&f.osm_buildings, "buildings"}};
        for (const auto& [path, role] : inputs)
          if (!path->empty())
            docs.push_back(gf::io::load_vector(*path, {"", path == &f.input ? f.gis.layer : "", role}));
        std::vector<const gf::io::GeoJsonDocument*> doc_ptrs;
        for (const auto& d : docs) doc_ptrs.push_back(&d);
        const gf::geo::Units units = f.units == "metres" ? gf::geo::Units::metres : gf::geo::Units::lonlat;
        const std::vector<gf::geo::Projection> projections = gf::io::choose_projections(doc_ptrs, units, f.gis.crs);
        const gf::geo::Projection& projection = projections.front();
        const int decimals = gf::io::output_decimals(docs.front(), projection);
        common.info("frame: " + projection.describe() + ", output with " + std::to_string(decimals) + " decimals");

        gf::ppm::Site site;
        gf::ppm::SiteOptions site_options{f.default_zone, f.skip_invalid, f.id_property};
        if (osm) {
          gf::ppm::OsmLayers layers;
          std::size_t k = 0;
          layers.highways = gf::io::read_features(docs[k], projections[k]);
          ++k;
          if (!f.osm_areas.empty()) layers.areas = gf::io::read_features(docs[k], projections[k]), ++k;
          if (!f.osm_buildings.empty()) layers.buildings = gf::io::read_features(docs[k], projections[k]), ++k;
          f.street.enabled = !f.no_street_lots;
          gf::ppm::site_from_osm(site, layers, f.road_clearance, f.street, warn);
        } else {
          for (std::size_t k = 0; k < docs.size(); ++k)
            gf::ppm::add_features(site, gf::io::read_features(docs[k], projections[k]), docs[k], projection,
                                  site_options, warn);
        }
        gf::ppm::attach_roads(site);
        gf::ppm::check_unique_lot_ids(site);
        if (site.lots.empty()) throw gf::InputError(docs.front().path, "no lots to plant");

        gf::ppm::PlacementOptions options;
        options.seed = common.seed;
        options.context = !f.no_context;
        options.spacing_across_lots = !f.independent_lots;
        options.max_plants = f.max_plants;
        const auto plans = gf::ppm::plan_lots(site, presets, catalogue, options);

        // The lots to place: all of them, or a shard's with its halo
        // (ppm/shard.h); `own` marks those whose plants are written.
        const gf::ppm::Site* work = &site;
        const std::vector<gf::ppm::LotPlan>* work_plans = &plans;
        std::vector<char> own(site.lots.size(), 1);
        gf::ppm::Site shard_site;
        std::vector<gf::ppm::LotPlan> shard_plans;
        std::vector<std::uint32_t> site_index;
        if (shard) {
          record.zoom = f.shard_zoom;
          record.tile = record.zoom >= 0 ? 0.0 : gf::ppm::shard_tile(site, shard->n, f.shard_tile);
          const std::vector<std::uint32_t> shard_of = gf::ppm::shard_of_lots(
              site, plans, shard->n, gf::ppm::lot_tiles(site, record.tile, record.zoom, projection));
          std::vector<std::uint32_t> mine;
          for (std::uint32_t l = 0; l < shard_of.size(); ++l)
            if (shard_of[l] == shard->k) mine.push_back(l);
          site_index = gf::ppm::placement_halo(site, plans, mine, options.spacing_across_lots);
          own.assign(site_index.size(), 0);
          for (std::size_t i = 0; i < site_index.size(); ++i) {
            shard_site.lots.push_back(site.lots[site_index[i]]);
            shard_plans.push_back(plans[site_index[i]]);
            own[i] = shard_of[site_index[i]] == shard->k;
          }
          shard_site.buildings = site.buildings;
          work = &shard_site;
          work_plans = &shard_plans;
          const std::string tiles = record.zoom >= 0 ? "Web-Mercator tiles of zoom " + std::to_string(record.zoom)
                                                     : "tiles of " + gf::io::Json(record.tile).dump() + " m";
          common.info("shard " + f.shard + ", " + tiles + ": " + std::to_string(mine.size()) + " of " +
                      std::to_string(site.lots.size()) + " lots, " + std::to_string(site_index.size() - mine.size()) +
                      " more in the halo");
        }
        gf::Progress progress(common.progress_mode());
        const auto plants = gf::ppm::place_plants(*work, *work_plans, catalogue, options, progress);

        std::size_t total = 0;
        for (std::size_t l = 0; l < plants.size(); ++l) {
          if (!own[l]) continue;
          total += plants[l].size();
          if (shard) record.lots.emplace_back(site_index[l], plants[l].size());
        }
        // The plants are written as they are turned into text, at commit:
        // the file is never whole in memory (GeoJSON; other formats collect it).
        const auto plant_features = [&](const auto& emit) {
          std::string text;
          for (std::size_t l = 0; l < work->lots.size(); ++l) {
            if (!own[l]) continue;
            for (std::size_t n = 0; n < plants[l].size(); ++n) {
              text.clear();
              gf::ppm::append_plant_feature(text, work->lots[l], n, plants[l][n], catalogue, projection, decimals);
              emit(text);
            }
          }
        };
        Json generator = {{"tool", "ppm-place"},
                          {"version", gf::version_string()},
                          {"args", shard ? gf::ppm::join_arguments(record.arguments) : common.command_line},
                          {"seed", common.seed},
                          {"frame", projection.describe()}};
        if (shard) {
          std::vector<std::string> files;
          for (const std::string* path :
               {&f.input, &f.buildings, &f.osm_highways, &f.osm_areas, &f.osm_buildings, &f.species, &common.config})
            if (!path->empty()) files.push_back(*path);
          files.push_back(zones_path);
          if (f.species.empty()) files.push_back(gf::config_file("species.json"));
          record.hash_inputs(files);
          record.lot_count = site.lots.size();
          record.crs = gf::io::OutputCrs::of(projection);
          generator["shard"] = record.to_json();
        }
        gf::OutputSet outputs;
        gf::io::add_vector_output(outputs, f.output, gf::io::FeatureProducer(plant_features), generator,
                                  gf::io::OutputCrs::of(projection), output_format, warn);
        if (!f.lots_output.empty()) {
          std::vector<Json> lots;
          for (std::size_t l = 0; l < site.lots.size(); ++l)
            lots.push_back(lot_feature(site.lots[l], plans[l], projection, decimals));
          for (const auto& b : site.buildings) lots.push_back(building_feature(b, projection, decimals));
          for (const auto& r : site.roads) lots.push_back(road_feature(r, projection, decimals));
          // The whole site's lots, the same from every shard (one of them writes it).
          Json lots_generator = generator;
          lots_generator.erase("shard");
          gf::io::add_vector_output(outputs, f.lots_output, lots, lots_generator, projection, lots_format, warn);
        }
        if (!f.preview.empty()) {
          gf::ppm::PreviewOptions po;
          po.max_side = f.preview_size;
          po.title = "ppm-place";
          outputs.add(f.preview, gf::ppm::render_preview(site, plans, plants, catalogue, po));
        }
        outputs.commit();
        common.info("placed " + std::to_string(total) + " plants in " +
                    std::to_string(std::count(own.begin(), own.end(), 1)) + " lots");
      });
}
