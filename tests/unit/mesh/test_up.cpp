// SPDX-License-Identifier: GPL-3.0-or-later
// guess_up (mesh/up.h) on buildings made here, z up and turned to y up, and
// on the shared real models; read_model with UpChoice::automatic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "../test_util.h"
#include "core/error.h"
#include "mesh/read.h"
#include "mesh/up.h"

namespace fs = std::filesystem;
using namespace gf::mesh;

namespace {

using gf_test::shared_meshes;

fs::path write_text(const std::string& name, const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / (std::string("gf-up-") + info->test_suite_name() + "-" + info->name());
  fs::create_directories(d);
  std::ofstream(d / name, std::ios::binary) << text;
  return d / name;
}

// A model built z up, written in the file coordinates of a z-up or of a
// y-up file: (x, y, z) -> (x, z, -y), which the reader's turn undoes.
class Scene {
 public:
  explicit Scene(Up file_up) : up_(file_up) {}

  // A planar polygon, counter-clockwise seen from outside, fanned.
  void polygon(const std::string& name, const std::vector<Vec3>& ring) {
    Element& e = element(name);
    const auto first = static_cast<std::uint32_t>(e.positions.size());
    for (const Vec3& p : ring) e.positions.push_back(file(p));
    for (std::uint32_t i = 1; i + 1 < ring.size(); ++i)
      e.triangles.insert(e.triangles.end(), {first, first + i, first + i + 1});
  }
  // A box [lo, lo + size], outward quads.
  void box(const std::string& name, Vec3 lo, Vec3 size) {
    constexpr int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    Element& e = element(name);
    const auto first = static_cast<std::uint32_t>(e.positions.size());
    for (int k = 0; k < 8; ++k)
      e.positions.push_back(
          file({lo[0] + size[0] * (k & 1), lo[1] + size[1] * (k >> 1 & 1), lo[2] + size[2] * (k >> 2 & 1)}));
    for (const auto& q : quads)
      e.triangles.insert(e.triangles.end(),
                         {first + q[0], first + q[1], first + q[2], first + q[0], first + q[2], first + q[3]});
  }
  const Model& model() const { return model_; }

