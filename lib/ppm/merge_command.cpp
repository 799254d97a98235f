#include "ppm/merge_command.h"

#include "io/vector.h"
#include "ppm/shard.h"

namespace gf::ppm {

CLI::App* add_merge_subcommand(CLI::App& app, MergeFlags& f, const std::string& what, const std::string& of) {
  CLI::App* s = app.add_subcommand(
      "merge", "Merges the shards of a run cut with " + of + " (in any order) into one " + what +
                   " file, byte-identical\nto the run on one machine with the same inputs, seed and arguments (its "
                   "generator names this -o).");
  s->fallthrough();
  s->add_option("-i,--input", f.shards, "The shards (GeoJSON written by " + of + "), all N of them")
      ->expected(1, -1)
      ->required()
      ->check(InputPath);
  s->add_option("-o,--output", f.output,
                "The " + what + " to write, format by extension or --format ('-' = GeoJSON on standard output)")
      ->required()
      ->check(OutputPath);
  s->add_option("--format", f.format, "Output format: " + io::vector_format_names() + " (default: by extension)");
  return s;
}

void run_merge(const MergeFlags& f, CommonOptions& common, const std::string& tool, const std::string& what) {
  if (f.output == "-") common.quiet = true;
  const std::size_t n = merge_shard_files(f.shards, f.output, f.format, tool,
                                          [&](const std::string& w, const std::string& m) { common.warn(w, m); });
  common.info("merged " + std::to_string(n) + " " + what + " from " + std::to_string(f.shards.size()) + " shards");
}

}  // namespace gf::ppm
