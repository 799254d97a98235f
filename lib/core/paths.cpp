#include "core/paths.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core/error.h"

namespace gf {

std::string config_file(const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("GF_CONFIG_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "gestalt-forest" / "configs");
  dirs.emplace_back(GF_INSTALL_CONFIG_DIR);
  dirs.emplace_back(GF_SOURCE_CONFIG_DIR);
  for (const fs::path& d : dirs)
    if (fs::exists(d / name, ec)) return (d / name).string();
  throw InputError(name, "built-in preset file not found (set GF_CONFIG_DIR to the configs/ folder)");
}

}  // namespace gf
