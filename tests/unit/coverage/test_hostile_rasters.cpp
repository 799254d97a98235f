// Hostile rasters, georeferences and training lists (issue 12): every
// problem is an InputError naming the file and what is wrong, never an
// image of zeros, a NaN transform or a wait on a FIFO.
#include <gtest/gtest.h>

#include "../test_util.h"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "core/error.h"
#include "coverage/pixel_classifier.h"
#include "coverage/point_stats.h"
#include "coverage/raster.h"

namespace {

namespace fs = std::filesystem;
using namespace gf::coverage;
using gf_test::temp_dir;
using gf_test::write_bytes;

const std::string kSamples = std::string(GF_TEST_DATA) + "/hostile/forestry/";

// The message of the InputError `f` throws ("" when it throws none).
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const gf::InputError& e) {
    return e.where() + ": " + e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(HostileRaster, DecoderErrorsAreErrorsNotZeros) {
  for (const char* name : {"strip-beyond-end.tif", "unknown-compression.tif", "naip-cut.tif"}) {
    const std::string e = input_error([&] { read_raster(kSamples + name); });
    EXPECT_TRUE(has(e, name)) << e;
    EXPECT_TRUE(has(e, "cannot decode the image")) << name << ": " << e;
  }
}

TEST(HostileRaster, DeclaredSizeIsCheckedBeforeDecoding) {
  std::string e = input_error([&] { read_raster(kSamples + "declared-huge.png"); });
  EXPECT_TRUE(has(e, "200000 x 200000")) << e;
  EXPECT_TRUE(has(e, "--max-pixels")) << e;
  e = input_error([&] { read_raster(kSamples + "train-image.png", 255); });
  EXPECT_TRUE(has(e, "more than the limit of 255")) << e;
  EXPECT_EQ(read_raster(kSamples + "train-image.png", 256).width, 16);
}

TEST(HostileRaster, GeoTiffTagsMustGiveAUsableTransform) {
  const std::pair<const char*, const char*> cases[] = {
      {"scale-nan.tif", "ModelPixelScale"},          {"scale-zero.tif", "pixel size is zero"},
      {"transform-zero.tif", "ModelTransformation"}, {"transform-inf.tif", "not a finite number"},
      {"tiepoint-huge.tif", "beyond any map"},       {"map-scale-nan.tif", "not a finite number"}};
  for (const auto& [name, part] : cases) {
    const std::string file = kSamples + name;  // a lambda may not capture a structured binding before C++20
    const std::string e = input_error([&] { read_raster(file); });
    EXPECT_TRUE(has(e, name)) << e;
    EXPECT_TRUE(has(e, part)) << name << ": " << e;
  }
}

TEST(HostileRaster, WorldFilesAreChecked) {
  EXPECT_TRUE(has(input_error([&] { read_raster(kSamples + "huge-pixel.png"); }), "huge-pixel.pgw: world file"));
  EXPECT_TRUE(has(input_error([&] { read_raster(kSamples + "zero-pixel.png"); }), "pixel size is zero"));
  EXPECT_TRUE(has(input_error([&] { read_raster(kSamples + "world-nan.png"); }), "six finite numbers"));
  EXPECT_TRUE(has(input_error([] { parse_world_file("1e308\n0\n0\n-1e308\n0\n0\n", "w.pgw"); }), "beyond any map"));
  EXPECT_TRUE(has(input_error([] { parse_world_file("1e-12\n0\n0\n-1e-12\n0\n0\n", "w.pgw"); }), "degenerate"));
  EXPECT_TRUE(has(input_error([] { parse_world_file("1 0 0 -1 inf 0", "w.pgw"); }), "six finite numbers"));
  const GeoReference ok = parse_world_file("0.5\n0\n0\n-0.5\n600000.25\n4400000.25\n", "w.pgw");
  EXPECT_TRUE(ok.valid);
  EXPECT_EQ(georeference_problem(ok, 1000, 1000), "");
  // A good transform that carries a huge image off the map.
  EXPECT_TRUE(has(georeference_problem(ok, 1 << 30, 1), "beyond any map"));
}

TEST(HostileRaster, ExtentMustBeFiniteAndOnAMap) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  EXPECT_TRUE(has(input_error([&] { georeference_from_extent(0, 0, 1e300, 1e300, 16, 16); }), "beyond any map"));
  EXPECT_TRUE(has(input_error([&] { georeference_from_extent(0, 0, inf, 1, 16, 16); }), "--extent"));
  EXPECT_TRUE(has(input_error([&] { georeference_from_extent(0, 0, nan, 1, 16, 16); }), "--extent"));
  EXPECT_TRUE(has(input_error([&] { georeference_from_extent(0, 0, 1e-20, 1e-20, 16, 16); }), "degenerate"));
  EXPECT_EQ(georeference_problem(georeference_from_extent(0, 0, 8, 8, 16, 16), 16, 16), "");
}

