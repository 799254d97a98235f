// End-to-end tests of ppm-place --shard K/N and ppm-place merge
// (lib/ppm/shard.h): the merged plants are byte for byte the one-machine
// run's for N = 1, 3 and 8, on the bundled Berlin sample, on a planar city of
// abutting lots where plants give way across every border, and on the
// Helsinki and Monaco extracts when ../shared is there; bad shards and
// merges fail with the documented exit codes and write nothing.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using cli::Json;
using cli::RunResult;
using cli::TempDir;
namespace fs = std::filesystem;

std::string describe(const RunResult& r) {
  return r.command + "\nexit " + std::to_string(r.code) + "\nstderr: " + r.err;
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// 14 x 14 abutting lots of 20 x 20 m with shuffled ids, dense random plants
// (mu 1-2.2 m, sigma 0.4) and context smoothing over 60 m: every border is
// contested and every lot's parameters depend on its neighbours'.
Json abutting_lots() {
  std::vector<int> ids(14 * 14);
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  std::mt19937 rng(5);
  std::shuffle(ids.begin(), ids.end(), rng);
  std::vector<Json> features;
  for (int j = 0; j < 14; ++j)
    for (int i = 0; i < 14; ++i) {
      const double x = 20.0 * i, y = 20.0 * j;
      const Json ring = {{x, y}, {x + 20, y}, {x + 20, y + 20}, {x, y + 20}, {x, y}};
      features.push_back({{"type", "Feature"},
                          {"properties",
                           {{"id", "lot-" + std::to_string(ids[static_cast<std::size_t>(j * 14 + i)])},
                            {"zone", (i + j) % 4 == 0 ? "street" : "residential"},
                            {"strategy", "random"},
                            {"ppm", {{"mu", 1.0 + 0.3 * ((i * j) % 5)}, {"sigma", 0.4}, {"tau", 1.0}, {"xi", 60.0}}}}},
                          {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
    }
  return cli::feature_collection(features);
}

// 48 strips of 1.2 x 40 m side by side, ids in order from west to east:
// a strip gives way to the one west of it, which gives way to the one west
// of that, and so on, so that a strip's plants depend on strips further
// away than any one lot's reach (the halo must be the closure).
Json strips() {
  std::vector<Json> features;
  for (int i = 0; i < 48; ++i) {
    const double x = 1.2 * i;
    const Json ring = {{x, 0}, {x + 1.2, 0}, {x + 1.2, 40}, {x, 40}, {x, 0}};
    char id[16];
    std::snprintf(id, sizeof id, "s-%02d", i);
    features.push_back({{"type", "Feature"},
                        {"properties",
                         {{"id", id},
                          {"zone", "residential"},
                          {"edge_clearance", 0.0},
                          {"strategy", "random"},
                          {"ppm", {{"mu", 1.0}, {"sigma", 0.3}, {"tau", 1.0}, {"xi", 0.0}}}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
  }
  return cli::feature_collection(features);
}

// Runs the one-machine placement and the N shards plus their merge into the
// same output path, and checks the two files are the same bytes. Returns
// the shards' -v messages when asked for.
std::string expect_merge_identical(const std::vector<std::string>& args, int n, const std::string& what,
                                   const std::vector<std::string>& shard_flags = {}, bool messages_too = false) {
  TempDir t;
  const std::string out = t.file("plants.geojson");
  const RunResult one = cli::run_ppm_place(with(args, {"-o", out, "-q"}), t);
  EXPECT_EQ(one.code, 0) << describe(one);
  const std::string expected = cli::read_text(out);
  fs::remove(out);
  std::vector<std::string> merge = {"merge", "-o", out, "-q", "-i"};
  std::string messages;
  for (int k = n - 1; k >= 0; --k) {  // any order
    const std::string shard = t.file("shard-" + std::to_string(k) + ".geojson");
    const RunResult r = cli::run_ppm_place(
        with(with(args, shard_flags), {"-o", shard, "-q", "--shard", std::to_string(k) + "/" + std::to_string(n)}), t);
    EXPECT_EQ(r.code, 0) << describe(r);
    merge.push_back(shard);
  }
  for (int k = 0; k < n && messages_too; ++k) {
    const RunResult r = cli::run_ppm_place(with(with(args, shard_flags), {"-o", t.file("v.geojson"), "-v", "--shard",
                                                                          std::to_string(k) + "/" + std::to_string(n)}),
                                           t);
    messages += r.err;
  }
  const RunResult m = cli::run_ppm_place(merge, t);
  EXPECT_EQ(m.code, 0) << describe(m);
  const std::string merged = cli::read_text(out);
  EXPECT_GT(expected.size(), 1000u) << what;
  EXPECT_TRUE(merged == expected) << what << ", N = " << n << ": the merge differs from the one-machine run ("
                                  << merged.size() << " against " << expected.size() << " bytes)";
  return messages;
}

TEST(PpmPlaceShard, MergeOfTheBerlinSampleIsTheOneMachineRun) {
  const std::string d = std::string(GF_SOURCE_DIR) + "/examples/data/berlin-neukoelln/";
  const std::vector<std::string> args = {"--osm-highways",  d + "highways.geojson",  "--osm-areas", d + "areas.geojson",
                                         "--osm-buildings", d + "buildings.geojson", "--seed",      "7"};
  for (int n : {1, 3, 8}) expect_merge_identical(args, n, "Berlin");
  expect_merge_identical(args, 3, "Berlin in Web-Mercator tiles", {"--shard-zoom", "17"});
  // Tiles wider than the sample: one shard holds every lot, the others none.
  const std::string messages = expect_merge_identical(args, 3, "Berlin in one tile", {"--shard-tile", "5000"}, true);
  EXPECT_NE(messages.find(": 0 of 45 lots"), std::string::npos) << messages;
}

TEST(PpmPlaceShard, MergeOfAbuttingLotsIsTheOneMachineRun) {
  TempDir t;
  const std::string lots = t.file("lots.geojson");
  cli::write_text(lots, abutting_lots().dump());
  const std::vector<std::string> args = {"--units", "metres", "-i", lots, "--seed", "11"};
  for (int n : {1, 3, 8}) {
    const std::string messages = expect_merge_identical(args, n, "abutting lots", {"--shard-tile", "30"}, true);
    // The halo is real work here: shards place lots they do not write.
    if (n > 1) {
      EXPECT_NE(messages.find("more in the halo"), std::string::npos) << messages;
      EXPECT_EQ(messages.find(" 0 more in the halo"), std::string::npos) << messages;
    }
  }
  // Without the spacing rule across lots there is no placement halo.
  const std::string messages =
      expect_merge_identical(with(args, {"--independent-lots", "--no-context"}), 3, "independent lots", {}, true);
  EXPECT_NE(messages.find(" 0 more in the halo"), std::string::npos) << messages;
}

TEST(PpmPlaceShard, MergeOfChainedStripsIsTheOneMachineRun) {
  TempDir t;
  const std::string lots = t.file("strips.geojson");
  cli::write_text(lots, strips().dump());
  const std::vector<std::string> args = {"--units", "metres", "-i", lots, "--seed", "2"};
  for (int n : {3, 8}) expect_merge_identical(args, n, "strips", {"--shard-tile", "4"});
}

TEST(PpmPlaceShard, MergeOfSharedCitiesIsTheOneMachineRun) {
  for (const char* city : {"geo/osm-helsinki-center", "geo/osm-monaco"}) {
    const std::string d = cli::shared_data(city) + "/";
    if (!fs::exists(d + "highways.geojson")) GTEST_SKIP() << "shared data not found: " << d;
    const std::vector<std::string> args = {
        "--osm-highways",  d + "highways.geojson",  "--osm-areas", d + "areas.geojson",
        "--osm-buildings", d + "buildings.geojson", "--seed",      "3"};
    for (int n : {3, 8}) expect_merge_identical(args, n, city);
  }
}

TEST(PpmPlaceShard, AShardWritesTheWholeSitesLots) {
  TempDir t;
  const std::string d = std::string(GF_SOURCE_DIR) + "/examples/data/berlin-neukoelln/";
  const std::vector<std::string> args = {"--osm-highways",  d + "highways.geojson",  "--osm-areas", d + "areas.geojson",
                                         "--osm-buildings", d + "buildings.geojson", "-q"};
  ASSERT_EQ(cli::run_ppm_place(with(args, {"-o", t.file("p.geojson"), "--lots-output", t.file("one.geojson")}), t).code,
            0);
  ASSERT_EQ(cli::run_ppm_place(
                with(args, {"-o", t.file("s.geojson"), "--lots-output", t.file("shard.geojson"), "--shard", "1/3"}), t)
                .code,
            0);
  const std::string one = cli::read_text(t.file("one.geojson")), shard = cli::read_text(t.file("shard.geojson"));
  EXPECT_EQ(cli::without_generator_line(shard), cli::without_generator_line(one));
  EXPECT_GT(cli::read_json(t.file("one.geojson"))["features"].size(), 45u);
  EXPECT_FALSE(cli::read_json(t.file("shard.geojson"))["generator"].contains("shard"));
}

TEST(PpmPlaceShard, BadShardFlagsAreUsageErrors) {
  TempDir t;
  const std::string lots = cli::fixture("lots_all_strategies.geojson");
  for (const std::string bad : {"8/8", "3-8", "/8", "1/", "0/0", "-1/3", "a/b", "1/3/5", "1/100001"}) {
    const RunResult r =
        cli::run_ppm_place({"--units", "metres", "-i", lots, "-o", t.file("p.geojson"), "--shard", bad}, t);
    EXPECT_EQ(r.code, 2) << bad << "\n" << describe(r);
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  }
  const RunResult gpkg =
      cli::run_ppm_place({"--units", "metres", "-i", lots, "-o", t.file("p.gpkg"), "--shard", "0/2"}, t);
  EXPECT_EQ(gpkg.code, 2) << describe(gpkg);
  const RunResult preview = cli::run_ppm_place(
      {"--units", "metres", "-i", lots, "-o", t.file("p.geojson"), "--preview", t.file("p.png"), "--shard", "0/2"}, t);
  EXPECT_EQ(preview.code, 2) << describe(preview);
  const RunResult tile =
      cli::run_ppm_place({"--units", "metres", "-i", lots, "-o", t.file("p.geojson"), "--shard-tile", "50"}, t);
  EXPECT_EQ(tile.code, 2) << describe(tile);
  EXPECT_TRUE(t.entries().empty());
}

TEST(PpmPlaceShard, BadMergesNameTheShardAndWriteNothing) {
  TempDir t;
  const std::string lots = t.file("lots.geojson");
  cli::write_text(lots, abutting_lots().dump());
  auto shard = [&](int k, int n, const std::string& seed, const std::string& name) {
    const RunResult r = cli::run_ppm_place({"--units", "metres", "-i", lots, "--seed", seed, "-o", t.file(name),
                                            "--shard", std::to_string(k) + "/" + std::to_string(n)},
                                           t);
    EXPECT_EQ(r.code, 0) << describe(r);
    return t.file(name);
  };
  const std::string s0 = shard(0, 3, "1", "s0.geojson"), s1 = shard(1, 3, "1", "s1.geojson"),
                    s2 = shard(2, 3, "1", "s2.geojson");
  const std::string other_seed = shard(2, 3, "2", "seed2.geojson");
  const std::string other_n = shard(1, 2, "1", "n2.geojson");
  TempDir out;
  auto merge = [&](const std::vector<std::string>& shards) {
    std::vector<std::string> args = {"merge", "-o", out.file("plants.geojson"), "-i"};
    args.insert(args.end(), shards.begin(), shards.end());
    return cli::run_ppm_place(args, t);
  };
  struct Case {
    std::vector<std::string> shards;
    std::string names;
  };
  const std::string plain = t.file("plain.geojson");
  ASSERT_EQ(cli::run_ppm_place({"--units", "metres", "-i", lots, "-o", plain}, t).code, 0);
  std::string cut = cli::read_text(s1);
  cut.resize(cut.size() / 2);
  cli::write_text(t.file("cut.geojson"), cut);
  std::string edited = cli::read_text(s1);
  const auto second = edited.find("\n{", edited.find("\n{") + 1);
  ASSERT_NE(second, std::string::npos);
  edited.erase(second, edited.find('\n', second + 1) - second);  // one plant less
  cli::write_text(t.file("edited.geojson"), edited);
  const Case cases[] = {
      {{s0, s2}, "shard 1/3"},                           // missing
      {{s0, s1, other_seed}, "seed2.geojson"},           // another seed
      {{s0, s1, s2, other_n}, "n2.geojson"},             // another N
      {{s0, s1, s1, s2}, "s1.geojson"},                  // twice
      {{s0, plain, s2}, "plain.geojson"},                // not a shard
      {{s0, t.file("cut.geojson"), s2}, "cut.geojson"},  // cut short
      {{s0, t.file("edited.geojson"), s2}, "edited.geojson"},
      {{lots}, "lots.geojson"},  // another writer's GeoJSON
  };
  for (const Case& c : cases) {
    const RunResult r = merge(c.shards);
    EXPECT_EQ(r.code, 1) << c.names << "\n" << describe(r);
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_TRUE(out.entries().empty()) << c.names;
  }
  EXPECT_EQ(merge({s2, s0, s1}).code, 0);
  EXPECT_EQ(out.entries(), std::vector<std::string>{"plants.geojson"});
}

TEST(PpmPlaceShard, AShardThatFailedIsRunAgainToTheSameBytes) {
  TempDir t;
  const std::string lots = t.file("lots.geojson");
  cli::write_text(lots, abutting_lots().dump());
  const std::vector<std::string> args = {"--units", "metres", "-i", lots, "--shard", "2/3"};
  // A first try that cannot write (its folder is missing) leaves nothing.
  const RunResult failed = cli::run_ppm_place(with(args, {"-o", t.file("missing/s2.geojson")}), t);
  EXPECT_EQ(failed.code, 3) << describe(failed);
  const RunResult first = cli::run_ppm_place(with(args, {"-o", t.file("s2.geojson")}), t);
  ASSERT_EQ(first.code, 0) << describe(first);
  const std::string bytes = cli::read_text(t.file("s2.geojson"));
  const RunResult again = cli::run_ppm_place(with(args, {"-o", t.file("s2.geojson"), "--threads", "1"}), t);
  ASSERT_EQ(again.code, 0) << describe(again);
  // Same plants; the generator records the arguments, which differ by --threads.
  EXPECT_EQ(cli::without_generator_line(cli::read_text(t.file("s2.geojson"))), cli::without_generator_line(bytes));
  const RunResult same = cli::run_ppm_place(with(args, {"-o", t.file("s2.geojson")}), t);
  ASSERT_EQ(same.code, 0) << describe(same);
  EXPECT_EQ(cli::read_text(t.file("s2.geojson")), bytes);
  const std::vector<std::string> left = t.entries();
  EXPECT_EQ(left, (std::vector<std::string>{"lots.geojson", "s2.geojson"}));
}

}  // namespace

namespace {

// coverage-infer fit --shard K/N and coverage-infer merge: each lot's fit is
// its own, so the shards' lots merged are the one-machine lots file.
TEST(CoverageInferFitShard, MergeOfTheBerlinFitIsTheOneMachineFit) {
  TempDir t;
  const std::string d = std::string(GF_SOURCE_DIR) + "/examples/data/berlin-neukoelln/";
  const RunResult placed = cli::run_ppm_place(
      {"--osm-highways", d + "highways.geojson", "--osm-areas", d + "areas.geojson", "--osm-buildings",
       d + "buildings.geojson", "-o", t.file("p.geojson"), "--lots-output", t.file("lots.geojson"), "-q"},
      t);
  ASSERT_EQ(placed.code, 0) << describe(placed);
  const std::vector<std::string> args = {"fit", "-i", d + "trees.geojson", "--lots", t.file("lots.geojson"), "-q"};
  const std::string out = t.file("fitted.geojson");
  ASSERT_EQ(cli::run_tool("coverage-infer", with(args, {"-o", out}), t).code, 0);
  const std::string expected = cli::read_text(out);
  fs::remove(out);
  for (int n : {3, 8}) {
    std::vector<std::string> merge = {"merge", "-q", "-o", out, "-i"};
    for (int k = 0; k < n; ++k) {
      const std::string shard = t.file("fit-" + std::to_string(k) + ".geojson");
      const RunResult r = cli::run_tool(
          "coverage-infer", with(args, {"-o", shard, "--shard", std::to_string(k) + "/" + std::to_string(n)}), t);
      ASSERT_EQ(r.code, 0) << describe(r);
      merge.push_back(shard);
    }
    std::swap(merge[5], merge.back());  // any order
    const RunResult m = cli::run_tool("coverage-infer", merge, t);
    ASSERT_EQ(m.code, 0) << describe(m);
    EXPECT_TRUE(cli::read_text(out) == expected) << "N = " << n << ": the merged fit differs from one machine's";
    fs::remove(out);
  }
  // Shards of ppm-place are not shards of a fit.
  const RunResult wrong = cli::run_ppm_place({"--units", "metres", "-i", cli::fixture("lots_all_strategies.geojson"),
                                              "-o", t.file("pp.geojson"), "--shard", "0/1"},
                                             t);
  ASSERT_EQ(wrong.code, 0) << describe(wrong);
  const RunResult refused = cli::run_tool("coverage-infer", {"merge", "-o", out, "-i", t.file("pp.geojson")}, t);
  EXPECT_EQ(refused.code, 1) << describe(refused);
  EXPECT_NE(refused.err.find("not written by coverage-infer"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
