// The sharded forestry chain of scripts/slurm (placement -> merge -> growth
// -> tileset, the stages the Slurm jobs run) on the Berlin sample, run by
// scripts/slurm/run-local as an 8-task array on this machine, against the
// tools run once on one machine: the plants and every tile byte for byte.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_util.h"

namespace {

using cli::RunResult;
using cli::TempDir;
namespace fs = std::filesystem;

std::string describe(const RunResult& r) {
  return r.command + "\nexit " + std::to_string(r.code) + "\nstderr: " + r.err + "\nstdout: " + r.out;
}

TEST(ForestryChain, EightShardsOnTheBerlinSampleAreTheOneMachineRun) {
  TempDir t;
  const std::string d = std::string(GF_SOURCE_DIR) + "/examples/data/berlin-neukoelln/";
  const std::vector<std::string> inputs = {"--osm-highways",    d + "highways.geojson", "--osm-areas",
                                           d + "areas.geojson", "--osm-buildings",      d + "buildings.geojson"};
  const fs::path out = t.path() / "chain";
  std::vector<std::string> args = {"GF_JOBS=2",
                                   "GF_CONFIG_DIR=" + cli::config_dir(),
                                   std::string(GF_SOURCE_DIR) + "/scripts/slurm/run-local",
                                   out.string(),
                                   "8",
                                   "--seed",
                                   "7",
                                   "--bin",
                                   GF_BIN_DIR,
                                   "--"};
  args.insert(args.end(), inputs.begin(), inputs.end());
  const RunResult chain = cli::run_program("env", args, t);
  ASSERT_EQ(chain.code, 0) << describe(chain);
  for (int k = 0; k < 8; ++k)
    EXPECT_TRUE(fs::exists(out / "shards" / ("plants-" + std::to_string(k) + ".geojson"))) << k;

  // One machine: the same flags, the plants to the same path (the
  // generator records it), the tiles into a folder of their own.
  const fs::path plants = out / "plants.geojson";
  fs::rename(plants, out / "plants.chain.geojson");
  std::vector<std::string> place = inputs;
  for (const std::string& a : std::vector<std::string>{"-o", plants.string(), "--seed", "7", "-q"}) place.push_back(a);
  const RunResult one = cli::run_ppm_place(place, t);
  ASSERT_EQ(one.code, 0) << describe(one);
  // The lots as placed (shard 0 of the chain wrote them), from one machine.
  std::vector<std::string> with_lots = inputs;
  for (const std::string& a : std::vector<std::string>{"-o", t.file("p.geojson"), "--seed", "7", "--lots-output",
                                                       (t.path() / "lots.geojson").string()})
    with_lots.push_back(a);
  ASSERT_EQ(cli::run_ppm_place(with_lots, t).code, 0);
  EXPECT_TRUE(cli::read_text(plants.string()) == cli::read_text((out / "plants.chain.geojson").string()))
      << "the chain's plants differ from one machine's";
  EXPECT_EQ(cli::without_generator_line(cli::read_text((t.path() / "lots.geojson").string())),
            cli::without_generator_line(cli::read_text((out / "lots.geojson").string())));

  const fs::path tiles = t.path() / "tiles";
  const RunResult grow = cli::run_tool("grow-trees",
                                       {"-i", plants.string(), "--lots", (out / "lots.geojson").string(), "--tiles",
                                        tiles.string(), "--seed", "7", "-q"},
                                       t);
  ASSERT_EQ(grow.code, 0) << describe(grow);
  const std::vector<std::string> files = cli::files_under(tiles, "shards/");
  ASSERT_GT(files.size(), 4u);
  EXPECT_EQ(cli::files_under(out / "tiles", "shards/"), files);
  for (const std::string& f : files)
    EXPECT_TRUE(cli::read_text((tiles / f).string()) == cli::read_text((out / "tiles" / f).string())) << f;
}

TEST(ForestryChain, BadArgumentsAreUsageErrors) {
  TempDir t;
  const std::string script = std::string(GF_SOURCE_DIR) + "/scripts/slurm/run-local";
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{t.file("o")},
                                             {t.file("o"), "x", "--", "-i", "l.geojson"},
                                             {t.file("o"), "0", "--", "-i", "l.geojson"},
                                             {t.file("o"), "3", "--seed"},
                                             {t.file("o"), "3"},
                                             {t.file("o"), "3", "--"}}) {
    const RunResult r = cli::run_program(script, bad, t);
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_NE(r.err.find("usage"), std::string::npos) << r.err;
  }
}

}  // namespace
