// Pixel-training lists (coverage-infer train-pixels): "IMAGE MASK [R,G,B]
// [WEIGHT]" lines. The list lies in a folder with four small rasters it may
// name: a.png and b.png (4 x 4), c.png (8 x 8), d.tif (4 x 4, GeoTIFF).
#include <vector>

#include "coverage/pixel_classifier.h"
#include "coverage/raster.h"
#include "fuzz.h"

namespace {

void write_rasters() {
  using namespace gf;
  const std::vector<std::uint8_t> small = {0, 255, 0, 255, 255, 0, 255, 0, 0, 0, 255, 255, 255, 255, 0, 0};
  const std::vector<std::uint8_t> large(64, 255);
  const coverage::GeoReference g = coverage::georeference_from_extent(0, 0, 4, 4, 4, 4);
  fuzz::write_file("a.png", coverage::encode_coverage(small, 4, 4, {}, "a.png"));
  fuzz::write_file("b.png", coverage::encode_coverage(small, 4, 4, {}, "b.png"));
  fuzz::write_file("c.png", coverage::encode_coverage(large, 8, 8, {}, "c.png"));
  fuzz::write_file("d.tif", coverage::encode_coverage(small, 4, 4, g, "d.tif"));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool written = (write_rasters(), true);
  (void)written;
  const std::string path = gf::fuzz::write_file("train.txt", gf::fuzz::text(data, size));
  return gf::fuzz::run([&] { gf::coverage::read_training_list(path); });
}