 private:
  Vec3 file(const Vec3& p) const { return up_ == Up::y ? Vec3{p[0], p[2], p[1] == 0.0 ? 0.0 : -p[1]} : p; }
  Element& element(const std::string& name) {
    model_.elements.emplace_back();
    model_.elements.back().name = name;
    model_.elements.back().id = static_cast<std::uint32_t>(model_.elements.size() - 1);
    return model_.elements.back();
  }
  Up up_;
  Model model_;
};

// Four walls W x D x H as surfaces around the origin corner, and the ground.
void walls_and_ground(Scene& s, double W, double D, double H) {
  s.polygon("ground", {{0, 0, 0}, {0, D, 0}, {W, D, 0}, {W, 0, 0}});
  s.polygon("wall_s", {{0, 0, 0}, {W, 0, 0}, {W, 0, H}, {0, 0, H}});
  s.polygon("wall_n", {{W, D, 0}, {0, D, 0}, {0, D, H}, {W, D, H}});
  s.polygon("wall_w", {{0, D, 0}, {0, 0, 0}, {0, 0, H}, {0, D, H}});
  s.polygon("wall_e", {{W, 0, 0}, {W, D, 0}, {W, D, H}, {W, 0, H}});
}

// A detached house, 20 x 12 m, eaves at 7 m, a gable roof (ridge along x at
// 11 m), and two rows of six windows in each long wall, as a CityGML LoD3
// building comes.
Model house(Up file_up) {
  Scene s(file_up);
  const double W = 20, D = 12, H = 7, R = 11;
  s.polygon("ground", {{0, 0, 0}, {0, D, 0}, {W, D, 0}, {W, 0, 0}});
  s.polygon("wall_s", {{0, 0, 0}, {W, 0, 0}, {W, 0, H}, {0, 0, H}});
  s.polygon("wall_n", {{W, D, 0}, {0, D, 0}, {0, D, H}, {W, D, H}});
  s.polygon("wall_w", {{0, D, 0}, {0, 0, 0}, {0, 0, H}, {0, D / 2, R}, {0, D, H}});
  s.polygon("wall_e", {{W, 0, 0}, {W, D, 0}, {W, D, H}, {W, D / 2, R}, {W, 0, H}});
  s.polygon("roof_s", {{0, 0, H}, {W, 0, H}, {W, D / 2, R}, {0, D / 2, R}});
  s.polygon("roof_n", {{W, D, H}, {0, D, H}, {0, D / 2, R}, {W, D / 2, R}});
  for (int side = 0; side < 2; ++side)
    for (int row = 0; row < 2; ++row)
      for (int col = 0; col < 6; ++col)
        s.box("window_" + std::to_string(side) + std::to_string(row) + std::to_string(col),
              {1.5 + 3.0 * col, side == 0 ? -0.1 : D, 1.0 + 3.0 * row}, {1.2, 0.1, 1.5});
  return s.model();
}

// The same without windows and with a flat roof: a box, decided by its
// floors (ground and roof outweigh the long facades).
Model flat_box_house(Up file_up) {
  Scene s(file_up);
  walls_and_ground(s, 20, 12, 7);
  s.polygon("roof", {{0, 0, 7}, {20, 0, 7}, {20, 12, 7}, {0, 12, 7}});
  return s.model();
}

// A 12 x 12 m tower, 48 m tall: 0.3 m walls the full height and a floor slab
// every 3.5 m (an IFC export's storeys).
Model slab_tower(Up file_up) {
  Scene s(file_up);
  const double W = 12, H = 48, t = 0.3;
  s.box("wall_s", {0, 0, 0}, {W, t, H});
  s.box("wall_n", {0, W - t, 0}, {W, t, H});
  s.box("wall_w", {0, t, 0}, {t, W - 2 * t, H});
  s.box("wall_e", {W - t, t, 0}, {t, W - 2 * t, H});
  for (int k = 0; k * 3.5 < H; ++k) s.box("slab_" + std::to_string(k), {t, t, k * 3.5}, {W - 2 * t, W - 2 * t, 0.25});
  return s.model();
}

// A pyramid roof over a W x W square at height H, its apex at T.
void pyramid_roof(Scene& s, double W, double H, double T) {
  const Vec3 apex{W / 2, W / 2, T};
  s.polygon("roof_s", {{0, 0, H}, {W, 0, H}, apex});
  s.polygon("roof_e", {{W, 0, H}, {W, W, H}, apex});
  s.polygon("roof_n", {{W, W, H}, {0, W, H}, apex});
  s.polygon("roof_w", {{0, W, H}, {0, 0, H}, apex});
}

// The same tower as a city model gives it: ground, walls, a pyramid roof
// up to 60 m and thirteen storeys of windows on two faces.
Model city_tower(Up file_up) {
  Scene s(file_up);
  const double W = 12, H = 48, T = 60;
  walls_and_ground(s, W, W, H);
  pyramid_roof(s, W, H, T);
  for (int row = 0; row < 13; ++row)
    for (int col = 0; col < 4; ++col) {
      s.box("window_s" + std::to_string(row) + "_" + std::to_string(col), {1.0 + 3 * col, -0.1, 1.0 + 3.5 * row},
            {1.2, 0.1, 1.6});
      s.box("window_n" + std::to_string(row) + "_" + std::to_string(col), {1.0 + 3 * col, W, 1.0 + 3.5 * row},
            {1.2, 0.1, 1.6});
    }
  return s.model();
}

// The tower's bare shaft with its pyramid roof: the roof and the ground
// outline alone hold it up against its long facades and its extent.
Model pyramid_tower(Up file_up) {
  Scene s(file_up);
  const double W = 12, H = 48, T = 60;
  walls_and_ground(s, W, W, H);
  pyramid_roof(s, W, H, T);
  return s.model();
}

// A lone 12 x 10 m wall with a 4 x 5 grid of windows standing proud of it
// (the CLI tests' facade): a plate that could stand or lie; its upright
// windows say it stands.
Model facade(Up file_up) {
  Scene s(file_up);
  s.box("wall", {0, 0, 0}, {12, 0.3, 10});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c)
      s.box("window_" + std::to_string(r) + "_" + std::to_string(c), {1.0 + 2.2 * c, -0.05, 1.0 + 2.3 * r},
            {1.0, 0.1, 1.2});
  return s.model();
}

