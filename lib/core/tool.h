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
  std::string config;                  // --config FILE (JSON)
  std::vector<std::string> sets;       // --set name=value, repeatable
  std::uint64_t seed = 1;              // --seed
  bool quiet = false;                  // -q
  int verbose = 0;                     // -v (repeatable)
  std::string progress = "auto";       // --progress[=json]
  std::string command_line;            // the arguments, for the generator block
  std::vector<std::string> arguments;  // the same, one a word (argv[1..])

  ProgressMode progress_mode() const { return parse_progress_mode(progress, quiet); }
  // Prints "tool: warning: where: what" unless quiet.
  void warn(const std::string& where, const std::string& what) const;
  // Prints "tool: where: what" when -v was given.
  void info(const std::string& what) const;
};

const char* version_string();

// `text` with control characters and DEL escaped as \xNN, for messages.
std::string printable(const std::string& text);

// Marks a flag's value as a path the tool reads or writes:
//   app.add_option("-i,--input", f.input, "...")->check(gf::InputPath);
//   app.add_option("-o,--output", f.output, "...")->check(gf::OutputPath);
// After parsing, before `work`, run_tool checks the marked paths with
// core/output.h check_paths: no output overwrites an input or another
// output, every output's folder is writable (exit 2 or 3 before any work).
// --config is an input.
extern const CLI::Validator InputPath;
extern const CLI::Validator OutputPath;

// Parses the command line, runs `work`, and maps errors to exit codes.
// Before `work`: the marked paths are checked (above), and every value of a
// numeric flag must be a finite number, an integer one written in decimal
// (no sign on an unsigned one; exit 2 naming the flag). SIGPIPE is ignored:
// a reader that went away is a write error. After `work`, standard output
// must have taken everything written to it (else exit 3).
// Messages escape control characters (a lot id with terminal codes prints
// as \x1b[...).
// `presets`: whether the tool reads presets, i.e. offers --config and --set.
int run_tool(const std::string& tool, const std::string& description, int argc, char** argv,
             const std::function<void(CLI::App&, CommonOptions&)>& add_flags,
             const std::function<void(CommonOptions&)>& work, bool presets = true);

}  // namespace gf