TEST(HostileRaster, FifosAndDevicesAreRefusedBeforeOpening) {
  const fs::path dir = temp_dir("hostile_fifo");
  const fs::path pipe = dir / "pipe.png";
  fs::remove(pipe);
  ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
  EXPECT_TRUE(has(input_error([&] { read_raster(pipe.string()); }), "not a regular file"));
  EXPECT_TRUE(has(input_error([&] { read_raster("/dev/zero"); }), "not a regular file"));
  // A FIFO where the world file would be, beside a good image.
  fs::copy_file(kSamples + "train-image.png", dir / "img.png", fs::copy_options::overwrite_existing);
  fs::remove(dir / "img.pgw");
  ASSERT_EQ(mkfifo((dir / "img.pgw").c_str(), 0600), 0);
  EXPECT_TRUE(has(input_error([&] { read_raster((dir / "img.png").string()); }), "img.pgw: cannot read"));
  EXPECT_TRUE(has(input_error([&] { read_training_list(pipe.string()); }), "not a regular file"));
  fs::remove_all(dir);
}

TEST(HostileTrainingList, WeightsColoursAndSizeAreChecked) {
  EXPECT_TRUE(has(input_error([] { read_training_list(kSamples + "train-weight-inf.txt"); }),
                  "train-weight-inf.txt:1: 'inf' is not a weight in (0, 100]"));
  EXPECT_TRUE(has(input_error([] { read_training_list(kSamples + "train-colour-range.txt"); }),
                  "R, G and B must be in [0, 255]"));
  // 40 lines of two rasters count as 40 * 2 * 65536 pixels.
  EXPECT_EQ(read_training_list(kSamples + "train-many.txt").size(), 40u);
  const std::string e = input_error([] { read_training_list(kSamples + "train-many.txt", 40 * 2 * 65536 - 1); });
  EXPECT_TRUE(has(e, "40 images and masks")) << e;
  EXPECT_TRUE(has(e, "--max-pixels")) << e;
  // A list of 100,000 lines is refused before any raster is read.
  const fs::path dir = temp_dir("hostile_list");
  std::string list;
  for (int i = 0; i < 100000; ++i) list += kSamples + "train-image.png " + kSamples + "train-mask.png\n";
  write_bytes(dir / "list.txt", list);
  EXPECT_TRUE(has(input_error([&] { read_training_list((dir / "list.txt").string()); }), "100000 images and masks"));
  fs::remove_all(dir);
}

}  // namespace

namespace {

TEST(HostilePointStats, HugeRmaxOverManyPointsIsRefusedBeforeAnyWork) {
  std::vector<gf::geo::Vec2> points;
  for (int i = 0; i < 200000; ++i) points.push_back({(i % 500) * 2.0 + 0.5, (i / 500) * 2.0 + 0.5});
  const gf::geo::MultiPolygon window = {gf::geo::Polygon{{{0, 0}, {1000, 0}, {1000, 800}, {0, 800}}, {}}};
  gf::coverage::PointStatsOptions options;
  options.r_max = 1e5;
  const auto start = std::chrono::steady_clock::now();
  const std::string e = input_error([&] { gf::coverage::point_stats(points, window, options); });
  EXPECT_TRUE(has(e, "point pairs")) << e;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

}  // namespace