// OBJ text of a scene (one g per element).
std::string obj_of(const Model& m) {
  std::ostringstream out;
  out.precision(17);
  std::size_t base = 1;
  for (const Element& e : m.elements) {
    out << "g " << e.name << "\n";
    for (const Vec3& p : e.positions) out << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3)
      out << "f " << base + e.triangles[t] << " " << base + e.triangles[t + 1] << " " << base + e.triangles[t + 2]
          << "\n";
    base += e.positions.size();
  }
  return out.str();
}

void expect_both_ways(Model (*make)(Up), const char* what) {
  SCOPED_TRACE(what);
  const UpGuess z = guess_up(make(Up::z)), y = guess_up(make(Up::y));
  EXPECT_EQ(z.up, Up::z) << describe_up_guess(z);
  EXPECT_EQ(y.up, Up::y) << describe_up_guess(y);
  std::printf("%-14s z-up file: %s\n%-14s y-up file: %s\n", what, describe_up_guess(z).c_str(), "",
              describe_up_guess(y).c_str());
}

}  // namespace

TEST(GuessUp, HouseBothWays) { expect_both_ways(house, "house"); }
TEST(GuessUp, FlatBoxHouseBothWays) { expect_both_ways(flat_box_house, "flat box"); }
TEST(GuessUp, FacadeBothWays) { expect_both_ways(facade, "facade"); }

// Taller than wide: the extent says lying, the storeys, roof, ground and
// windows say standing, and they win.
TEST(GuessUp, TowersBothWays) {
  expect_both_ways(slab_tower, "slab tower");
  expect_both_ways(city_tower, "city tower");
  expect_both_ways(pyramid_tower, "pyramid tower");
  const UpGuess g = guess_up(slab_tower(Up::z));
  EXPECT_NEAR(g.z.height, 48, 1e-9);
  EXPECT_NEAR(g.z.width, 12, 1e-9);
}

TEST(GuessUp, CuesOfTheHouse) {
  const UpGuess g = guess_up(house(Up::z));
  // Under z the walls stand and the roof faces up; under y the roof's
  // slopes cancel and the gable walls tilt nowhere (they face x).
  EXPECT_GT(g.z.roofs, 0.05);
  EXPECT_NEAR(g.y.roofs, 0.0, 1e-9);
  EXPECT_GT(g.z.plates, 0.5);   // the windows stand
  EXPECT_LT(g.y.plates, -0.5);  // and would lie
  EXPECT_EQ(g.up, Up::z);
}

TEST(GuessUp, EmptyAndBrokenInputsGiveZWithoutThrowing) {
  EXPECT_EQ(guess_up(Model{}).up, Up::z);
  EXPECT_EQ(guess_up(Model{}).score, 0.0);
  Model m = house(Up::y);
  const UpGuess clean = guess_up(m);
  // A face with a NaN corner and one with an index out of range are skipped.
  Element bad;
  bad.positions = {{0, 0, 0}, {1, 0, 0}, {NAN, 1, 0}};
  bad.triangles = {0, 1, 2, 0, 1, 7};
  m.elements.push_back(bad);
  const UpGuess g = guess_up(m);
  EXPECT_EQ(g.up, Up::y);
  EXPECT_DOUBLE_EQ(g.y.floors, clean.y.floors);
  EXPECT_DOUBLE_EQ(g.score, clean.score);
}

TEST(GuessUp, TurnIsTheReadersTurn) {
  const std::string obj = "g a\nv 1 2 3\nv 2 2 3\nv 1 5 0\nf 1 2 3\n";
  const Model y = read_model(write_text("y.obj", obj).string(), ElementMode::automatic, Up::y);
  Model z = read_model(write_text("z.obj", obj).string(), ElementMode::automatic, Up::z);
  turn_y_up(z);
  EXPECT_EQ(z.up, Up::y);
  ASSERT_EQ(z.elements[0].positions.size(), y.elements[0].positions.size());
  for (std::size_t i = 0; i < y.elements[0].positions.size(); ++i) {
    EXPECT_EQ(z.elements[0].positions[i], y.elements[0].positions[i]);
    EXPECT_FALSE(std::signbit(z.elements[0].positions[i][1]) && z.elements[0].positions[i][1] == 0.0);  // no -0
  }
}

