#include "growth/scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "io/geojson.h"
#include "io/gltf.h"
#include "io/render.h"

namespace gf::growth {

namespace {

using io::Json;
namespace gltf = io::gltf;

gltf::Primitive primitive(const Mesh& m, gltf::Mode mode, int material) {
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

// The buildings' footprint prisms, relative to `origin`.
Mesh building_walls(const std::vector<const ppm::Building*>& buildings, geo::Vec2 origin) {
  Mesh walls;
  for (const ppm::Building* b : buildings)
    for (const geo::Polygon& poly : b->footprint)
      extrude_footprint(walls, poly, b->height.value_or(kDefaultBuildingHeight), origin);
  return walls;
}

}  // namespace

geo::Vec2 scene_origin(const ppm::Site& site) {
  geo::Box all;
  for (const auto& l : site.lots) all.extend(l.box);
  for (const auto& b : site.buildings) all.extend(b.box);
  return {std::round(0.5 * (all.min.x + all.max.x)), std::round(0.5 * (all.min.y + all.max.y))};
}

Json scene_frame(const geo::Projection& projection, geo::Vec2 origin, std::uint64_t seed) {
  Json frame = {{"frame",
                 "glTF y up, metres: x east, y up, z south; origin at (origin_easting, "
                 "origin_northing) of the crs, ground at y = 0"},
                {"crs", projection.describe()},
                {"origin_easting", origin.x},
                {"origin_northing", origin.y},
                {"seed", seed}};
  if (projection.units() == geo::Units::lonlat) {
    const geo::Vec2 ll = projection.lonlat(origin);
    if (!projection.custom_work_crs())
      frame["utm_zone"] = std::to_string(projection.zone()) + (projection.north() ? "N" : "S");
    frame["origin_lon"] = io::round_to(ll.x, 9);
    frame["origin_lat"] = io::round_to(ll.y, 9);
  }
  return frame;
}

std::string build_scene(Lod lod, const std::vector<Grown>& grown, const SceneParts& parts) {
  gltf::Scene scene;
  scene.generator = parts.generator;
  scene.asset_extras = parts.asset_extras;
  scene.asset_extras["lod"] = lod == Lod::full        ? "full"
                              : lod == Lod::reduced   ? "reduced"
                              : lod == Lod::billboard ? "billboard"
                                                      : "points";
  const int bark = scene.add_material(
      {"bark", {gltf::srgb_to_linear(92), gltf::srgb_to_linear(64), gltf::srgb_to_linear(45), 1.0}, 0.95, false});
  std::map<int, int> leaf_material;  // species index -> material
  for (const Grown& g : grown)
    if (!leaf_material.count(g.in->species)) leaf_material[g.in->species] = -1;
  for (auto& [species, material] : leaf_material) {
    const auto& sp = parts.catalogue->species[static_cast<std::size_t>(species)];
    material = scene.add_material({"leaves/" + sp.id,
                                   {gltf::srgb_to_linear(sp.colour[0]), gltf::srgb_to_linear(sp.colour[1]),
                                    gltf::srgb_to_linear(sp.colour[2]), 1.0},
                                   0.8,
                                   true});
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
          {"billboard/" + id, {primitive(unit_billboard(), gltf::Mode::triangles, leaf_material[species])}});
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
        mesh.primitives = {primitive(m.bark, gltf::Mode::triangles, bark),
                           primitive(m.leaves, gltf::Mode::triangles, leaf)};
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
      n.extras = {{"plant_id", g.in->plant.id},
                  {"lot_id", g.in->lot_id},
                  {"species", g.in->plant.species},
                  {"age", g.in->plant.age},
                  {"pruning", g.in->plant.pruning}};
      scene.roots.push_back(scene.add_node(std::move(n)));
    }
  }

  if (!parts.buildings.empty()) {
    const Mesh walls = building_walls(parts.buildings, parts.origin);
    const int material = scene.add_material({"buildings", {0.6, 0.6, 0.6, 1.0}, 0.9, false});
    gltf::Node n;
    n.name = "buildings";
    n.mesh = scene.add_mesh({"buildings", {primitive(walls, gltf::Mode::triangles, material)}});
    n.extras = {{"count", parts.buildings.size()}, {"default_height", kDefaultBuildingHeight}};
    scene.roots.push_back(scene.add_node(std::move(n)));
  }
  return gltf::write_glb(scene);
}

std::string render_preview(const std::vector<Grown>& grown, const SceneParts& parts, int size) {
  std::vector<io::RenderMesh> meshes;
  auto add = [&](const Mesh& m, geo::Vec2 offset, double z, io::Rgb colour) {
    if (m.indices.empty()) return;
    io::RenderMesh r;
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
    const geo::Vec2 base{g.skeleton->base.x - parts.origin.x, g.skeleton->base.y - parts.origin.y};
    const auto& c = parts.catalogue->species[static_cast<std::size_t>(g.in->species)].colour;
    add(g.meshes.bark, base, g.skeleton->base.z, {112, 84, 60});
    add(g.meshes.leaves, base, g.skeleton->base.z, {c[0], c[1], c[2]});
  }
  add(building_walls(parts.buildings, parts.origin), {0, 0}, 0.0, {205, 200, 192});
  io::RenderOptions view;
  view.width = size;
  view.height = std::max(64, size * 2 / 3);
  return io::render_png(meshes, view);
}

}  // namespace gf::growth
