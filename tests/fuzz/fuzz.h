// What every harness shares: the fuzz bytes as text or as a file, and the
// rule that an input the library refuses with gf::Error (or any other
// std::exception) is a rejected input, not a finding. A crash, a sanitizer
// report, a hang or a leak is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "core/error.h"

namespace gf::fuzz {

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A folder of this process's own for the harnesses' files, removed at exit
// (scripts/fuzz also points TMPDIR at a folder it removes, for runs that crash).
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path* dir = [] {
    auto* d =
        new std::filesystem::path(std::filesystem::temp_directory_path() / ("gf-fuzz-" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(*dir, ignored);
    });
    return d;
  }();
  return *dir;
}

// Writes `bytes` to work_dir()/name (replacing it) and returns the path.
inline std::string write_file(const std::string& name, std::string_view bytes) {
  const std::string path = (work_dir() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// Runs `f`; refusals are fine.
template <class F>
int run(F&& f) {
  try {
    f();
  } catch (const gf::Error&) {
  } catch (const std::exception&) {
  }
  return 0;
}

}  // namespace gf::fuzz
