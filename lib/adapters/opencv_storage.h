// Atomic writing of OpenCV FileStorage files (the learned models): the file
// is written as ".partial-NAME" beside its target and renamed only when it is
// complete; on failure the partial file is removed and WriteError names the
// target. Included by adapters only.
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "core/error.h"

namespace gf::adapters {

template <class Write>
void write_storage(const std::string& path, const std::string& what, Write&& write) {
  const std::filesystem::path target(path);
  const std::filesystem::path tmp = target.parent_path() / (".partial-" + target.filename().string());
  auto fail = [&](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw WriteError(path, "cannot write the " + what + ": " + why);
  };
  try {
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE);
    if (!fs.isOpened()) fail("cannot open for writing");
    write(fs);
    fs.release();
    std::filesystem::rename(tmp, target);
  } catch (const cv::Exception& e) {
    fail(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    fail(e.what());
  }
}

}  // namespace gf::adapters
