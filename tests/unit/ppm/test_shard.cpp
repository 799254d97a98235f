// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of ppm/shard.h: parsing K/N, the cut of tiles into shards by
// work (every lot in one shard, shards about equal, each a run of tiles
// along the Morton curve), the automatic tile, and the halo's closure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "core/error.h"
#include "geo/polygon.h"
#include "ppm/presets.h"
#include "ppm/shard.h"
#include "ppm/species.h"

namespace {

using namespace gf::ppm;
using Json = nlohmann::json;

Presets presets() {
  return make_presets(Json::parse(R"({"defaults": {"layers": ["random"],
    "ppm": {"mu": 2, "sigma": 0.5, "tau": 1, "beta": 4, "kappa": 10, "pi": 3, "omega": 9, "psi": 0.1, "eta": 0,
            "delta": 8, "xi": 0, "alpha": 30, "rho": 0.8, "theta": 0.5, "gamma": 1, "lambda": 4},
    "envelope": {"walls": 2, "doors": 6, "windows": 3}}})"),
                      nullptr, "", {});
}

SpeciesCatalogue species() {
  return parse_species(
      Json::parse(R"({"species": [{"id": "t", "kind": "tree", "height_max": 20, "crown_radius_max": 5, "k": 0.05}]})"),
      "test");
}

