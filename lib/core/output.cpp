#include "core/output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/error.h"

namespace gf {

void OutputSet::add(std::string path, std::string bytes) { files_.emplace_back(std::move(path), std::move(bytes)); }

void OutputSet::commit() {
  std::vector<std::string> temps;
  auto cleanup = [&] {
    for (const std::string& t : temps) std::remove(t.c_str());
  };
  for (const auto& [path, bytes] : files_) {
    if (path == "-") {
      temps.emplace_back();
      continue;
    }
    const std::string temp = path + ".tmp-" + std::to_string(getpid());
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f) {
      const std::string why = std::strerror(errno);
      cleanup();
      throw WriteError(path, "cannot write: " + why);
    }
    temps.push_back(temp);
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
      cleanup();
      throw WriteError(path, "cannot write: disk full or I/O error");
    }
  }
  for (std::size_t i = 0; i < files_.size(); ++i) {
    const auto& [path, bytes] = files_[i];
    if (path == "-") {
      std::fwrite(bytes.data(), 1, bytes.size(), stdout);
      std::fflush(stdout);
      continue;
    }
    if (std::rename(temps[i].c_str(), path.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      cleanup();
      throw WriteError(path, "cannot rename into place: " + why);
    }
    temps[i].clear();
  }
  files_.clear();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace gf
