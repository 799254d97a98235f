// ppm-place's merge subcommand (merge.cpp).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/tool.h"

namespace ppm_place {

struct MergeFlags {
  std::vector<std::string> shards;
  std::string output, format;
};
CLI::App* add_merge_subcommand(CLI::App& app, MergeFlags& flags);
void run_merge(const MergeFlags& flags, gf::CommonOptions& common);

}  // namespace ppm_place
