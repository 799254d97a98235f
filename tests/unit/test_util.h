// Small helpers shared by the unit tests: scratch folders and files, and
// where the shared real data lies.
#pragma once

#include <cstdlib>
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

// $GF_SHARED_DATA/meshes, else ../shared/data/meshes beside the checkout; it may be missing (a user's
// clone), and the tests that read it skip then.
inline fs::path shared_meshes() {
  if (const char* env = std::getenv("GF_SHARED_DATA"); env && *env) return fs::path(env) / "meshes";
  return fs::path(__FILE__).parent_path() / "../../../shared/data/meshes";
}

// The up axis of a shared OBJ, by its folder: the CityGML (Ingolstadt) and
// CityJSON exports are z up, the IFC and AC3D ones y up.
inline bool shared_obj_is_z_up(const fs::path& obj) {
  const std::string folder = obj.parent_path().filename().string();
  return folder.rfind("ingolstadt", 0) == 0 || folder.rfind("cityjson", 0) == 0;
}

}  // namespace gf_test