Lot lot_at(const std::string& id, double x, double y, double w, double h) {
  Lot lot;
  lot.id = id;
  lot.zone = "other";
  lot.shape = {gf::geo::Polygon{{{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, {}}};
  lot.area = gf::geo::area(lot.shape);
  lot.box = gf::geo::bounds(lot.shape);
  lot.centre = gf::geo::centroid(lot.shape);
  return lot;
}

TEST(Shard, ParsesKOverNAndRefusesTheRest) {
  EXPECT_EQ(parse_shard("0/1").n, 1u);
  EXPECT_EQ(parse_shard("7/8").k, 7u);
  for (const char* bad : {"8/8", "", "/", "3", "3/", "/3", "-1/3", "1.5/3", "1/3x", " 1/3", "0/0", "0/100001"})
    EXPECT_THROW(parse_shard(bad), gf::UsageError) << bad;
}

TEST(Shard, TilesGoToShardsInRunsOfAboutEqualWork) {
  // A 40 x 40 grid of 25 m lots, with a dense quarter (four times the plants).
  Site site;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      site.lots.push_back(lot_at("l" + std::to_string(j * 40 + i), 25.0 * i, 25.0 * j, 24, 24));
      if (i < 20 && j < 20) site.lots.back().patch[Param::mu] = 1.0;
    }
  const SpeciesCatalogue cat = species();
  const auto plans = plan_lots(site, presets(), cat, {});
  for (std::uint32_t n : {1u, 3u, 8u, 16u}) {
    const double tile = shard_tile(site, n, 0.0);
    EXPECT_LE(tile, 1024.0);
    std::set<std::pair<long, long>> tiles;
    for (const Lot& l : site.lots)
      tiles.insert({std::lround(std::floor(l.centre.x / tile)), std::lround(std::floor(l.centre.y / tile))});
    EXPECT_GE(tiles.size(), 8u * n) << "n " << n << ", tile " << tile;
    const auto shard = shard_of_lots(site, plans, n, lot_tiles(site, tile, -1, gf::geo::Projection()));
    std::vector<double> work(n, 0.0);
    double total = 0.0, largest_tile = 0.0;
    std::map<std::pair<long, long>, double> tile_work;
    for (std::size_t l = 0; l < site.lots.size(); ++l) {
      ASSERT_LT(shard[l], n);
      const double w = estimate_plants(site.lots[l], plans[l]) + 1.0;
      work[shard[l]] += w;
      total += w;
      tile_work[{std::lround(std::floor(site.lots[l].centre.x / tile)),
                 std::lround(std::floor(site.lots[l].centre.y / tile))}] += w;
    }
    for (const auto& [key, w] : tile_work) largest_tile = std::max(largest_tile, w);
    for (std::uint32_t k = 0; k < n; ++k) EXPECT_NEAR(work[k], total / n, largest_tile) << "shard " << k << " of " << n;
    // The lots of one tile go to one shard.
    std::map<std::pair<long, long>, std::uint32_t> of_tile;
    for (std::size_t l = 0; l < site.lots.size(); ++l) {
      const auto key = std::make_pair(std::lround(std::floor(site.lots[l].centre.x / tile)),
                                      std::lround(std::floor(site.lots[l].centre.y / tile)));
      const auto [it, added] = of_tile.emplace(key, shard[l]);
      EXPECT_EQ(it->second, shard[l]);
    }
  }
  EXPECT_EQ(shard_tile(site, 8, 75.0), 75.0);
}

TEST(Shard, WebMercatorTilesAreTheSlippyMapTiles) {
  // Lots in lon/lat in Berlin, against the slippy-map formula written out
  // (the secant form of the Mercator y).
  const gf::geo::Projection p = gf::geo::Projection::for_lonlat(13.40, 52.47);
  Site site;
  for (auto [lon, lat] : {std::pair{13.3920, 52.4760}, {13.4010, 52.4760}, {13.3920, 52.4690}}) {
    Lot lot;
    lot.id = "l";
    lot.centre = p.forward(lon, lat);
    site.lots.push_back(lot);
  }
  const auto tiles = lot_tiles(site, 0.0, 15, p);
  auto expect = [](double lon, double lat, int z) {
    const double n = std::ldexp(1.0, z), r = lat * M_PI / 180;
    return std::pair<double, double>{std::floor((lon + 180) / 360 * n),
                                     std::floor((1 - std::log(std::tan(r) + 1 / std::cos(r)) / M_PI) / 2 * n)};
  };
  EXPECT_EQ(tiles[0], expect(13.3920, 52.4760, 15));
  EXPECT_EQ(tiles[1], expect(13.4010, 52.4760, 15));
  EXPECT_EQ(tiles[2], expect(13.3920, 52.4690, 15));
  EXPECT_NE(tiles[0], tiles[1]);
  EXPECT_NE(tiles[0], tiles[2]);
  EXPECT_THROW(lot_tiles(site, 0.0, 15, gf::geo::Projection()), gf::UsageError);
}

TEST(Shard, TheHaloIsTheClosureDownTheOrder) {
  // A row of 2 m strips, ids in order west to east; mu 1, sigma 0: plants
  // of radius 1, so a strip's box, inflated by 1 m, meets its neighbours' boxes. The halo of the last strip is every
  // strip before it (each gives way to the one west of it), and none after.
  Site site;
  for (int i = 0; i < 12; ++i) {
    site.lots.push_back(lot_at("s" + std::string(1, static_cast<char>('a' + i)), 2.0 * i, 0, 2, 30));
    site.lots.back().patch[Param::mu] = 1.0;
    site.lots.back().patch[Param::sigma] = 0.0;
  }
  const SpeciesCatalogue cat = species();
  const auto plans = plan_lots(site, presets(), cat, {});
  EXPECT_DOUBLE_EQ(largest_radius(plans[0]), 1.0);
  const auto halo = placement_halo(site, plans, {11}, true);
  EXPECT_EQ(halo.size(), 12u);
  const auto first = placement_halo(site, plans, {0}, true);
  EXPECT_EQ(first, std::vector<std::uint32_t>{0});
  EXPECT_EQ(placement_halo(site, plans, {11}, false), std::vector<std::uint32_t>{11});
  // A street lot comes first whatever its id.
  site.lots[0].zone = "street";
  site.lots[11].zone = "street";
  const auto street = placement_halo(site, plans, {0}, true);
  EXPECT_EQ(street, std::vector<std::uint32_t>{0});
  // The east one gives way to no one: the only lot before it is the west
  // street lot, out of its reach; the strips beside it come after it.
  EXPECT_EQ(placement_halo(site, plans, {11}, true), std::vector<std::uint32_t>{11});
  EXPECT_EQ(placement_halo(site, plans, {10}, true).size(), 12u);
}

}  // namespace
