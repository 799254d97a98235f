// grow-trees: grows the plants placed by ppm-place (thesis 5.4.6) into
// branching skeletons, lot by lot, and writes them as a glTF 2.0 scene (GLB)
// at one or all levels of detail, optionally with the skeletons as JSON and
// a preview PNG.
//
// Output frame: glTF's y up, metres: x east, y up, z south (= -north). The
// scene origin is the lots' frame (UTM easting/northing, or the planar
// metres of --units metres) shifted to the whole metres nearest the centre
// of the bounding box of all lots and buildings (not only the --only ones,
// so that subsets line up); asset.extras records frame, crs, utm_zone,
// origin_easting, origin_northing and, for lon/lat input, origin_lon and
// origin_lat. One node per plant, named by its plant id, translated to its
// trunk base, extras {plant_id, lot_id, species, age, pruning}; buildings are
// one node "buildings" (footprint prisms; a building without height is
// kDefaultBuildingHeight metres).
//
// Levels of detail (--lod): full (bark cylinders and leaf quads), reduced,
// billboard (one node per species, "billboards/SPECIES", holding a shared
// unit mesh of crossed quads instanced with EXT_mesh_gpu_instancing, one
// instance per plant, scaled to its crown; extras.plants lists the plant ids
// in instance order), points (one point per leaf cluster). `all` writes
// full to -o and SCENE-reduced.glb, SCENE-billboard.glb, SCENE-points.glb
// next to it.
//
// Bad plants (not a point, unknown lot, outside its lot by more than 1 cm,
// unknown species, age outside (0, 500] years, height outside [0, 150] m,
// pruning outside (0, 1]) are errors (exit 1, nothing written), or with
// --skip-invalid skipped with a warning.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/output.h"
#include "core/paths.h"
#include "core/rng.h"
#include "core/tool.h"
#include "growth/grow.h"
#include "growth/skeleton_json.h"
#include "growth/tree_mesh.h"
#include "io/canvas.h"
#include "io/geojson.h"
#include "io/gltf.h"
#include "io/render.h"
#include "ppm/site.h"
#include "ppm/species.h"

namespace {

using gf::io::Json;
namespace gltf = gf::io::gltf;

constexpr double kDefaultBuildingHeight = 10.0;  // m, for buildings without "height"
constexpr double kMaxPlantHeight = 150.0;        // m
constexpr double kLotTolerance = 0.01;           // m: plant positions are rounded in the file
constexpr double kObstacleReach = 30.0;          // m: buildings this near a lot are its obstacles

struct Flags {
  std::string input, lots, buildings, output, skeleton_json, preview, species, only;
  std::string lod = "full";
  std::string units = "lonlat";
  std::string id_property;
  bool skip_invalid = false;
  int threads = 0;
  int preview_size = 1200;
};

struct PlantIn {
  gf::growth::GrowthPlant plant;
  std::string lot_id;
  int species = -1;  // catalogue index
};

double number_or(const Json& props, const char* key, double fallback, const std::string& where) {
  if (!props.contains(key) || props[key].is_null()) return fallback;
  if (!props[key].is_number()) throw gf::InputError(where, std::string("'") + key + "' must be a number");
  return props[key].get<double>();
}

std::string string_of(const Json& props, const char* key) {
  if (!props.contains(key) || !props[key].is_string()) return "";
  return props[key].get<std::string>();
}

// Reads and checks the plants; returns them grouped by lot index.
std::vector<std::vector<PlantIn>> read_plants(const std::vector<gf::io::Feature>& features, const gf::ppm::Site& site,
                                              const gf::ppm::SpeciesCatalogue& catalogue, double max_age,
                                              bool skip_invalid, const gf::CommonOptions& common) {
  std::map<std::string, std::size_t> lot_index;
  for (std::size_t l = 0; l < site.lots.size(); ++l) lot_index[site.lots[l].id] = l;
  std::vector<std::vector<PlantIn>> out(site.lots.size());
  std::set<std::string> ids;
  std::size_t skipped = 0;
  for (const gf::io::Feature& f : features) {
    try {
      if (f.kind != gf::io::GeometryKind::point || f.points.size() != 1)
        throw gf::InputError(f.where, "a plant must be a Point");
      PlantIn p;
      p.plant.id = f.id.empty() ? string_of(f.properties, "id") : f.id;
      if (p.plant.id.empty()) throw gf::InputError(f.where, "plant has no id");
      if (!ids.insert(p.plant.id).second) throw gf::InputError(f.where, "plant id '" + p.plant.id + "' is repeated");
      p.lot_id = string_of(f.properties, "lot_id");
      const auto lot = lot_index.find(p.lot_id);
      if (lot == lot_index.end()) throw gf::InputError(f.where, "plant's lot_id '" + p.lot_id + "' is not a lot");
      p.plant.position = f.points[0];
      const gf::ppm::Lot& l = site.lots[lot->second];
      if (!gf::geo::contains(l.shape, p.plant.position) &&
          gf::geo::distance_to_boundary(l.shape, p.plant.position) > kLotTolerance)
        throw gf::InputError(f.where, "plant lies outside its lot '" + l.id + "'");
      p.plant.species = string_of(f.properties, "species");
      p.species = catalogue.find(p.plant.species);
      if (p.species < 0) throw gf::InputError(f.where, "unknown species '" + p.plant.species + "'");
      p.plant.age = number_or(f.properties, "age", -1.0, f.where);
      if (!(p.plant.age > 0.0 && p.plant.age <= max_age))
        throw gf::InputError(f.where, "age must be in (0, " + std::to_string(int(max_age)) + "] years");
      p.plant.pruning = number_or(f.properties, "pruning", 1.0, f.where);
      if (!(p.plant.pruning > 0.0 && p.plant.pruning <= 1.0))
        throw gf::InputError(f.where, "pruning must be in (0, 1]");
      const double height = number_or(f.properties, "height", 0.0, f.where);
      if (!(height >= 0.0 && height <= kMaxPlantHeight))
        throw gf::InputError(f.where, "height must be in [0, 150] m");
      p.plant.seed = gf::derive_seed(common.seed, p.plant.id);
      out[lot->second].push_back(std::move(p));
    } catch (const gf::InputError& e) {
      if (!skip_invalid) throw;
      common.warn(e.where(), std::string(e.what()) + "; skipped");
      ++skipped;
    }
  }
  if (skipped) common.warn("", std::to_string(skipped) + " plants skipped");
  return out;
}


std::string with_suffix(const std::string& path, const std::string& suffix) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return has_ext ? path.substr(0, dot) + suffix + path.substr(dot) : path + suffix + ".glb";
}

