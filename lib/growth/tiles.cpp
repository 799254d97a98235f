#include "growth/tiles.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "io/geojson.h"
#include "ppm/shard.h"

namespace gf::growth {

using Json = nlohmann::json;

std::string TileKey::name() const { return std::to_string(x) + "_" + std::to_string(y); }

TileKey tile_of(geo::Vec2 lot_centre, double size) {
  return {static_cast<std::int64_t>(std::floor(lot_centre.x / size)),
          static_cast<std::int64_t>(std::floor(lot_centre.y / size))};
}

void TileRecord::add(const Grown& g, geo::Vec2 origin) {
  const Vec3& b = g.skeleton->base;
  const double x = b.x - origin.x, y = b.y - origin.y;
  // Every vertex of every level (bark cylinders reach past the nodes) ...
  std::array<double, 6> tree{x, y, b.z, x, y, b.z};
  const TreeMeshes& m = g.meshes;
  for (const Mesh* mesh : {&m.bark, &m.leaves, &m.reduced_bark, &m.reduced_leaves, &m.points})
    for (std::size_t v = 0; v + 2 < mesh->positions.size(); v += 3) {
      const double p[3] = {x + mesh->positions[v], y + mesh->positions[v + 1], b.z + mesh->positions[v + 2]};
      for (std::size_t i = 0; i < 3; ++i) {
        tree[i] = std::min(tree[i], p[i]);
        tree[i + 3] = std::max(tree[i + 3], p[i]);
      }
    }
  // ... and the billboard: crossed quads of the crown's width about the
  // base, turned by any angle, as tall as the crown.
  const Vec3 &lo = m.crown_min, &hi = m.crown_max;
  const double reach = 0.5 * std::max({hi.x - lo.x, hi.y - lo.y, 0.1}) * std::sqrt(2.0);
  tree[0] = std::min(tree[0], x - reach);
  tree[1] = std::min(tree[1], y - reach);
  tree[3] = std::max(tree[3], x + reach);
  tree[4] = std::max(tree[4], y + reach);
  tree[5] = std::max(tree[5], b.z + std::max(hi.z, 0.1));
  for (std::size_t i = 0; i < 3; ++i) {
    bounds[i] = std::min(bounds[i], tree[i]);
    bounds[i + 3] = std::max(bounds[i + 3], tree[i + 3]);
  }
  ++plants;
}

std::string tile_file(const TileKey& key, Lod lod) {
  const char* name = lod == Lod::full        ? "full"
                     : lod == Lod::reduced   ? "reduced"
                     : lod == Lod::billboard ? "billboard"
                                             : "points";
  return "tiles/" + key.name() + "/" + name + ".glb";
}

namespace {

// A 3D Tiles box: centre and three half-axes, rounded to the millimetre
// outward so that the box still holds what it bounds.
Json box_json(const std::array<double, 6>& b) {
  Json box = Json::array();
  std::array<double, 3> half{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double lo = std::floor(b[i] * 1000.0), hi = std::ceil(b[i + 3] * 1000.0);  // whole millimetres
    box.push_back((lo + hi) / 2000.0);
    half[i] = (hi - lo) / 2000.0;
  }
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) box.push_back(i == j ? half[i] : 0.0);
  return box;
}

Json tile_json(const TileRecord& t) {
  const Json box = {{"box", box_json(t.bounds)}};
  auto level = [&](Lod lod, double error) {
    return Json{{"boundingVolume", box}, {"geometricError", error}, {"content", {{"uri", tile_file(t.key, lod)}}}};
  };
  Json full = level(Lod::full, 0.0);
  Json reduced = level(Lod::reduced, kReducedError);
  reduced["children"] = Json::array({std::move(full)});
  Json billboard = level(Lod::billboard, kBillboardError);
  billboard["children"] = Json::array({std::move(reduced)});
  Json points = level(Lod::points, kPointsError);
  points["refine"] = "REPLACE";
  points["children"] = Json::array({std::move(billboard)});
  return points;
}

}  // namespace

std::string tileset_json(std::vector<TileRecord> tiles, const TilesetFrame& frame) {
  std::sort(tiles.begin(), tiles.end(), [](const TileRecord& a, const TileRecord& b) { return a.key < b.key; });
  std::array<double, 6> all{0, 0, 0, 0, 0, 0};
  if (!tiles.empty()) {
    all = tiles.front().bounds;
    for (const TileRecord& t : tiles)
      for (int i = 0; i < 3; ++i) {
        all[static_cast<std::size_t>(i)] =
            std::min(all[static_cast<std::size_t>(i)], t.bounds[static_cast<std::size_t>(i)]);
        all[static_cast<std::size_t>(i + 3)] =
            std::max(all[static_cast<std::size_t>(i + 3)], t.bounds[static_cast<std::size_t>(i + 3)]);
      }
  }
  Json children = Json::array();
  for (const TileRecord& t : tiles) children.push_back(tile_json(t));
  // The root is shown as nothing: its error is that of leaving a whole tile out.
  const double root_error = frame.tile_size;
  Json root = {{"boundingVolume", {{"box", box_json(all)}}}, {"geometricError", root_error}, {"refine", "REPLACE"}};
  if (!children.empty()) root["children"] = std::move(children);  // the schema wants at least one, or none at all
  if (frame.transform) root["transform"] = *frame.transform;
  Json asset = {{"version", "1.1"}, {"generator", frame.generator}};
  if (!frame.asset_extras.is_null()) asset["extras"] = frame.asset_extras;
  const Json tileset = {{"asset", std::move(asset)}, {"geometricError", root_error}, {"root", std::move(root)}};
  return tileset.dump() + "\n";
}

