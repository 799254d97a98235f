#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "coverage/lot_features.h"
#include "coverage/lot_raster.h"
#include "coverage/param_model.h"
#include "coverage/synthetic.h"
#include "coverage/train.h"

namespace {

using namespace gf::coverage;
using gf::geo::Vec2;
namespace fs = std::filesystem;

gf::ppm::Lot rectangle_lot(double w, double h) {
  gf::ppm::Lot lot;
  lot.id = "rect";
  lot.shape = {gf::geo::Polygon{{{0, 0}, {w, 0}, {w, h}, {0, h}}, {}}};
  lot.box = gf::geo::bounds(lot.shape);
  lot.area = gf::geo::area(lot.shape);
  lot.centre = gf::geo::centroid(lot.shape);
  return lot;
}

// Small lots keep the tiny training within the unit-test budget.
SyntheticOptions small_lots() {
  SyntheticOptions o;
  o.min_side = 20.0;
  o.max_side = 50.0;
  return o;
}

fs::path temp_path(const std::string& name) { return fs::temp_directory_path() / ("gf-param-model-" + name); }

TEST(LotFeatures, RasterAndDisksOfKnownPoints) {
  const gf::ppm::Lot lot = rectangle_lot(40, 30);
  std::vector<Vec2> points;  // an 8 x 6 square lattice of 5 m
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 8; ++i) points.push_back({2.5 + 5 * i, 2.5 + 5 * j});
  const LotRaster r = render_points(lot, points, 1.5, 0.5);
  std::size_t inside = 0, covered = 0;
  for (std::size_t k = 0; k < r.inside.size(); ++k) inside += r.inside[k], covered += r.covered[k];
  EXPECT_EQ(inside, 80u * 60u);
  EXPECT_NEAR(static_cast<double>(covered) * 0.25, 48 * 3.14159 * 1.5 * 1.5, 50.0);  // pixel centres on a 0.5 m grid
  const std::vector<double> f = lot_features(lot, r);
  ASSERT_EQ(f.size(), lot_feature_count);
  EXPECT_NEAR(f[3], covered / static_cast<double>(inside), 1e-12);  // covered_fraction
  EXPECT_EQ(std::lround(std::pow(10.0, f[14]) - 1.0), 48);          // every disk found
  EXPECT_NEAR(f[16], 1.5, 0.5);                                     // their radius
  EXPECT_NEAR(f[23], 5.0, 0.3);                                     // nearest neighbours 5 m apart
  EXPECT_GT(f[27], 0.6);                                            // a square lattice: 4-fold order
  EXPECT_GT(f[27], f[28]);
  EXPECT_THROW(render_points(lot, points, 0.0, 0.5), gf::InputError);
  EXPECT_THROW(lot_grid(lot, -1.0), gf::InputError);
}

TEST(LotFeatures, PointsAndPlantsRenderAlike) {
  const gf::ppm::Lot lot = rectangle_lot(30, 25);
  std::vector<gf::ppm::Plant> plants(3);
  plants[0].position = {5, 5}, plants[1].position = {15, 12}, plants[2].position = {29, 20};
  std::vector<Vec2> points;
  for (auto& p : plants) p.radius = 2.5, points.push_back(p.position);
  const LotRaster a = render_plants(lot, plants, 0.5, false), b = render_points(lot, points, 2.5, 0.5);
  EXPECT_EQ(a.covered, b.covered);
  const LotRaster c = stencil(
      lot,
      [&](Vec2 p) {
        for (const Vec2& q : points)
          if (gf::geo::distance_squared(p, q) < 2.5 * 2.5) return true;
        return false;
      },
      0.5);
  EXPECT_EQ(a.covered, c.covered);
}

TEST(Synthetic, PairDependsOnlyOnSeedAndIndex) {
  gf::Progress quiet;
  const std::vector<SyntheticPair> batch = synthetic_pairs(5, 10, 4, small_lots(), quiet);
  for (std::size_t k = 0; k < batch.size(); ++k) {
    const SyntheticPair one = synthetic_pair(5, 10 + k, small_lots());
    EXPECT_EQ(one.features, batch[k].features);
    EXPECT_EQ(one.target, batch[k].target);
    EXPECT_EQ(one.strategy, batch[k].strategy);
  }
  EXPECT_NE(synthetic_pair(6, 10, small_lots()).features, batch[0].features);
}

class ParamModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gf::Progress quiet;
    train_ = new std::vector<SyntheticPair>(synthetic_pairs(11, 0, 600, small_lots(), quiet));
    test_ = new std::vector<SyntheticPair>(synthetic_pairs(12, 0, 200, small_lots(), quiet));
  }
  static void TearDownTestSuite() {
    delete train_;
    delete test_;
  }
  static ParamModel trained(std::uint64_t seed) {
    std::vector<std::vector<double>> f;
    std::vector<std::array<double, 6>> t;
    std::vector<gf::ppm::Strategy> s;
    for (const SyntheticPair& p : *train_) f.push_back(p.features), t.push_back(p.target), s.push_back(p.strategy);
    ParamModelOptions o;
    o.classifier_trees = 40;
    o.regressor_trees = 20;
    o.min_samples = 5;
    ParamModel m;
    m.train(f, t, s, seed, o);
    return m;
  }
  static std::vector<std::vector<double>> test_features() {
    std::vector<std::vector<double>> f;
    for (const SyntheticPair& p : *test_) f.push_back(p.features);
    return f;
  }
  static void expect_same(const std::vector<ParamPrediction>& a, const std::vector<ParamPrediction>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].strategy, b[i].strategy);
      EXPECT_EQ(a[i].probability, b[i].probability);
      EXPECT_EQ(a[i].value, b[i].value);
    }
  }
  static std::vector<SyntheticPair>* train_;
  static std::vector<SyntheticPair>* test_;
};
std::vector<SyntheticPair>* ParamModelTest::train_ = nullptr;
std::vector<SyntheticPair>* ParamModelTest::test_ = nullptr;

TEST_F(ParamModelTest, TrainingIsReproducibleAndBeatsChance) {
  const ParamModel a = trained(3), b = trained(3);
  expect_same(a.predict(test_features()), b.predict(test_features()));
  const TrainReport report = evaluate_param_model(a, *test_);
  EXPECT_GT(report.accuracy, 0.6);  // chance is 1/6
  EXPECT_GT(report.r2[0], 0.5);     // mu
  std::size_t total = 0;
  for (const auto& row : report.confusion)
    for (std::size_t c : row) total += c;
  EXPECT_EQ(total, test_->size());
}

TEST_F(ParamModelTest, SaveLoadRoundTrip) {
  const ParamModel a = trained(4);
  const fs::path path = temp_path("roundtrip.yml.gz");
  a.save(path.string());
  const ParamModel b = ParamModel::load(path.string());
  expect_same(a.predict(test_features()), b.predict(test_features()));
  fs::remove(path);
}

TEST_F(ParamModelTest, BadFilesThrowInputError) {
  EXPECT_THROW(ParamModel::load(temp_path("missing.yml").string()), gf::InputError);
  const fs::path garbage = temp_path("garbage.yml");
  std::ofstream(garbage) << "%YAML:1.0\n---\nformat: [1, 2\n  oops: {";
  EXPECT_THROW(ParamModel::load(garbage.string()), gf::InputError);
  const fs::path other = temp_path("other.yml");
  std::ofstream(other) << "%YAML:1.0\n---\nformat: \"something else\"\nversion: 1\n";
  EXPECT_THROW(ParamModel::load(other.string()), gf::InputError);
  // A real model cut in half.
  const fs::path full = temp_path("full.yml"), cut = temp_path("cut.yml");
  trained(5).save(full.string());
  const std::uintmax_t size = fs::file_size(full);
  fs::copy_file(full, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, size / 2);
  EXPECT_THROW(ParamModel::load(cut.string()), gf::InputError);
  EXPECT_THROW(ParamModel().predict(test_features()), gf::InputError);
  for (const fs::path& p : {garbage, other, full, cut}) fs::remove(p);
}

}  // namespace
