// ppm-place merge: the shards of a --shard K/N run back into the one file
// the one-machine run writes (lib/ppm/shard.h).
#include "merge.h"

#include "io/vector.h"
#include "ppm/shard.h"

namespace ppm_place {

CLI::App* add_merge_subcommand(CLI::App& app, MergeFlags& f) {
  CLI::App* s = app.add_subcommand(
      "merge",
      "Merges the shards of a run cut with --shard K/N (in any order) into one plants file, byte-identical\n"
      "to the run on one machine with the same inputs, seed and arguments (its generator names this -o).");
  s->fallthrough();
  s->add_option("-i,--input", f.shards, "The shards (GeoJSON written by ppm-place --shard K/N), all N of them")
      ->expected(1, -1)
      ->required()
      ->check(gf::InputPath);
  s->add_option("-o,--output", f.output,
                "Plants to write, format by extension or --format ('-' = GeoJSON on standard output)")
      ->required()
      ->check(gf::OutputPath);
  s->add_option("--format", f.format, "Output format: " + gf::io::vector_format_names() + " (default: by extension)");
  return s;
}

void run_merge(const MergeFlags& f, gf::CommonOptions& common) {
  if (f.output == "-") common.quiet = true;
  const std::size_t n =
      gf::ppm::merge_shard_files(f.shards, f.output, f.format, "ppm-place",
                                 [&](const std::string& w, const std::string& what) { common.warn(w, what); });
  common.info("merged " + std::to_string(n) + " plants from " + std::to_string(f.shards.size()) + " shards");
}

}  // namespace ppm_place