gltf::Primitive primitive(const gf::growth::Mesh& m, gltf::Mode mode, int material) {
  gltf::Primitive p;
  p.mode = mode;
  p.positions = m.positions;
  p.normals = m.normals;
  if (mode == gltf::Mode::triangles) {
    p.uv = m.uv;
    p.indices = m.indices;
  }
  p.material = material;
  gltf::z_up_to_y_up(p.positions);
  gltf::z_up_to_y_up(p.normals);
  return p;
}

// Everything the scenes are built from, in output order.
struct Grown {
  const PlantIn* in;
  const gf::growth::Skeleton* skeleton;
  gf::growth::TreeMeshes meshes;
};

struct SceneParts {
  Json asset_extras;
  std::string generator;
  gf::geo::Vec2 origin;
  std::vector<const gf::ppm::Building*> buildings;
  const gf::ppm::SpeciesCatalogue* catalogue;
};

enum class Lod { full, reduced, billboard, points };

std::string build_scene(Lod lod, const std::vector<Grown>& grown, const SceneParts& parts) {
  gltf::Scene scene;
  scene.generator = parts.generator;
  scene.asset_extras = parts.asset_extras;
  scene.asset_extras["lod"] = lod == Lod::full ? "full" : lod == Lod::reduced ? "reduced"
                              : lod == Lod::billboard                         ? "billboard"
                                                                              : "points";
  const int bark = scene.add_material({"bark", {gltf::srgb_to_linear(92), gltf::srgb_to_linear(64),
                                                gltf::srgb_to_linear(45), 1.0}, 0.95, false});
  std::map<int, int> leaf_material;  // species index -> material
  for (const Grown& g : grown)
    if (!leaf_material.count(g.in->species)) leaf_material[g.in->species] = -1;
  for (auto& [species, material] : leaf_material) {
    const auto& sp = parts.catalogue->species[static_cast<std::size_t>(species)];
    material = scene.add_material({"leaves/" + sp.id,
                                   {gltf::srgb_to_linear(sp.colour[0]), gltf::srgb_to_linear(sp.colour[1]),
                                    gltf::srgb_to_linear(sp.colour[2]), 1.0},
                                   0.8, true});
  }
  auto base_of = [&](const Grown& g) {
    return gltf::z_up_to_y_up(g.skeleton->base.x - parts.origin.x, g.skeleton->base.y - parts.origin.y,
                              g.skeleton->base.z);
  };

  if (lod == Lod::billboard) {
    std::map<int, std::pair<gltf::Instances, Json>> per_species;
    for (const Grown& g : grown) {
      auto& [inst, ids] = per_species[g.in->species];
      const auto t = base_of(g);
      inst.translations.insert(inst.translations.end(), {float(t[0]), float(t[1]), float(t[2])});
      // A turn about the vertical from the plant's seed, so that rows differ.
      const double a = 3.141592653589793 * static_cast<double>(g.in->plant.seed >> 11) * 0x1.0p-53;
      inst.rotations.insert(inst.rotations.end(), {0.0f, float(std::sin(a)), 0.0f, float(std::cos(a))});
      const auto& lo = g.meshes.crown_min;
      const auto& hi = g.meshes.crown_max;
      const double w = std::max({hi.x - lo.x, hi.y - lo.y, 0.1}), h = std::max(hi.z, 0.1);
      inst.scales.insert(inst.scales.end(), {float(w), float(h), float(w)});
      if (ids.is_null()) ids = Json::array();
      ids.push_back(g.in->plant.id);
    }
    for (auto& [species, entry] : per_species) {
      const std::string& id = parts.catalogue->species[static_cast<std::size_t>(species)].id;
      const int mesh = scene.add_mesh(
          {"billboard/" + id, {primitive(gf::growth::unit_billboard(), gltf::Mode::triangles, leaf_material[species])}});
      gltf::Node n;
      n.name = "billboards/" + id;
      n.mesh = mesh;
      n.extras = {{"species", id}, {"plants", entry.second}};
      n.instances = std::move(entry.first);
      scene.roots.push_back(scene.add_node(std::move(n)));
    }
  } else {
    for (const Grown& g : grown) {
      gltf::Mesh mesh{g.in->plant.id, {}};
      const int leaf = leaf_material[g.in->species];
      const auto& m = g.meshes;
      if (lod == Lod::full) {
        mesh.primitives = {primitive(m.bark, gltf::Mode::triangles, bark), primitive(m.leaves, gltf::Mode::triangles, leaf)};
      } else if (lod == Lod::reduced) {
        mesh.primitives = {primitive(m.reduced_bark, gltf::Mode::triangles, bark),
                           primitive(m.reduced_leaves, gltf::Mode::triangles, leaf)};
      } else {
        mesh.primitives = {primitive(m.points, gltf::Mode::points, leaf)};
      }
      gltf::Node n;
      n.name = g.in->plant.id;
      n.mesh = scene.add_mesh(std::move(mesh));
      n.translation = base_of(g);
      n.extras = {{"plant_id", g.in->plant.id}, {"lot_id", g.in->lot_id}, {"species", g.in->plant.species},
                  {"age", g.in->plant.age}, {"pruning", g.in->plant.pruning}};
      scene.roots.push_back(scene.add_node(std::move(n)));
    }
  }

  if (!parts.buildings.empty()) {
    gf::growth::Mesh walls;
    for (const gf::ppm::Building* b : parts.buildings)
      for (const gf::geo::Polygon& poly : b->footprint)
        gf::growth::extrude_footprint(walls, poly, b->height.value_or(kDefaultBuildingHeight), parts.origin);
    const int material = scene.add_material({"buildings", {0.6, 0.6, 0.6, 1.0}, 0.9, false});
    gltf::Node n;
    n.name = "buildings";
    n.mesh = scene.add_mesh({"buildings", {primitive(walls, gltf::Mode::triangles, material)}});
    n.extras = {{"count", parts.buildings.size()}, {"default_height", kDefaultBuildingHeight}};
    scene.roots.push_back(scene.add_node(std::move(n)));
  }
  return gltf::write_glb(scene);
}

