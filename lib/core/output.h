// Atomic output: every file a tool writes is first written to a temporary
// name in the same folder and renamed into place only when all outputs of the
// run are complete, so a failed run leaves no half-written or partial set of
// files. The path "-" means standard output.
#pragma once

#include <string>
#include <vector>

namespace gf {

class OutputSet {
 public:
  // Queues `bytes` for `path` (nothing touches the disk yet).
  void add(std::string path, std::string bytes);
  // Writes every queued file to a temporary name, then renames them all.
  // Throws WriteError (exit 3) and removes every temporary on failure.
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

// Reads a whole file; throws InputError naming the path when it cannot.
std::string read_file(const std::string& path);

}  // namespace gf
