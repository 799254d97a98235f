// coverage-infer's subcommands besides the coverage map (main.cpp).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "core/tool.h"

namespace coverage_infer {

// coverage-infer stats: point-pattern statistics of points in lots.
struct StatsFlags {
  std::string points, lots, output, plot, compare, compare_label = "compare", where;
  std::string units = "lonlat";
  bool uniform = false;
  bool by_zone = false;
  int min_points = 10;
  double r_max = 0.0;
  int bins = 50;
};
CLI::App* add_stats_subcommand(CLI::App& app, StatsFlags& flags);
void run_stats(const StatsFlags& flags, gf::CommonOptions& common);

}  // namespace coverage_infer
