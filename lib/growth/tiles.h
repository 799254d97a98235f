// grow-trees --tiles DIR: the grown plants as an OGC 3D Tiles 1.1 tileset,
// so that 3D Tiles viewers (CesiumJS, loaders.gl) stream a city.
//
// Lots go to square tiles of `size` metres by their centre (a lot is never
// cut). Each tile holds four GLBs (growth/scene.h, without buildings),
// tiles/X_Y/{points,billboard,reduced,full}.glb, chained from coarse to fine
// with refine REPLACE: points (geometricError kPointsError), billboards,
// reduced, full (0). The root has no content; its children are the tiles,
// in (x, y) order. Frame: the scenes' (x east, y up, z south, metres from
// the scene origin), which 3D Tiles' y-up convention turns into the
// tileset's x east, y north, z up; bounding boxes are in that frame. For
// lon/lat data the root's "transform" places the origin on the WGS 84
// ellipsoid (height 0, ECEF; geo::Projection::local_to_ecef), else the
// tileset is in local metres without one. asset.extras holds the scenes'
// frame record (growth/scene.h scene_frame).
//
// Sharded runs write their tiles and a record of them (tile_records_json);
// the tileset of all records is the one-machine run's, byte for byte.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/polygon.h"
#include "growth/scene.h"

namespace gf::growth {

inline constexpr double kDefaultTileSize = 256.0;  // m
// Geometric errors (m) of a tile shown at each level instead of the full trees.
inline constexpr double kPointsError = 8.0;
inline constexpr double kBillboardError = 3.0;
inline constexpr double kReducedError = 1.0;

struct TileKey {
  std::int64_t x = 0, y = 0;
  bool operator<(const TileKey& o) const { return x != o.x ? x < o.x : y < o.y; }
  bool operator==(const TileKey& o) const { return x == o.x && y == o.y; }
  std::string name() const;  // "X_Y", e.g. "-3_12"
};

TileKey tile_of(geo::Vec2 lot_centre, double size);

// One tile of a tileset: its key, plants and bounds in the tileset frame
// (min x, y, z, max x, y, z).
struct TileRecord {
  TileKey key;
  std::size_t plants = 0;
  std::array<double, 6> bounds{1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
  // Extends the bounds by a grown plant: every vertex of its meshes, and
  // the square a billboard of its crown's width sweeps, turned.
  void add(const Grown& g, geo::Vec2 origin);
};

// The GLB file of a tile at a level of detail, relative to the tileset: "tiles/X_Y/full.glb".
std::string tile_file(const TileKey& key, Lod lod);

// What the tileset needs besides the tiles, the same in every shard.
struct TilesetFrame {
  double tile_size = kDefaultTileSize;
  std::string generator;
  nlohmann::json asset_extras;                      // scene_frame
  std::optional<std::array<double, 16>> transform;  // lon/lat data: local_to_ecef of the scene origin
};

// tileset.json's text (3D Tiles 1.1), tiles in key order.
std::string tileset_json(std::vector<TileRecord> tiles, const TilesetFrame& frame);

// A shard's record of its tiles, and back (InputError naming `path`).
nlohmann::json tile_records_json(const std::vector<TileRecord>& tiles, const TilesetFrame& frame);
std::vector<TileRecord> tile_records_from_json(const nlohmann::json& j, TilesetFrame& frame, const std::string& path);

// The tileset of a sharded run's folder: every record in FOLDER/shards/
// checked (all N present, one run, each tile in one shard, its GLBs there)
// and their tiles joined, as tileset_json writes them. InputError naming
// the record or the missing shard ("shard 1/3") otherwise.
std::string merge_tile_records(const std::string& folder, std::size_t& tile_count, std::size_t& shard_count);

}  // namespace gf::growth
