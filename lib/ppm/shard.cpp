#include "ppm/shard.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>

#include "core/error.h"
#include "core/output.h"
#include "core/rng.h"
#include "ppm/poisson_disk.h"

namespace gf::ppm {

ShardSpec parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto whole = [](const std::string& s, std::uint32_t& v) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    v = static_cast<std::uint32_t>(std::stoul(s));
    return true;
  };
  ShardSpec spec;
  if (slash == std::string::npos || !whole(text.substr(0, slash), spec.k) || !whole(text.substr(slash + 1), spec.n))
    throw UsageError("--shard", "expected K/N (this shard and how many, e.g. 3/8), got '" + text + "'");
  if (spec.n < 1 || spec.n > kMaxShards) throw UsageError("--shard", "N must be from 1 to 100000, got '" + text + "'");
  if (spec.k >= spec.n)
    throw UsageError("--shard", "K counts from 0 to N - 1 (as SLURM_ARRAY_TASK_ID with --array=0-" +
                                    std::to_string(spec.n - 1) + "), got '" + text + "'");
  return spec;
}

namespace {

// Interleaves the bits of x and y (x in the even bits).
std::uint64_t morton(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint64_t v) {
    v = (v | (v << 16)) & 0x0000FFFF0000FFFFull;
    v = (v | (v << 8)) & 0x00FF00FF00FF00FFull;
    v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0Full;
    v = (v | (v << 2)) & 0x3333333333333333ull;
    v = (v | (v << 1)) & 0x5555555555555555ull;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

}  // namespace

double shard_tile(const Site& site, std::uint32_t n, double requested) {
  if (requested > 0.0) return requested;
  for (double tile = 1024.0; tile > 16.0; tile /= 2.0) {
    std::vector<std::pair<double, double>> cells;
    for (const Lot& lot : site.lots)
      cells.emplace_back(std::floor(lot.centre.x / tile), std::floor(lot.centre.y / tile));
    std::sort(cells.begin(), cells.end());
    const auto distinct = static_cast<std::size_t>(std::unique(cells.begin(), cells.end()) - cells.begin());
    if (distinct >= 8 * static_cast<std::size_t>(n)) return tile;
  }
  return 16.0;
}

namespace {

struct TileWork {
  double x = 0.0, y = 0.0;
  double work = 0.0;
};

// The shard of every tile (see shard_by_tiles).
std::vector<std::uint32_t> cut_tiles(const std::vector<TileWork>& tiles, std::uint32_t n) {
  std::vector<std::uint32_t> shard(tiles.size(), 0);
  if (tiles.empty() || n <= 1) return shard;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  for (const TileWork& t : tiles) {
    x0 = std::min(x0, t.x);
    y0 = std::min(y0, t.y);
  }
  auto clamp32 = [](double v) {
    return static_cast<std::uint32_t>(
        std::clamp(v, 0.0, static_cast<double>(std::numeric_limits<std::uint32_t>::max())));
  };
  std::vector<std::pair<std::uint64_t, std::size_t>> order;  // (Morton code, tile)
  for (std::size_t t = 0; t < tiles.size(); ++t)
    order.emplace_back(morton(clamp32(tiles[t].x - x0), clamp32(tiles[t].y - y0)), t);
  std::sort(order.begin(), order.end());
  double total = 0.0;
  for (const auto& [code, t] : order) total += tiles[t].work;
  double before = 0.0;
  for (const auto& [code, t] : order) {
    const double middle = total > 0.0 ? (before + 0.5 * tiles[t].work) / total : 0.0;
    shard[t] = static_cast<std::uint32_t>(std::min<double>(n - 1, std::floor(middle * n)));
    before += tiles[t].work;
  }
  return shard;
}

}  // namespace

std::vector<std::uint32_t> shard_by_tiles(const std::vector<std::pair<double, double>>& tile_of,
                                          const std::vector<double>& work, std::uint32_t n) {
  std::map<std::pair<double, double>, std::size_t> index;  // tile -> its place in `tiles`
  std::vector<TileWork> tiles;
  std::vector<std::size_t> tile_of_item(tile_of.size());
  for (std::size_t i = 0; i < tile_of.size(); ++i) {
    const auto [it, added] = index.emplace(tile_of[i], tiles.size());
    if (added) tiles.push_back({tile_of[i].first, tile_of[i].second, 0.0});
    tile_of_item[i] = it->second;
    tiles[it->second].work += work[i];
  }
  const std::vector<std::uint32_t> shard_of_tile = cut_tiles(tiles, n);
  std::vector<std::uint32_t> shard(tile_of.size());
  for (std::size_t i = 0; i < tile_of.size(); ++i) shard[i] = shard_of_tile[tile_of_item[i]];
  return shard;
}

std::vector<std::pair<double, double>> lot_tiles(const Site& site, double tile, int zoom,
                                                 const geo::Projection& projection) {
  std::vector<std::pair<double, double>> out;
  out.reserve(site.lots.size());
  if (zoom < 0) {
    for (const Lot& lot : site.lots) out.emplace_back(std::floor(lot.centre.x / tile), std::floor(lot.centre.y / tile));
    return out;
  }
  if (projection.units() != geo::Units::lonlat)
    throw UsageError("--shard-zoom", "Web-Mercator tiles need lon/lat data (with --units metres use --shard-tile)");
  constexpr double kPi = 3.14159265358979323846;
  const double count = std::ldexp(1.0, zoom);
  for (const Lot& lot : site.lots) {
    const geo::Vec2 ll = projection.lonlat(lot.centre);
    const double lat = std::clamp(ll.y, -85.0511287798, 85.0511287798) * kPi / 180.0;
    const double x = (ll.x + 180.0) / 360.0 * count;
    const double y = (1.0 - std::asinh(std::tan(lat)) / kPi) / 2.0 * count;
    out.emplace_back(std::clamp(std::floor(x), 0.0, count - 1), std::clamp(std::floor(y), 0.0, count - 1));
  }
  return out;
}

std::vector<std::uint32_t> shard_of_lots(const Site& site, const std::vector<LotPlan>& plans, std::uint32_t n,
                                         const std::vector<std::pair<double, double>>& lot_tile) {
  std::vector<double> work(site.lots.size());
  for (std::size_t l = 0; l < site.lots.size(); ++l) work[l] = estimate_plants(site.lots[l], plans[l]) + 1.0;
  return shard_by_tiles(lot_tile, work, n);
}

double largest_radius(const LotPlan& plan) {
  double r = 0.0;
  for (std::size_t k = 0; k < plan.layers.size(); ++k) {
    const Params p = layer_params(plan, k);
    r = std::max(r, RadiusDistribution::of(p[Param::mu], p[Param::sigma]).hi);
  }
  return r;
}

std::vector<std::uint32_t> placement_halo(const Site& site, const std::vector<LotPlan>& plans,
                                          const std::vector<std::uint32_t>& own, bool across_lots) {
  if (!across_lots) return own;
  // A plant lies within its lot's box (free space is tested against it)
  // and its radius is at most its lot's largest: two lots' plants can clash
  // only where their boxes, each inflated by its largest radius, overlap.
  std::vector<double> reach(site.lots.size());
  for (std::size_t l = 0; l < site.lots.size(); ++l) reach[l] = largest_radius(plans[l]);
  const std::vector<std::vector<std::uint32_t>> near = lots_near_lots(site, reach);
  // resolve_across_lots's order: street lots first, then by id (ids are unique).
  auto before = [&](std::uint32_t a, std::uint32_t b) {
    const Lot &la = site.lots[a], &lb = site.lots[b];
    const bool sa = la.zone == "street", sb = lb.zone == "street";
    return sa != sb ? sa : la.id < lb.id;
  };
  std::vector<char> needed(site.lots.size(), 0);
  std::vector<std::uint32_t> stack = own;
  for (std::uint32_t l : own) needed[l] = 1;
  while (!stack.empty()) {
    const std::uint32_t y = stack.back();
    stack.pop_back();
    for (std::uint32_t x : near[y])
      if (!needed[x] && before(x, y)) {
        needed[x] = 1;
        stack.push_back(x);
      }
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t l = 0; l < needed.size(); ++l)
    if (needed[l]) out.push_back(l);
  return out;
}

void ShardRecord::hash_inputs(const std::vector<std::string>& files) {
  std::vector<std::string> words = arguments;
  if (output_argument < words.size()) words[output_argument] = output_prefix;
  input = shard_input_hash(files, words);
}

Json ShardRecord::to_json() const {
  Json lots_json = Json::array();
  for (const auto& [index, plants] : lots) lots_json.push_back({index, plants});
  return {{"k", spec.k},
          {"n", spec.n},
          {"tile", tile},
          {"zoom", zoom},
          {"input", input},
          {"lot_count", lot_count},
          {"lots", std::move(lots_json)},
          {"tail", tail},
          {"arguments", arguments},
          {"output_argument", output_argument},
          {"output_prefix", output_prefix},
          {"crs_known", crs.known},
          {"crs_name", crs.name}};
}

ShardRecord ShardRecord::from_json(const Json& generator, const std::string& path, const std::string& tool) {
  if (!generator.is_object() || generator.value("tool", "") != tool)
    throw InputError(path, "not written by " + tool + " (its generator names another tool)");
  if (!generator.contains("shard")) throw InputError(path, "not a shard: " + tool + " wrote it without --shard K/N");
  const Json& j = generator["shard"];
  ShardRecord r;
  try {
    r.spec.k = j.at("k").get<std::uint32_t>();
    r.spec.n = j.at("n").get<std::uint32_t>();
    r.tile = j.at("tile").get<double>();
    r.zoom = j.at("zoom").get<int>();
    r.input = j.at("input").get<std::string>();
    r.lot_count = j.at("lot_count").get<std::size_t>();
    for (const Json& e : j.at("lots")) r.lots.emplace_back(e.at(0).get<std::size_t>(), e.at(1).get<std::size_t>());
    r.tail = j.at("tail").get<std::size_t>();
    r.arguments = j.at("arguments").get<std::vector<std::string>>();
    r.output_argument = j.at("output_argument").get<std::size_t>();
    r.output_prefix = j.at("output_prefix").get<std::string>();
    r.crs.known = j.at("crs_known").get<bool>();
    r.crs.name = j.at("crs_name").get<std::string>();
  } catch (const Json::exception& e) {
    throw InputError(path, std::string("its shard record is malformed: ") + e.what());
  }
  if (r.spec.n < 1 || r.spec.n > kMaxShards || r.spec.k >= r.spec.n)
    throw InputError(path, "its shard record has N outside 1 .. 100000 or K outside 0 .. N - 1");
  if (r.lot_count > kMaxShardLots) throw InputError(path, "its shard record counts more lots than a site can have");
  if (r.output_argument >= r.arguments.size())
    throw InputError(path, "its shard record names an output word it does not have");
  return r;
}

std::vector<std::string> without_flags(const std::vector<std::string>& arguments,
                                       const std::vector<std::string>& flags) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& a = arguments[i];
    bool drop = false;
    for (const std::string& flag : flags) {
      if (a == flag) {
        ++i;  // and its value
        drop = true;
      } else if (a.rfind(flag + "=", 0) == 0) {
        drop = true;
      }
      if (drop) break;
    }
    if (!drop) out.push_back(a);
  }
  return out;
}

