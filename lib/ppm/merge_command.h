// The 'merge' subcommand of the tools that write shards (ppm-place,
// coverage-infer fit): flags, help and work in one place (ppm/shard.h does
// the merging).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/tool.h"

namespace gf::ppm {

struct MergeFlags {
  std::vector<std::string> shards;
  std::string output, format;
};

// `what`: what the shards hold, for the help ("plants", "lots"); `of`: the
// command that wrote them ("ppm-place --shard K/N").
CLI::App* add_merge_subcommand(CLI::App& app, MergeFlags& flags, const std::string& what, const std::string& of);

// Merges into flags.output; `tool` is the generator's tool name.
void run_merge(const MergeFlags& flags, CommonOptions& common, const std::string& tool, const std::string& what);

}  // namespace gf::ppm
