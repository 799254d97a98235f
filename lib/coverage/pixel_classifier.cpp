// Training lists of the pixel model (coverage/pixel_classifier.h); the
// model itself is in adapters/opencv_pixel_classifier.cpp.
#include "coverage/pixel_classifier.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/output.h"

namespace gf::coverage {

std::vector<std::uint8_t> decode_mask(const Raster& mask, const int* colour) {
  const std::size_t n = static_cast<std::size_t>(mask.width) * mask.height;
  std::vector<std::uint8_t> m(n);
  if (!colour) {
    for (std::size_t i = 0; i < n; ++i) m[i] = mask.data[i * mask.channels] > 0.0f;
    return m;
  }
  if (mask.channels < 3) throw InputError(mask.path, "a mask colour needs an RGB mask");
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = &mask.data[i * mask.channels];
    m[i] = std::lround(p[0] * 255) == colour[0] && std::lround(p[1] * 255) == colour[1] &&
           std::lround(p[2] * 255) == colour[2];
  }
  return m;
}

std::vector<LabelledImage> read_training_list(const std::string& path, std::uint64_t max_pixels) {
  const std::string text = read_file(path, kMaxTrainingListBytes);
  std::istringstream in(text);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const auto resolve = [&](const std::string& p) {
    const std::filesystem::path q(p);
    return (q.is_absolute() ? q : dir / q).lexically_normal().string();
  };
  std::vector<LabelledImage> out;
  std::uint64_t pixels = 0;  // of the images and masks read so far
  std::string line;
  {
    std::uint64_t entries = 0;
    for (std::istringstream count(text); std::getline(count, line);)
      if (line.substr(0, line.find('#')).find_first_not_of(" \t\r\v\f") != std::string::npos) ++entries;
    if (entries * 2 * kMinCountedPixels > max_pixels)
      throw InputError(path, std::to_string(entries) + " images and masks of at least " +
                                 std::to_string(kMinCountedPixels) + " pixels each: more than " +
                                 std::to_string(max_pixels) + " pixels in all (--max-pixels)");
  }
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number);
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    if (w.size() < 2 || w.size() > 4) throw InputError(where, "expected IMAGE MASK [R,G,B] [WEIGHT]");
    int colour[3];
    bool has_colour = false;
    LabelledImage l;
    for (std::size_t k = 2; k < w.size(); ++k) {
      char tail = 0;
      if (w[k].find(',') != std::string::npos) {
        if (std::sscanf(w[k].c_str(), "%d,%d,%d%c", &colour[0], &colour[1], &colour[2], &tail) != 3)
          throw InputError(where, "'" + w[k] + "' is not a colour R,G,B");
        for (const int c : colour)
          if (c < 0 || c > 255) throw InputError(where, "colour '" + w[k] + "': R, G and B must be in [0, 255]");
        has_colour = true;
      } else if (std::sscanf(w[k].c_str(), "%lf%c", &l.weight, &tail) != 1 ||
                 !(l.weight > 0.0 && l.weight <= kMaxTrainingWeight)) {
        throw InputError(where,
                         "'" + w[k] + "' is not a weight in (0, " + std::to_string(int(kMaxTrainingWeight)) + "]");
      }
    }
    // Both rasters count against the limit, checked from their headers.
    auto read_counted = [&](const std::string& file) {
      const std::uint64_t left = max_pixels > pixels ? max_pixels - pixels : 0;
      Raster r;
      try {
        r = read_raster(resolve(file), left);
        refuse_no_data(r, "a training image or mask");
      } catch (const InputError& e) {
        if (left < max_pixels && std::string(e.what()).find("--max-pixels") != std::string::npos)
          throw InputError(where, "the images of the list hold more than " + std::to_string(max_pixels) +
                                      " pixels in all (--max-pixels)");
        throw;
      }
      pixels += std::max(kMinCountedPixels, static_cast<std::uint64_t>(r.width) * static_cast<std::uint64_t>(r.height));
      return r;
    };
    l.image = read_counted(w[0]);
    const Raster mask = read_counted(w[1]);
    if (mask.width != l.image.width || mask.height != l.image.height)
      throw InputError(where, "the mask is " + std::to_string(mask.width) + "x" + std::to_string(mask.height) +
                                  ", the image " + std::to_string(l.image.width) + "x" +
                                  std::to_string(l.image.height));
    l.truth = decode_mask(mask, has_colour ? colour : nullptr);
    out.push_back(std::move(l));
  }
  if (out.empty()) throw InputError(path, "the training list names no images");
  return out;
}

}  // namespace gf::coverage
