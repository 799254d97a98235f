#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <tbb/global_control.h>

#include "boxes.h"
#include "core/error.h"
#include "core/progress.h"
#include "gestalt/visibility.h"

namespace {

using gf::gestalt::VisibilityOptions;
using gf::mesh::Element;
using gf::mesh::Model;
using gf::mesh::Vec3;

using gestalt_test::box;

Element cube(Vec3 centre, double side) {
  return box({centre[0] - side / 2, centre[1] - side / 2, centre[2] - side / 2}, {side, side, side});
}

void add(Model& m, Element e) {
  e.id = static_cast<std::uint32_t>(m.elements.size());
  e.name = "e" + std::to_string(e.id);
  m.elements.push_back(std::move(e));
}

VisibilityOptions small_options() {
  VisibilityOptions o;
  o.views = 32;
  o.resolution = 64;
  o.rays_per_element = 256;
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A 2.5 m cube inside a closed 4 m box.
Model nested_boxes() {
  Model m;
  add(m, cube({0, 0, 0}, 2.5));
  add(m, cube({0, 0, 0}, 4.0));
  return m;
}

TEST(VisibilityElement, NestedBoxes) {
  const Model m = nested_boxes();
  gf::Progress progress;
  const auto a = gf::gestalt::element_visibility(m, {-1, -1}, small_options(), progress);
  std::printf("A(inner) = %.3f  A(outer) = %.3f\n", a[0], a[1]);
  EXPECT_LT(a[0], 0.05);  // the box takes every ray
  EXPECT_GT(a[1], 0.4);   // outward rays leave; inward ones may meet the cube
  EXPECT_LT(a[1], 1.0);
  // Grouped, the box no longer blocks the cube (nor the cube the box).
  const auto g = gf::gestalt::element_visibility(m, {0, 0}, small_options(), progress);
  std::printf("grouped: A(inner) = %.3f  A(outer) = %.3f\n", g[0], g[1]);
  EXPECT_GT(g[0], 0.99);
  EXPECT_GT(g[1], 0.99);
  // A group that holds neither changes nothing.
  const auto h = gf::gestalt::element_visibility(m, {3, 4}, small_options(), progress);
  EXPECT_EQ(h, a);
}

TEST(VisibilityElement, LoneElementAndEmpty) {
  Model m;
  add(m, cube({0, 0, 0}, 1.0));
  gf::Progress progress;
  EXPECT_EQ(gf::gestalt::element_visibility(m, {-1}, small_options(), progress), std::vector<double>{1.0});
  EXPECT_EQ(gf::gestalt::group_dominance(m, {{0}}, small_options(), progress), std::vector<double>{1.0});
  // An element without triangles neither blocks nor is blocked.
  add(m, Element{});
  EXPECT_EQ(gf::gestalt::element_visibility(m, {-1, -1}, small_options(), progress), (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(gf::gestalt::group_dominance(m, {{1}, {}}, small_options(), progress), (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(gf::gestalt::element_visibility(Model{}, {}, small_options(), progress).empty());
  EXPECT_THROW(gf::gestalt::element_visibility(m, {-1}, small_options(), progress), gf::InputError);
  EXPECT_THROW(gf::gestalt::group_dominance(m, {{0, 7}}, small_options(), progress), gf::InputError);
}

TEST(VisibilityElement, NeighbourHalvesTheSphere) {
  // A unit cube on a wide slab: roughly the lower half of its sphere is taken.
  Model m;
  add(m, cube({0, 0, 0.5}, 1.0));
  add(m, box({-50, -50, -1}, {100, 100, 1}));
  gf::Progress progress;
  const auto a = gf::gestalt::element_visibility(m, {-1, -1}, small_options(), progress);
  std::printf("cube on slab: A = %.3f\n", a[0]);
  EXPECT_GT(a[0], 0.4);
  EXPECT_LT(a[0], 0.7);
}

TEST(VisibilityDirections, PoissonDiskOnTheSphere) {
  VisibilityOptions o;
  o.views = 64;
  const auto d = gf::gestalt::view_directions(o);
  ASSERT_EQ(d.size(), 64u);
  double closest = 10, mean_z = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_NEAR(d[i][0] * d[i][0] + d[i][1] * d[i][1] + d[i][2] * d[i][2], 1.0, 1e-12);
    mean_z += d[i][2] / 64;
    for (std::size_t j = 0; j < i; ++j)
      closest = std::min(closest, std::acos(d[i][0] * d[j][0] + d[i][1] * d[j][1] + d[i][2] * d[j][2]));
  }
  std::printf("64 views: closest pair %.3f rad (target %.3f), mean z %.3f\n", closest, std::sqrt(4 * M_PI / 64) / 1.5,
              mean_z);
  EXPECT_GT(closest, 0.8 * std::sqrt(4 * M_PI / 64) / 1.5);
  EXPECT_LT(std::abs(mean_z), 0.15);
  EXPECT_EQ(gf::gestalt::view_directions(o), d);
  o.seed = 2;
  EXPECT_NE(gf::gestalt::view_directions(o), d);
  o.has_camera = true;
  o.camera_direction[0] = 0;
  o.camera_direction[1] = 3;
  o.camera_direction[2] = 0;
  EXPECT_EQ(gf::gestalt::view_directions(o), (std::vector<Vec3>{{0, 1, 0}}));
}

TEST(VisibilityDominance, FrontGroupBeatsHiddenGroup) {
  // A big wall at y = 0; group F: three cubes in front of it (y > 0); group H:
  // three cubes inside a closed box behind it.
  Model m;
  add(m, box({-5, -0.1, -5}, {10, 0.2, 10}));                         // 0 wall
  for (double x : {-2.0, 0.0, 2.0}) add(m, cube({x, 1.0, 0}, 0.6));   // 1-3 front
  for (double x : {-2.0, 0.0, 2.0}) add(m, cube({x, -2.0, 0}, 0.6));  // 4-6 hidden
  add(m, box({-3, -3, -1}, {6, 2, 2}));                               // 7 the box around them
  gf::Progress progress;
  const auto t0 = std::chrono::steady_clock::now();
  const auto tau = gf::gestalt::group_dominance(m, {{1, 2, 3}, {4, 5, 6}}, small_options(), progress);
  std::printf("tau-bar(front) = %.3f  tau-bar(hidden) = %.3f  (%.3f s)\n", tau[0], tau[1], seconds_since(t0));
  EXPECT_GT(tau[0], tau[1] + 0.3);
  EXPECT_LT(tau[1], 0.01);
}

TEST(VisibilityDominance, Figure37GridInOpenBox) {
  // Thesis Fig. 3.7 in miniature: 3 x 3 x 3 small cubes, planes on five sides,
  // open at +y. The layer next to the opening dominates the one inside.
  Model m;
  for (double x : {-1.0, 0.0, 1.0})
    for (double y : {-1.0, 0.0, 1.0})
      for (double z : {-1.0, 0.0, 1.0}) add(m, cube({x, y, z}, 0.5));
  add(m, box({-2.1, -2, -2}, {0.1, 4, 4}));           // -x
  add(m, box({2, -2, -2}, {0.1, 4, 4}));              // +x
  add(m, box({-2, -2, -2.1}, {4, 4, 0.1}));           // -z
  add(m, box({-2, -2, 2}, {4, 4, 0.1}));              // +z
  add(m, box({-2, -2.1, -2}, {4, 0.1, 4}));           // -y (back)
  std::vector<std::vector<std::uint32_t>> layers(3);  // by y: back, interior, front
  for (std::uint32_t i = 0; i < 27; ++i) layers[i / 3 % 3].push_back(i);
  gf::Progress progress;
  const auto t0 = std::chrono::steady_clock::now();
  const auto tau = gf::gestalt::group_dominance(m, {layers[2], layers[1], layers[0]}, small_options(), progress);
  std::printf("tau-bar front %.3f  interior %.3f  back %.3f  (%.3f s)\n", tau[0], tau[1], tau[2], seconds_since(t0));
  EXPECT_GT(tau[0], tau[1] + 0.05);
  EXPECT_GT(tau[1], tau[2]);
  // Element visibility says the same per cube.
  std::vector<std::int32_t> alone(m.elements.size(), -1);
  const auto a = gf::gestalt::element_visibility(m, alone, small_options(), progress);
  const std::size_t front = 9 + 3 * 2 + 1, interior = 9 + 3 + 1, back = 9 + 1;  // 9 x + 3 y + z
  std::printf("A(front centre) %.3f  A(interior centre) %.3f  A(back centre) %.3f\n", a[front], a[interior], a[back]);
  EXPECT_GT(a[front], a[interior]);
  EXPECT_GE(a[interior], a[back]);
}

TEST(VisibilityDominance, SelfOcclusionAlongARow) {
  // Four unit cubes in a row along x, 2 m apart; alone in the scene sigma = 1,
  // so tau = rho.
  Model m;
  for (double x : {0.0, 2.0, 4.0, 6.0}) add(m, cube({x, 0, 0}, 1.0));
  VisibilityOptions o = small_options();
  o.resolution = 128;
  o.has_camera = true;
  o.camera_direction[0] = 1;
  o.camera_direction[1] = 0;
  o.camera_direction[2] = 0;
  gf::Progress progress;
  const auto along = gf::gestalt::group_dominance(m, {{0, 1, 2, 3}}, o, progress);
  o.camera_direction[0] = 0;
  o.camera_direction[1] = 1;
  o.camera_direction[2] = 0;
  const auto side = gf::gestalt::group_dominance(m, {{0, 1, 2, 3}}, o, progress);
  o.camera_direction[0] = 1;
  o.camera_direction[1] = 0.3;
  const auto oblique = gf::gestalt::group_dominance(m, {{0, 1, 2, 3}}, o, progress);
  std::printf("rho along the row %.3f  oblique %.3f  from the side %.3f\n", along[0], oblique[0], side[0]);
  EXPECT_NEAR(along[0], 0.25, 0.03);
  EXPECT_GT(side[0], 0.99);
  EXPECT_GT(oblique[0], along[0]);
  EXPECT_LT(oblique[0], side[0]);
}

TEST(VisibilityDeterminism, SameSeedSameResultsAnyThreadCount) {
  const Model m = nested_boxes();
  const std::vector<std::vector<std::uint32_t>> groups{{0}, {1}, {0, 1}};
  gf::Progress progress;
  std::vector<double> a1, t1;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a1 = gf::gestalt::element_visibility(m, {-1, -1}, small_options(), progress);
    t1 = gf::gestalt::group_dominance(m, groups, small_options(), progress);
  }
  const auto a2 = gf::gestalt::element_visibility(m, {-1, -1}, small_options(), progress);
  const auto t2 = gf::gestalt::group_dominance(m, groups, small_options(), progress);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(t1, t2);
  std::printf("tau-bar inner %.3f outer %.3f both %.3f\n", t2[0], t2[1], t2[2]);
  EXPECT_LT(t2[0], 0.01);  // the closed box hides the cube from every view
  EXPECT_GT(t2[1], 0.99);
  VisibilityOptions other = small_options();
  other.seed = 7;
  const auto a3 = gf::gestalt::element_visibility(m, {-1, -1}, other, progress);
  EXPECT_NE(a3[1], a2[1]);
  EXPECT_NEAR(a3[1], a2[1], 0.1);
}

}  // namespace

// Coplanar layers and facing: a window 3 cm behind the front face of its
// wall is seen (the wall does not hide a smaller part within the layer
// depth), from the front; a window on the back face is seen from behind.
TEST(Visibility, WindowsJustBehindTheirWallAreSeenAndFaceTheirSide) {
  Model m;
  add(m, box({0, 0, 0}, {10, 0.3, 6}));        // the wall, front face at y = 0
  add(m, box({2, 0.03, 2}, {1.2, 0.1, 1.5}));  // in the wall, its face 3 cm behind the wall's
  add(m, box({6, 0.3, 2}, {1.2, 0.1, 1.5}));   // on the back face
  VisibilityOptions o;
  o.rays_per_element = 512;
  gf::Progress quiet;
  std::vector<Vec3> facing;
  const auto a = gf::gestalt::element_visibility(m, {-1, -1, -1}, o, quiet, &facing);
  ASSERT_EQ(facing.size(), 3u);
  EXPECT_GT(a[1], 0.15) << "the wall must not hide the window set into it (its front face sees a half-space)";
  EXPECT_LT(facing[1][1], -0.35) << "seen from the front (-y)";
  EXPECT_GT(facing[2][1], 0.35) << "seen from behind (+y)";
  EXPECT_LT(std::abs(facing[0][1]), 0.2) << "the wall is seen from both sides";
  // Without the layer rule (a depth of a micrometre) the wall hides it.
  o.layer_depth = 1e-6;
  EXPECT_LT(gf::gestalt::element_visibility(m, {-1, -1, -1}, o, quiet)[1], 0.05);
  // Dominance from the front: the set-in window is what the pixels show.
  o.layer_depth = 0;
  o.has_camera = true;
  o.camera_direction[0] = 0, o.camera_direction[1] = 1, o.camera_direction[2] = 0;
  EXPECT_GT(gf::gestalt::group_dominance(m, {{1}}, o, quiet)[0], 0.95);
  o.layer_depth = 1e-6;
  EXPECT_LT(gf::gestalt::group_dominance(m, {{1}}, o, quiet)[0], 0.05);
}

// Facing is where a person can stand. A flight of two steps on the ground:
// the lower slab, its top mostly under the upper one, is seen from the front
// and from above; through itself and its underside it would face down,
// which is what the facing said before the eye rule (eye_height 0).
TEST(Visibility, AStepOnTheGroundIsSeenFromTheFrontNotFromBelow) {
  Model m;
  add(m, box({0, -0.7, 0}, {8, 4.7, 0.17}));       // the lower step, 0.35 m in front of the upper one
  add(m, box({0, -0.35, 0.17}, {8, 4.35, 0.17}));  // the upper step
  add(m, box({0, 3.6, 0.34}, {8, 0.4, 4}));        // the wall behind them
  VisibilityOptions o;
  o.rays_per_element = 1024;
  gf::Progress quiet;
  std::vector<Vec3> facing;
  gf::gestalt::element_visibility(m, {-1, -1, -1}, o, quiet, &facing);
  EXPECT_GT(facing[0][2], 0.2) << "seen from above its front strip";
  std::printf("lower step facing %.2f %.2f %.2f\n", facing[0][0], facing[0][1], facing[0][2]);
  EXPECT_LT(facing[0][1], -0.03) << "and from the front more than from behind";
  o.eye_height = 0;
  gf::gestalt::element_visibility(m, {-1, -1, -1}, o, quiet, &facing);
  EXPECT_LT(facing[0][2], -0.2) << "with every open ray counted, the step faces the ground under it";
}

// A part glimpsed through a handful of rays shows no side: its few open
// rays point one way by chance (Rayleigh's test), so its facing is zero,
// while the same part with the view opened faces its side.
TEST(Visibility, AFacingFromAFewRaysIsNoSide) {
  Model m;
  add(m, box({0, 0, 2}, {10, 0.3, 6}));            // a wall
  add(m, box({4, -0.2, 4}, {1, 0.2, 1}));          // a plaque on its front face
  add(m, box({3.7, -0.5, 3.7}, {1.6, 0.3, 1.6}));  // a screen just in front, a slit round the plaque's edge
  VisibilityOptions o;
  o.rays_per_element = 64;
  o.layer_depth = 1e-6;
  gf::Progress quiet;
  std::vector<Vec3> facing;
  const auto a = gf::gestalt::element_visibility(m, {-1, -1, -1}, o, quiet, &facing);
  ASSERT_GT(a[1], 0.0) << "the plaque is glimpsed through the slit";
  ASSERT_LT(a[1], 0.12);
  EXPECT_EQ(facing[1][0], 0.0);
  EXPECT_EQ(facing[1][1], 0.0);
  EXPECT_EQ(facing[1][2], 0.0);
  m.elements.pop_back();
  gf::gestalt::element_visibility(m, {-1, -1}, o, quiet, &facing);
  EXPECT_LT(facing[1][1], -0.35) << "in the open it faces the front";
}
