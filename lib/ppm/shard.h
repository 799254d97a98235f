// City scale: the forestry tools cut into shards that cannot change the
// answer (ppm-place here; coverage-infer fit and grow-trees use the same
// tiles, cut and records, and need no halo: a lot's fit and a lot's growth
// are its own).
//
// Lots go to square tiles by their centre (`tile` metres in the work frame,
// or Web-Mercator tiles of a zoom level), tiles to shards in Morton order,
// cut into N runs of about equal work (estimate_plants + 1 a lot). Shard K
// writes the plants of its own lots only, and they are the bytes the
// one-machine run writes for them:
//
//   - parameters: every shard reads the whole input and plans every lot
//     (plan_lots is cheap: presets and the context smoothing of eq. 5.4), so
//     each lot's smoothed parameters are the one-machine run's; the lots
//     within xi of its own lots are the halo of the smoothing;
//   - placement: a lot's plants depend on its own stream (seed and lot id),
//     its geometry and the buildings near it, all of which every shard has;
//   - spacing across lots (resolve_across_lots): a lot gives way only to
//     lots before it in the rule's order (street lots, then id) whose plants
//     come within r(x) + r(y) of its own. Those lots give way in turn to
//     lots before them, so the halo is the closure: the lots before a needed
//     lot whose boxes come within reach of it (a plant lies in its lot's box;
//     each box is inflated by the largest radius its lot can draw, mu + 3
//     sigma), until nothing is added. The chain only runs down the order,
//     and lots apart by more than their reach (across a street) cut it, so it
//     stays short; the halo's resolve gives the own lots exactly the
//     one-machine result.
//
// merge_shards puts the shards' features back in lot order, line by line
// (copied as written, never parsed): the merged file is byte-identical to
// the one-machine run for any N.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geo/projection.h"
#include "io/geojson.h"
#include "io/vector.h"
#include "ppm/place.h"

namespace gf::ppm {

using io::Json;

struct ShardSpec {
  std::uint32_t k = 0, n = 1;
};

inline constexpr std::uint32_t kMaxShards = 100000;
// The most lots a shard record may count (a merge allocates for them).
inline constexpr std::size_t kMaxShardLots = 100000000;

// "K/N" with 0 <= K < N <= kMaxShards; UsageError naming --shard otherwise.
ShardSpec parse_shard(const std::string& text);

// The edge of the tiles, metres: `requested` when above 0, else the largest
// power of two from 16 m to 1,024 m that makes at least 8 n non-empty tiles
// (16 m when none does), so that the cut has tiles enough to balance.
double shard_tile(const Site& site, std::uint32_t n, double requested);

// The shard (0 .. n - 1) of every item (a lot): items go to their tiles
// (`tile_of[i]`: column and row, any integers), tiles to shards in Morton
// order, cut into n runs of about equal work (`work[i]` summed per tile; a
// tile goes where the middle of its work falls). The items of one tile share
// a shard.
std::vector<std::uint32_t> shard_by_tiles(const std::vector<std::pair<double, double>>& tile_of,
                                          const std::vector<double>& work, std::uint32_t n);

// The tile (column, row) of every lot's centre: a square of `tile` metres
// in the work frame, or with `zoom` >= 0 the Web-Mercator (slippy map) tile
// of that zoom level holding it, from `projection` (lon/lat data only;
// UsageError naming --shard-zoom otherwise).
std::vector<std::pair<double, double>> lot_tiles(const Site& site, double tile, int zoom,
                                                 const geo::Projection& projection);

// shard_by_tiles for placement: a lot's work is estimate_plants + 1, its
// tile as lot_tiles gives it.
std::vector<std::uint32_t> shard_of_lots(const Site& site, const std::vector<LotPlan>& plans, std::uint32_t n,
                                         const std::vector<std::pair<double, double>>& tiles);

// The largest radius a plant of the lot can have (the largest of its layers'
// RadiusDistribution::hi).
double largest_radius(const LotPlan& plan);

// The lots whose plants decide those of `own` (sorted site indices, `own`
// included): `own` itself when plants do not give way across lots, else the
// closure described above.
std::vector<std::uint32_t> placement_halo(const Site& site, const std::vector<LotPlan>& plans,
                                          const std::vector<std::uint32_t>& own, bool across_lots);

// The "shard" record of a shard's generator.
struct ShardRecord {
  ShardSpec spec;
  double tile = 0.0;
  int zoom = -1;                                          // Web-Mercator zoom of the tiles, -1: tiles of `tile` metres
  std::string input;                                      // hash of the inputs and the arguments (hex)
  std::size_t lot_count = 0;                              // lots in the whole site
  std::vector<std::pair<std::size_t, std::size_t>> lots;  // (site index, features written), in order
  std::size_t tail = 0;  // features after the lots' that every shard writes the same (coverage-infer fit: buildings)
  std::vector<std::string> arguments;  // the command line without the shard flags
  std::size_t output_argument = 0;     // the word of `arguments` naming the output
  std::string output_prefix;           // what comes before the path in that word ("", "--output=", "-o")
  io::OutputCrs crs;

  // Sets `input`: the hash of the files' bytes and of the arguments, the
  // output's path left out (shard_input_hash).
  void hash_inputs(const std::vector<std::string>& files);

  Json to_json() const;
  // InputError naming `path` for a record that is missing or malformed, or
  // written by a tool other than `tool`.
  static ShardRecord from_json(const Json& generator, const std::string& path, const std::string& tool);
};

// record.arguments = the arguments without the shard flags and
// --lots-output (which one shard writes for all), and where the output's
// path is in them: for the generator and the merge.
// UsageError when the output's word cannot be found.
void shard_arguments(const std::vector<std::string>& arguments, ShardRecord& record);

// A hash of the inputs' bytes and of `words` (the arguments without the
// shard flags and the output's path), hex: the shards of one run share it.
std::string shard_input_hash(const std::vector<std::string>& files, const std::vector<std::string>& words);

// `arguments` without the `flags` and their values ("--flag V" or "--flag=V").
std::vector<std::string> without_flags(const std::vector<std::string>& arguments,
                                       const std::vector<std::string>& flags);
// without_flags(arguments, {"--shard", "--shard-tile", "--shard-zoom"}).
std::vector<std::string> without_shard_flags(const std::vector<std::string>& arguments);

// The words joined by spaces, as CommonOptions::command_line.
std::string join_arguments(const std::vector<std::string>& words);

// One shard's file, split (io::split_feature_collection) and checked.
struct ShardFile {
  std::string path;
  io::FeatureCollectionText text;
  ShardRecord record;
};
// InputError naming the file when it is not a shard written by `tool`.
ShardFile read_shard(const std::string& path, const std::string& tool = "ppm-place");

struct MergedPlants {
  io::FeatureText features;  // plants, or lots
  Json generator;            // the one-machine run's: the shards', without "shard", args naming `output`
  io::OutputCrs crs;
};
// The shards (in any order) back in lot order, then the tail features
// (from the first shard; every shard must hold the same). InputError (exit 1) naming
// the file for shards of other inputs, seeds, versions or N than the first,
// for a shard given twice or whose lots overlap another's, and naming the
// shard ("shard 3/8") for one that is missing.
MergedPlants merge_shards(const std::vector<ShardFile>& shards, const std::string& output);

// Reads the shards, merges them and queues the result for `output` in
// `format` (a --format name or ""), committed; returns the features merged.
std::size_t merge_shard_files(const std::vector<std::string>& shards, const std::string& output,
                              const std::string& format, const std::string& tool, const io::WarnFn& warn);

}  // namespace gf::ppm