std::vector<std::string> without_shard_flags(const std::vector<std::string>& arguments) {
  return without_flags(arguments, {"--shard", "--shard-tile", "--shard-zoom"});
}

void shard_arguments(const std::vector<std::string>& arguments, ShardRecord& record) {
  // --lots-output is left out too: one shard writes the lots, and the plants
  // do not depend on it.
  record.arguments = without_flags(arguments, {"--shard", "--shard-tile", "--shard-zoom", "--lots-output"});
  const std::vector<std::string>& w = record.arguments;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if ((w[i] == "-o" || w[i] == "--output") && i + 1 < w.size()) {
      record.output_argument = i + 1;
      record.output_prefix = "";
      return;
    }
    if (w[i].rfind("--output=", 0) == 0) {
      record.output_argument = i;
      record.output_prefix = "--output=";
      return;
    }
    if (w[i].size() > 2 && w[i].rfind("-o", 0) == 0 && w[i][2] != '-') {
      record.output_argument = i;
      record.output_prefix = "-o";
      return;
    }
  }
  throw UsageError("--shard", "cannot find the output (-o PATH) among the arguments");
}

std::string shard_input_hash(const std::vector<std::string>& files, const std::vector<std::string>& words) {
  std::uint64_t h = hash_string("shard");
  for (const std::string& path : files) h = mix64(h ^ hash_string(read_file(path)));
  for (const std::string& w : words) h = mix64(h ^ hash_string(w));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string join_arguments(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) out += (i ? " " : "") + words[i];
  return out;
}

