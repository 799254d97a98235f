// Rasters as coverage-infer reads them: the georeference (GeoTIFF tags and
// keys, or any raster format's) through GDAL by raster_georeference in
// adapters/gdal_raster.cpp, then the pixels through OpenImageIO with the
// georeference again (read_raster). Seeds: the TIFFs under tests/data (scripts/fuzz).
#include "coverage/raster.h"
#include "fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gf::fuzz::write_file("raster.tif", gf::fuzz::text(data, size));
  gf::fuzz::run([&] { gf::coverage::raster_georeference(path); });
  return gf::fuzz::run([&] { gf::coverage::read_raster(path); });
}
