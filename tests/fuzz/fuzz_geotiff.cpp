// Rasters as coverage-infer reads them, for the GeoTIFF tags (ModelTiepoint,
// ModelPixelScale, ModelTransformation, GeoKeyDirectory) read from the TIFF
// directory by adapters/oiio_raster.cpp; the pixels go through OpenImageIO.
#include "coverage/raster.h"
#include "fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gf::fuzz::write_file("raster.tif", gf::fuzz::text(data, size));
  return gf::fuzz::run([&] { gf::coverage::read_raster(path); });
}