ShardFile read_shard(const std::string& path, const std::string& tool) {
  ShardFile f;
  f.path = path;
  f.text = io::split_feature_collection(read_file(path), path);
  f.record = ShardRecord::from_json(f.text.generator, path, tool);
  std::size_t plants = 0, last = 0;
  for (std::size_t i = 0; i < f.record.lots.size(); ++i) {
    const auto [index, count] = f.record.lots[i];
    if (index >= f.record.lot_count || (i && index <= last))
      throw InputError(path, "its shard record lists lots out of order or out of range");
    last = index;
    plants += count;
  }
  if (plants + f.record.tail != f.text.features.size())
    throw InputError(path, "holds " + std::to_string(f.text.features.size()) +
                               " features where its shard record says " + std::to_string(plants + f.record.tail) +
                               " (a cut or edited file)");
  return f;
}

MergedPlants merge_shards(const std::vector<ShardFile>& shards, const std::string& output) {
  if (shards.empty()) throw UsageError("-i", "no shards to merge");
  const ShardFile& first = shards.front();
  const ShardRecord& a = first.record;
  std::vector<const ShardFile*> by_k(a.spec.n, nullptr);
  for (const ShardFile& s : shards) {
    const ShardRecord& b = s.record;
    auto differs = [&](const std::string& what) {
      throw InputError(s.path, "a shard of another run: its " + what + " differs from that of " + first.path);
    };
    if (b.spec.n != a.spec.n) differs("N (" + std::to_string(b.spec.n) + " against " + std::to_string(a.spec.n) + ")");
    if (s.text.generator.value("seed", Json()) != first.text.generator.value("seed", Json())) differs("seed");
    if (s.text.generator.value("version", "") != first.text.generator.value("version", "")) differs("version");
    if (b.input != a.input) differs("input (the files, or the arguments but -o)");
    if (s.text.generator.value("frame", "") != first.text.generator.value("frame", "")) differs("frame");
    if (b.tile != a.tile || b.zoom != a.zoom) differs("tiles");
    if (b.lot_count != a.lot_count) differs("lot count");
    if (b.tail != a.tail) differs("trailing features");
    if (s.text.crs != first.text.crs || b.crs.known != a.crs.known || b.crs.name != a.crs.name) differs("CRS");
    if (by_k[b.spec.k])
      throw InputError(s.path, "shard " + std::to_string(b.spec.k) + "/" + std::to_string(b.spec.n) +
                                   " given twice (also " + by_k[b.spec.k]->path + ")");
    by_k[b.spec.k] = &s;
  }
  for (std::uint32_t k = 0; k < a.spec.n; ++k)
    if (!by_k[k])
      throw InputError("shard " + std::to_string(k) + "/" + std::to_string(a.spec.n),
                       "missing: the merge needs all " + std::to_string(a.spec.n) + " shards of the run");
  // Where each lot's plants are: (shard, first feature, count).
  struct Span {
    const ShardFile* shard = nullptr;
    std::size_t first = 0, count = 0;
  };
  std::vector<Span> spans(a.lot_count);
  for (const ShardFile* s : by_k) {
    std::size_t at = 0;
    for (const auto& [index, count] : s->record.lots) {
      if (spans[index].shard)
        throw InputError(s->path, "lot " + std::to_string(index) + " is also in " + spans[index].shard->path +
                                      " (shards of another cut)");
      spans[index] = {s, at, count};
      at += count;
    }
  }
  for (std::size_t l = 0; l < spans.size(); ++l)
    if (!spans[l].shard)
      throw InputError(first.path, "no shard holds lot " + std::to_string(l) + " (shards of another cut)");
  MergedPlants out;
  std::size_t bytes = 0;
  for (const ShardFile* s : by_k) bytes += s->text.text.size();
  out.features.reserve(bytes);
  for (const Span& span : spans)
    for (std::size_t i = 0; i < span.count; ++i) out.features.add(span.shard->text.features[span.first + i]);
  const auto tail_of = [](const ShardFile& s, std::size_t i) {
    return s.text.features[s.text.features.size() - s.record.tail + i];
  };
  for (std::size_t i = 0; i < a.tail; ++i) {
    for (const ShardFile* s : by_k)
      if (tail_of(*s, i) != tail_of(first, i))
        throw InputError(s->path, "its trailing features differ from those of " + first.path);
    out.features.add(tail_of(first, i));
  }
  out.generator = first.text.generator;
  out.generator.erase("shard");
  std::vector<std::string> words = a.arguments;
  words[a.output_argument] = a.output_prefix + output;
  out.generator["args"] = join_arguments(words);
  out.crs = a.crs;
  out.crs.member = first.text.crs;
  return out;
}

std::size_t merge_shard_files(const std::vector<std::string>& shards, const std::string& output,
                              const std::string& format, const std::string& tool, const io::WarnFn& warn) {
  const io::VectorFormat out_format = io::output_vector_format(output, format);
  std::vector<ShardFile> files;
  for (const std::string& path : shards) files.push_back(read_shard(path, tool));
  const MergedPlants merged = merge_shards(files, output);
  OutputSet outputs;
  io::add_vector_output(outputs, output, merged.features, merged.generator, merged.crs, out_format, warn);
  outputs.commit();
  return merged.features.size();
}

}  // namespace gf::ppm
