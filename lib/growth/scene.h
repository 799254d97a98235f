// The grown plants of grow-trees as a glTF 2.0 scene (GLB, io/gltf.h) at
// one level of detail, and as a ray-traced preview (io/render.h).
//
// Output frame: glTF's y up, metres: x east, y up, z south (= -north). The
// scene origin is the lots' frame (UTM easting/northing, or the planar
// metres of --units metres) shifted to the whole metres nearest the centre
// of the bounding box of all lots and buildings of the site (scene_origin;
// not only the lots grown, so that subsets line up); asset.extras
// (scene_frame) records frame, crs, origin_easting, origin_northing, seed
// and, for lon/lat input, utm_zone, origin_lon and origin_lat; build_scene
// adds lod. One node per plant, named by its plant id, translated to its
// trunk base, extras {plant_id, lot_id, species, age, pruning}; buildings
// are one node "buildings" (footprint prisms; a building without height is
// kDefaultBuildingHeight metres), extras {count, default_height}.
// Materials: "bark", one "leaves/SPECIES" per species grown, "buildings".
//
// Levels of detail (Lod): full (bark cylinders and leaf quads), reduced,
// billboard (one node per species, "billboards/SPECIES", holding a shared
// unit mesh of crossed quads instanced with EXT_mesh_gpu_instancing, one
// instance per plant, scaled to its crown and turned about the vertical by
// an angle from the plant's seed; extras.plants lists the plant ids in
// instance order), points (one point per leaf cluster). growth/tree_mesh.h
// describes the meshes.
//
// The preview: the full LoD's bark and leaves (in the species' colour) and
// the buildings, ray-traced from the south-south-west; PNG bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/polygon.h"
#include "geo/projection.h"
#include "growth/plants_input.h"
#include "growth/skeleton.h"
#include "growth/tree_mesh.h"
#include "ppm/site.h"
#include "ppm/species.h"

namespace gf::growth {

inline constexpr double kDefaultBuildingHeight = 10.0;  // m, for buildings without "height"

// One grown plant; the scenes are built from these, in output order.
struct Grown {
  const PlantInput* in = nullptr;
  const Skeleton* skeleton = nullptr;
  TreeMeshes meshes;
};

// Everything else a scene is built from.
struct SceneParts {
  nlohmann::json asset_extras;  // scene_frame
  std::string generator;
  geo::Vec2 origin;  // scene_origin
  std::vector<const ppm::Building*> buildings;
  const ppm::SpeciesCatalogue* catalogue = nullptr;
};

enum class Lod { full, reduced, billboard, points };

// The whole metres nearest the centre of the bounding box of all lots and
// buildings of `site`, in the lots' frame.
geo::Vec2 scene_origin(const ppm::Site& site);

// asset.extras of a scene with its origin at `origin` of `projection`'s frame.
nlohmann::json scene_frame(const geo::Projection& projection, geo::Vec2 origin, std::uint64_t seed);

// GLB bytes.
std::string build_scene(Lod lod, const std::vector<Grown>& grown, const SceneParts& parts);

// PNG bytes, `size` pixels wide and max(64, size * 2 / 3) high. Throws
// InputError when there is nothing to draw.
std::string render_preview(const std::vector<Grown>& grown, const SceneParts& parts, int size);

}  // namespace gf::growth
