// What every tool's main shares: the common flags, the error-to-exit-code
// mapping and the message format "tool: error: where: what".
//
//   int main(int argc, char** argv) {
//     return gf::run_tool("ppm-place", "Places plants ...", argc, argv,
//                         [&](CLI::App& app, gf::CommonOptions& common) { ...add flags... },
//                         [&](gf::CommonOptions& common) { ...do the work... });
//   }
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/progress.h"

namespace gf {

struct CommonOptions {
  std::string tool;
  std::string config;             // --config FILE (JSON)
  std::vector<std::string> sets;  // --set name=value, repeatable
  std::uint64_t seed = 1;         // --seed
  bool quiet = false;             // -q
  int verbose = 0;                // -v (repeatable)
  std::string progress = "auto";  // --progress[=json]
  std::string command_line;       // the arguments, for the generator block

  ProgressMode progress_mode() const { return parse_progress_mode(progress, quiet); }
  // Prints "tool: warning: where: what" unless quiet.
  void warn(const std::string& where, const std::string& what) const;
  // Prints "tool: where: what" when -v was given.
  void info(const std::string& what) const;
};

const char* version_string();

// Parses the command line, runs `work`, and maps errors to exit codes.
// `presets`: whether the tool reads presets, i.e. offers --config and --set.
int run_tool(const std::string& tool, const std::string& description, int argc, char** argv,
             const std::function<void(CLI::App&, CommonOptions&)>& add_flags,
             const std::function<void(CommonOptions&)>& work, bool presets = true);

}  // namespace gf
