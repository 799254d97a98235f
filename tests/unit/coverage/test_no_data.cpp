// Float rasters with NaN as no data (issue 12): read as no-data pixels, never
// vegetation and outside the vegetation fraction; refused where a reader
// needs data everywhere; an all-NaN raster and infinities are errors.
#include <gtest/gtest.h>

#include "../test_util.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "coverage/coverage_map.h"
#include "coverage/raster.h"

namespace {

using namespace gf::coverage;

// A little-endian, uncompressed, one-strip float32 RGB TIFF (w x h, row by row).
std::string float_tiff(int w, int h, const std::vector<float>& rgb) {
  std::string out = std::string("II*\0", 4);
  auto u16 = [&](std::uint16_t v) { out.append(reinterpret_cast<const char*>(&v), 2); };
  auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  const std::uint32_t pixels_at = 8, bytes = static_cast<std::uint32_t>(rgb.size() * 4);
  const std::uint32_t bits_at = pixels_at + bytes, format_at = bits_at + 6, ifd_at = format_at + 6;
  u32(ifd_at);
  out.append(reinterpret_cast<const char*>(rgb.data()), bytes);
  for (int k = 0; k < 3; ++k) u16(32);  // BitsPerSample
  for (int k = 0; k < 3; ++k) u16(3);   // SampleFormat: IEEE float
  struct Entry {
    std::uint16_t tag, type;
    std::uint32_t count, value;
  };
  const std::vector<Entry> entries = {{256, 4, 1, static_cast<std::uint32_t>(w)},
                                      {257, 4, 1, static_cast<std::uint32_t>(h)},
                                      {258, 3, 3, bits_at},
                                      {259, 3, 1, 1},  // no compression
                                      {262, 3, 1, 2},  // RGB
                                      {273, 4, 1, pixels_at},
                                      {277, 3, 1, 3},
                                      {278, 4, 1, static_cast<std::uint32_t>(h)},
                                      {279, 4, 1, bytes},
                                      {284, 3, 1, 1},  // chunky
                                      {339, 3, 3, format_at}};
  u16(static_cast<std::uint16_t>(entries.size()));
  for (const Entry& e : entries) {
    u16(e.tag), u16(e.type), u32(e.count);
    if (e.type == 3 && e.count == 1) {
      u16(static_cast<std::uint16_t>(e.value)), u16(0);
    } else {
      u32(e.value);
    }
  }
  u32(0);
  return out;
}

// 8 x 8 of green grass; `nan` pixels (index y * 8 + x) NaN in every band, `one_band` in its green band only.
std::string grass(const std::vector<int>& nan, const std::vector<int>& one_band, float value = 0.0f) {
  std::vector<float> rgb;
  for (int i = 0; i < 64; ++i) rgb.insert(rgb.end(), {0.15f, 0.45f, 0.1f});
  const float q = std::numeric_limits<float>::quiet_NaN();
  for (const int i : nan) rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = q;
  for (const int i : one_band) rgb[3 * i + 1] = q;
  if (value != 0.0f) rgb[0] = value;
  return float_tiff(8, 8, rgb);
}

std::string error_of(const std::string& path) {
  try {
    read_raster(path);
  } catch (const gf::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RasterNoData, NanPixelsAreNoDataAndNeverVegetation) {
  const auto dir = gf_test::temp_dir("no_data");
  const std::string path = (dir / "grass.tif").string();
  gf_test::write_bytes(path, grass({0, 1, 9}, {20}));
  const Raster r = read_raster(path);
  ASSERT_EQ(r.width, 8);
  ASSERT_EQ(r.no_data.size(), 64u);
  int missing = 0;
  for (const auto v : r.no_data) missing += v;
  EXPECT_EQ(missing, 4);  // a NaN in one band takes the whole pixel
  EXPECT_EQ(r.no_data[20], 1);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(r.at(4, 2, c), 0.0f);  // pixel 20's values zeroed
  EXPECT_NEAR(r.at(3, 3, 1), 0.45f, 1e-6);
  CoverageOptions o;
  o.threshold_mode = CoverageOptions::Threshold::fixed;
  o.threshold = 0.1;  // exg of the grass: 2 x 0.45 - 0.15 - 0.1 = 0.65
  o.open_radius = o.close_radius = 0;
  const CoverageResult c = coverage_map(r, o);
  EXPECT_DOUBLE_EQ(c.vegetation_fraction, 1.0);  // of the 60 pixels with data
  for (const int i : {0, 1, 9, 20}) EXPECT_EQ(c.mask[static_cast<std::size_t>(i)], 0) << i;
  EXPECT_EQ(c.mask[2], 255);
  // Readers that need data everywhere say so.
  try {
    refuse_no_data(r, "a reference mask");
    ADD_FAILURE() << "no refusal";
  } catch (const gf::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4 no-data (NaN) pixels; a reference mask"), std::string::npos) << e.what();
  }
  // Without NaN: no no-data pixels at all.
  gf_test::write_bytes(path, grass({}, {}));
  EXPECT_TRUE(read_raster(path).no_data.empty());
  EXPECT_NO_THROW(refuse_no_data(read_raster(path), "a reference mask"));
}

TEST(RasterNoData, AllNanAndInfinityAreRefused) {
  const auto dir = gf_test::temp_dir("no_data_bad");
  std::vector<int> all(64);
  for (int i = 0; i < 64; ++i) all[static_cast<std::size_t>(i)] = i;
  gf_test::write_bytes(dir / "empty.tif", grass(all, {}));
  EXPECT_NE(error_of((dir / "empty.tif").string()).find("holds no data"), std::string::npos);
  gf_test::write_bytes(dir / "inf.tif", grass({}, {}, std::numeric_limits<float>::infinity()));
  EXPECT_NE(error_of((dir / "inf.tif").string()).find("infinite pixel value"), std::string::npos);
}