Json tile_records_json(const std::vector<TileRecord>& tiles, const TilesetFrame& frame) {
  Json list = Json::array();
  for (const TileRecord& t : tiles)
    list.push_back({{"x", t.key.x}, {"y", t.key.y}, {"plants", t.plants}, {"bounds", t.bounds}});
  Json j = {{"tile_size", frame.tile_size},
            {"generator", frame.generator},
            {"asset_extras", frame.asset_extras},
            {"tiles", std::move(list)}};
  if (frame.transform) j["transform"] = *frame.transform;
  return j;
}

std::vector<TileRecord> tile_records_from_json(const Json& j, TilesetFrame& frame, const std::string& path) {
  std::vector<TileRecord> tiles;
  try {
    frame.tile_size = j.at("tile_size").get<double>();
    frame.generator = j.at("generator").get<std::string>();
    frame.asset_extras = j.at("asset_extras");
    if (j.contains("transform"))
      frame.transform = j["transform"].get<std::array<double, 16>>();
    else
      frame.transform.reset();
    for (const Json& t : j.at("tiles")) {
      TileRecord r;
      r.key = {t.at("x").get<std::int64_t>(), t.at("y").get<std::int64_t>()};
      r.plants = t.at("plants").get<std::size_t>();
      r.bounds = t.at("bounds").get<std::array<double, 6>>();
      tiles.push_back(r);
    }
  } catch (const Json::exception& e) {
    throw InputError(path, std::string("not a record of grow-trees tiles: ") + e.what());
  }
  return tiles;
}

std::string merge_tile_records(const std::string& folder, std::size_t& tile_count, std::size_t& shard_count) {
  namespace fs = std::filesystem;
  const fs::path dir(folder);
  if (!fs::is_directory(dir / "shards"))
    throw InputError(folder, "no shards/ folder: not the --tiles folder of a sharded grow-trees run");
  std::vector<std::string> records;
  for (const auto& e : fs::directory_iterator(dir / "shards"))
    if (e.path().extension() == ".json") records.push_back(e.path().string());
  std::sort(records.begin(), records.end());
  if (records.empty()) throw InputError((dir / "shards").string(), "no shard records");
  std::vector<TileRecord> tiles;
  TilesetFrame frame;
  Json first;
  std::string first_path;
  std::vector<std::string> by_k;
  for (const std::string& path : records) {
    const Json j = io::read_json_file(path);
    if (!j.is_object()) throw InputError(path, "not a grow-trees shard record");
    const Json shard = j.value("shard", Json());
    if (!shard.is_object() || !shard.contains("k") || !shard.contains("n") || !shard.contains("input"))
      throw InputError(path, "not a grow-trees shard record");
    if (!shard["k"].is_number_unsigned() || !shard["n"].is_number_unsigned() ||
        shard["n"].get<std::size_t>() > ppm::kMaxShards || shard["n"].get<std::size_t>() < 1)
      throw InputError(path, "its shard record has no K and N from 1 to 100000");
    const auto k = shard["k"].get<std::size_t>(), n = shard["n"].get<std::size_t>();
    TilesetFrame this_frame;
    auto these = tile_records_from_json(j, this_frame, path);
    if (first.is_null()) {
      first = j;
      first_path = path;
      frame = this_frame;
      by_k.assign(n, "");
    } else {
      const Json& a = first["shard"];
      if (n != a["n"].get<std::size_t>() || shard["input"] != a["input"] ||
          j["asset_extras"] != first["asset_extras"] ||
          j.value("transform", Json()) != first.value("transform", Json()) || j["tile_size"] != first["tile_size"] ||
          j["generator"] != first["generator"])
        throw InputError(path, "a shard of another run (its inputs, arguments, N or frame differ from " + first_path +
                                   "'s): remove it or run the shards again");
    }
    if (k >= by_k.size()) throw InputError(path, "its shard record has K outside 0 .. N - 1");
    if (!by_k[k].empty())
      throw InputError(path, "shard " + std::to_string(k) + " recorded twice (also " + by_k[k] + ")");
    by_k[k] = path;
    for (const auto& t : these) {
      for (Lod lod : {Lod::points, Lod::billboard, Lod::reduced, Lod::full})
        if (!fs::is_regular_file(dir / tile_file(t.key, lod)))
          throw InputError(path, "its tile " + tile_file(t.key, lod) + " is missing");
      tiles.push_back(t);
    }
  }
  for (std::size_t k = 0; k < by_k.size(); ++k)
    if (by_k[k].empty())
      throw InputError("shard " + std::to_string(k) + "/" + std::to_string(by_k.size()),
                       "missing: no record in " + (dir / "shards").string());
  std::sort(tiles.begin(), tiles.end(), [](const TileRecord& a, const TileRecord& b) { return a.key < b.key; });
  for (std::size_t i = 1; i < tiles.size(); ++i)
    if (tiles[i].key == tiles[i - 1].key)
      throw InputError(folder, "tile " + tiles[i].key.name() + " is in two shards (shards of another cut)");
  tile_count = tiles.size();
  shard_count = by_k.size();
  return tileset_json(tiles, frame);
}

}  // namespace gf::growth