// automatic reads the same model as the axis it chose, given: bit for bit,
// with components split after the turn.
TEST(ReadModelUpAuto, SameModelAsTheChosenAxisGiven) {
  for (const Up file_up : {Up::y, Up::z}) {
    const fs::path p = write_text(file_up == Up::y ? "house-y.obj" : "house-z.obj", obj_of(house(file_up)));
    for (const ElementMode mode : {ElementMode::automatic, ElementMode::components}) {
      std::optional<UpGuess> guess;
      const Model a = read_model(p.string(), mode, UpChoice::automatic, default_weld_tolerance, &guess);
      const Model b = read_model(p.string(), mode, file_up);
      ASSERT_TRUE(guess.has_value());
      EXPECT_EQ(guess->up, file_up);
      EXPECT_EQ(a.up, file_up);
      ASSERT_EQ(a.elements.size(), b.elements.size());
      for (std::size_t i = 0; i < a.elements.size(); ++i) {
        EXPECT_EQ(a.elements[i].name, b.elements[i].name);
        EXPECT_EQ(a.elements[i].positions, b.elements[i].positions);
        EXPECT_EQ(a.elements[i].triangles, b.elements[i].triangles);
      }
      EXPECT_EQ(a.dropped_degenerate, b.dropped_degenerate);
      // A given axis guesses nothing and clears what the caller held.
      read_model(p.string(), mode, UpChoice::z, default_weld_tolerance, &guess);
      EXPECT_FALSE(guess.has_value());
    }
  }
}

TEST(ReadModelUpAuto, ParseUpChoice) {
  EXPECT_EQ(parse_up_choice("auto"), UpChoice::automatic);
  EXPECT_EQ(parse_up_choice("y"), UpChoice::y);
  EXPECT_EQ(parse_up_choice("z"), UpChoice::z);
  EXPECT_THROW(parse_up_choice("x"), gf::UsageError);
  EXPECT_THROW(parse_up("auto"), gf::UsageError);  // a groups file holds the axis used, never auto
  EXPECT_STREQ(up_name(Up::y), "y");
  EXPECT_STREQ(up_name(Up::z), "z");
}

// The real models: IFC (web-ifc) and AC3D exports are y up, CityGML and
// CityJSON z up (../shared/data/meshes/SOURCES.md).
TEST(GuessUpRealData, DuplexIngolstadtAndSteelFrame) {
  const fs::path dir = shared_meshes();
  if (!fs::exists(dir / "ifc-duplex/duplex.obj")) GTEST_SKIP() << "shared data not found at " << dir;
  const std::vector<std::pair<std::string, Up>> cases = {
      {"ifc-duplex/duplex.obj", Up::y}, {"ingolstadt-lod3/4018115.obj", Up::z}, {"ifc-steel-frame/example.obj", Up::y}};
  for (const auto& [rel, expected] : cases) {
    if (!fs::exists(dir / rel)) GTEST_SKIP() << (dir / rel) << " missing";
    std::optional<UpGuess> guess;
    const Model m =
        read_model((dir / rel).string(), ElementMode::automatic, UpChoice::automatic, default_weld_tolerance, &guess);
    ASSERT_TRUE(guess.has_value()) << rel;
    EXPECT_EQ(guess->up, expected) << rel << ": " << describe_up_guess(*guess);
    EXPECT_EQ(m.up, expected) << rel;
    std::printf("%-30s %s\n", rel.c_str(), describe_up_guess(*guess).c_str());
  }
  // The duplex stands 8.2 m tall once turned (its y extent).
  const Model d = read_model((dir / "ifc-duplex/duplex.obj").string(), ElementMode::automatic, UpChoice::automatic);
  double lo = INFINITY, hi = -INFINITY;
  for (const Element& e : d.elements)
    for (const Vec3& p : e.positions) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]);
  EXPECT_NEAR(hi - lo, 8.2, 0.1);
}

TEST(GuessUpRealData, EverySharedObj) {
  const fs::path dir = shared_meshes();
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data not found at " << dir;
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".obj") continue;
    const Up expected = gf_test::shared_obj_is_z_up(entry.path()) ? Up::z : Up::y;
    const UpGuess g = guess_up(read_model(entry.path().string(), ElementMode::automatic, Up::z));
    EXPECT_EQ(g.up, expected) << entry.path() << ": " << describe_up_guess(g);
    std::printf("%-32s %s\n", entry.path().filename().string().c_str(), describe_up_guess(g).c_str());
    ++files;
  }
  EXPECT_GT(files, 10u);
}
