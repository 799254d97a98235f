// Small helpers shared by the unit tests: scratch folders and files.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace gf_test {

namespace fs = std::filesystem;

// A folder under the system temp dir for one test process (created, not
// emptied); the process id keeps tests that ctest runs side by side apart.
inline fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gf_test_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

inline void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

}  // namespace gf_test