// A ray-traced view (Embree) of the grown plants with their buildings on
// the ground, from the south-south-west.
std::string render_preview(const std::vector<Grown>& grown, const SceneParts& parts, int size) {
  std::vector<gf::io::RenderMesh> meshes;
  auto add = [&](const gf::growth::Mesh& m, gf::geo::Vec2 offset, double z, gf::io::Rgb colour) {
    if (m.indices.empty()) return;
    gf::io::RenderMesh r;
    r.colour = colour;
    r.indices = m.indices;
    r.positions = m.positions;
    for (std::size_t k = 0; k + 2 < r.positions.size(); k += 3) {
      r.positions[k] += static_cast<float>(offset.x);
      r.positions[k + 1] += static_cast<float>(offset.y);
      r.positions[k + 2] += static_cast<float>(z);
    }
    meshes.push_back(std::move(r));
  };
  for (const Grown& g : grown) {
    const gf::geo::Vec2 base{g.skeleton->base.x - parts.origin.x, g.skeleton->base.y - parts.origin.y};
    const auto& c = parts.catalogue->species[static_cast<std::size_t>(g.in->species)].colour;
    add(g.meshes.bark, base, g.skeleton->base.z, {112, 84, 60});
    add(g.meshes.leaves, base, g.skeleton->base.z, {c[0], c[1], c[2]});
  }
  gf::growth::Mesh walls;
  for (const gf::ppm::Building* b : parts.buildings)
    for (const gf::geo::Polygon& poly : b->footprint)
      gf::growth::extrude_footprint(walls, poly, b->height.value_or(kDefaultBuildingHeight), parts.origin);
  add(walls, {0, 0}, 0.0, {205, 200, 192});
  gf::io::RenderOptions view;
  view.width = size;
  view.height = std::max(64, size * 2 / 3);
  return gf::io::render_png(meshes, view);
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
        app.add_option("-i,--input", f.input, "Plants GeoJSON (as written by ppm-place)")->required()->group(io);
        app.add_option("--lots", f.lots, "Lots GeoJSON (e.g. ppm-place --lots-output; may hold buildings)")
            ->required()->group(io);
        app.add_option("--buildings", f.buildings, "Buildings GeoJSON (kind: building, height in m)")->group(io);
        app.add_option("-o,--output", f.output, "Scene GLB to write ('-' = standard output)")->required()->group(io);
        app.add_option("--lod", f.lod,
                       "Level of detail: full, reduced, billboard, points, or all (full to -o, the others to "
                       "SCENE-reduced.glb, SCENE-billboard.glb, SCENE-points.glb)")
            ->check(CLI::IsMember({"full", "reduced", "billboard", "points", "all"}))->group(io);
        app.add_option("--skeleton-json", f.skeleton_json, "Also write the skeletons (nodes, parents, radii) as JSON")
            ->group(io);
        app.add_option("--preview", f.preview, "Also write a PNG: the grown lots with their buildings, ray-traced (Embree)")->group(io);
        app.add_option("--preview-size", f.preview_size, "Longer side of the preview, pixels")
            ->check(CLI::Range(64, 16384))->group(io);
        app.add_option("--units", f.units, "Coordinates of the inputs: lonlat (WGS84 degrees) or metres (planar)")
            ->check(CLI::IsMember({"lonlat", "metres"}))->group(io);
        const std::string gr = "Growth";
        app.add_option("--species", f.species, "Species catalogue JSON (default: configs/species.json)")->group(gr);
        app.add_option("--only", f.only, "Grow only these lots (comma-separated lot ids)")->group(gr);
        app.add_option("--id-property", f.id_property, "Property holding the lot id (default: the feature's id)")
            ->group(gr);
        app.add_flag("--skip-invalid", f.skip_invalid,
                     "Skip a bad plant, lot or building with a warning instead of failing")->group(gr);
        app.add_option("--threads", f.threads, "Worker threads (0 = all cores); the output does not depend on it")
            ->check(CLI::Range(0, 1024))->group(gr);
      },
      [&](gf::CommonOptions& common) {
        if (f.output == "-") {
          if (f.lod == "all") throw gf::UsageError("", "--lod all writes several files: give -o SCENE.glb");
          common.quiet = true;
        }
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
        docs.push_back(gf::io::load_geojson(f.lots));
        if (!f.buildings.empty()) docs.push_back(gf::io::load_geojson(f.buildings));
        const gf::io::GeoJsonDocument plants_doc = gf::io::load_geojson(f.input);
        std::vector<const gf::io::GeoJsonDocument*> doc_ptrs;
        for (const auto& d : docs) doc_ptrs.push_back(&d);
        const gf::geo::Units units = f.units == "metres" ? gf::geo::Units::metres : gf::geo::Units::lonlat;
        const gf::geo::Projection projection = gf::io::choose_projection(doc_ptrs, units);
        common.info("frame: " + projection.describe());

        gf::ppm::Site site;
        const gf::ppm::SiteOptions site_options{"other", f.skip_invalid, f.id_property};
        for (const auto& d : docs)
          gf::ppm::add_features(site, gf::io::read_features(d, projection), d, projection, site_options, warn);
        gf::ppm::check_unique_lot_ids(site);
        if (site.lots.empty()) throw gf::InputError(f.lots, "no lots");

        gf::growth::GrowthOptions growth_options;
        const auto by_lot = read_plants(gf::io::read_features(plants_doc, projection), site, catalogue,
                                        growth_options.max_age, f.skip_invalid, common);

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
        gf::geo::Box all;
        for (const auto& l : site.lots) all.extend(l.box);
        for (const auto& b : site.buildings) all.extend(b.box);
        SceneParts parts;
        parts.catalogue = &catalogue;
        parts.origin = {std::round(0.5 * (all.min.x + all.max.x)), std::round(0.5 * (all.min.y + all.max.y))};
        parts.generator = std::string("gestalt-forest grow-trees ") + gf::version_string();
        Json frame = {{"frame", "glTF y up, metres: x east, y up, z south; origin at (origin_easting, "
                                "origin_northing) of the crs, ground at y = 0"},
                      {"crs", projection.describe()},
                      {"origin_easting", parts.origin.x},
                      {"origin_northing", parts.origin.y},
                      {"seed", common.seed}};
        if (projection.units() == gf::geo::Units::lonlat) {
          const gf::geo::Vec2 ll = projection.reverse(parts.origin);
          frame["utm_zone"] = std::to_string(projection.zone()) + (projection.north() ? "N" : "S");
          frame["origin_lon"] = gf::io::round_to(ll.x, 9);
          frame["origin_lat"] = gf::io::round_to(ll.y, 9);
        }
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
              obstacles[k].push_back({poly, bl.height.value_or(kDefaultBuildingHeight)});
          }
        for (std::size_t b = 0; b < site.buildings.size(); ++b)
          if (f.only.empty() || building_shown[b]) parts.buildings.push_back(&site.buildings[b]);

        // Grow the lots in parallel; results land in lot order.
        std::size_t plant_count = 0;
        for (std::size_t l : lots) plant_count += by_lot[l].size();
        common.info("growing " + std::to_string(plant_count) + " plants in " + std::to_string(lots.size()) + " lots");
        std::vector<std::vector<gf::growth::Skeleton>> skeletons(lots.size());
        std::vector<std::vector<gf::growth::TreeMeshes>> meshes(lots.size());
        gf::Progress progress(common.progress_mode());
        progress.begin("grow", plant_count);
        tbb::parallel_for(std::size_t{0}, lots.size(), [&](std::size_t k) {
          const auto& in = by_lot[lots[k]];
          if (in.empty()) return;
          std::vector<gf::growth::GrowthPlant> plants;
          std::vector<gf::growth::GrowthParams> per_plant;
          for (const PlantIn& p : in) {
            plants.push_back(p.plant);
            per_plant.push_back(params[static_cast<std::size_t>(p.species)]);
          }
          skeletons[k] = gf::growth::grow_lot(plants, obstacles[k], per_plant, growth_options);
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

        std::vector<Grown> grown;
        for (std::size_t k = 0; k < lots.size(); ++k)
          for (std::size_t i = 0; i < skeletons[k].size(); ++i)
            grown.push_back({&by_lot[lots[k]][i], &skeletons[k][i], std::move(meshes[k][i])});

        gf::OutputSet outputs;
        if (f.lod == "all") {
          outputs.add(f.output, build_scene(Lod::full, grown, parts));
          outputs.add(with_suffix(f.output, "-reduced"), build_scene(Lod::reduced, grown, parts));
          outputs.add(with_suffix(f.output, "-billboard"), build_scene(Lod::billboard, grown, parts));
          outputs.add(with_suffix(f.output, "-points"), build_scene(Lod::points, grown, parts));
        } else {
          const Lod lod = f.lod == "reduced" ? Lod::reduced : f.lod == "billboard" ? Lod::billboard
                          : f.lod == "points"  ? Lod::points : Lod::full;
          outputs.add(f.output, build_scene(lod, grown, parts));
        }
        if (!f.skeleton_json.empty()) {
          std::vector<const gf::growth::Skeleton*> list;
          for (const Grown& g : grown) list.push_back(g.skeleton);
          Json skeleton_frame = frame;
          skeleton_frame["frame"] = "the lots' frame, metres: x east (easting), y north (northing), z up from the ground";
          outputs.add(f.skeleton_json, gf::growth::skeletons_to_json(list, skeleton_frame));
        }
        if (!f.preview.empty()) outputs.add(f.preview, render_preview(grown, parts, f.preview_size));
        outputs.commit();
        common.info("grew " + std::to_string(grown.size()) + " plants in " + std::to_string(lots.size()) + " lots");
      },
      /*presets=*/false);
}
