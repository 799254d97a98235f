// coverage-infer's subcommands besides the coverage map (main.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/tool.h"
#include "io/gis_flags.h"

namespace coverage_infer {

// --where KEY=VALUE (or KEY): whether a feature's properties match; "" matches all.
bool property_matches(const nlohmann::json& properties, const std::string& where);

// coverage-infer stats: point-pattern statistics of points in lots.
struct StatsFlags {
  std::string points, lots, output, plot, compare, compare_label = "compare", where, highways;
  std::string units = "lonlat";
  gf::io::GisFlags gis;
  bool uniform = false;
  bool by_zone = false;
  int min_points = 10;
  double r_max = 0.0;
  int bins = 50;
};
CLI::App* add_stats_subcommand(CLI::App& app, StatsFlags& flags);
void run_stats(const StatsFlags& flags, gf::CommonOptions& common);

}  // namespace coverage_infer

namespace coverage_infer {

// coverage-infer train: synthetic pairs -> the parameter model.
struct TrainFlags {
  std::string model = "configs/ppm-params-model.yml.gz";
  std::size_t pairs = 20000, test_pairs = 2000;
  std::uint64_t test_seed = 2;
  std::string report;
};
CLI::App* add_train_subcommand(CLI::App& app, TrainFlags& flags);
void run_train(const TrainFlags& flags, gf::CommonOptions& common);

// coverage-infer fit: tree inventory (points) + lots -> lots with inferred
// strategy and parameters; coverage-infer reconstruct: coverage map + lots
// -> the covered regions of every lot as lots with inferred parameters.
struct FitFlags {
  std::string points, image, lots, output, model, id_property, where, preview, background;
  std::string units = "lonlat";
  gf::io::GisFlags gis;
  bool skip_invalid = false;
  std::uint64_t max_pixels = 0;  // the tool's --max-pixels
  std::string shard;             // fit: --shard K/N
  double shard_tile = 0.0;       // fit: --shard-tile (0: by the site and N)
};
CLI::App* add_fit_subcommand(CLI::App& app, FitFlags& flags);
CLI::App* add_reconstruct_subcommand(CLI::App& app, FitFlags& flags);
void run_fit(const FitFlags& flags, gf::CommonOptions& common);

void run_reconstruct(const FitFlags& flags, gf::CommonOptions& common);

}  // namespace coverage_infer
