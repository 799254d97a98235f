// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of io/camera: parse_camera's documents and errors, the image convention, project / pixel_ray.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <utility>

#include "core/error.h"
#include "io/camera.h"

namespace {

using namespace gf::io;
using nlohmann::json;

double dot(const CameraVec3& a, const CameraVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The message of the InputError that parse_camera throws on `text`, or "" when it does not throw.
std::string parse_error(const std::string& text) {
  try {
    parse_camera(json::parse(text), "cam.json");
  } catch (const gf::InputError& e) {
    EXPECT_EQ(e.where(), "cam.json");
    return e.what();
  }
  return "";
}

TEST(Camera, ParsesPerspectiveAndOrthographicDocuments) {
  const Camera p = parse_camera(json::parse(R"({"position": [1, 2, 3], "target": [4, 5, 6], "fov": 60,
                                               "size": [640, 480]})"),
                                "p.json");
  EXPECT_EQ(p.position, (CameraVec3{1, 2, 3}));
  EXPECT_EQ(p.target, (CameraVec3{4, 5, 6}));
  EXPECT_EQ(p.up, (CameraVec3{0, 0, 1}));
  EXPECT_DOUBLE_EQ(p.fov_deg, 60);
  EXPECT_EQ(p.ortho_height, 0);
  EXPECT_EQ(p.width, 640);
  EXPECT_EQ(p.height, 480);

  const Camera o = parse_camera(json::parse(R"({"position": [0, 0, 10], "target": [0, 0, 0], "up": [0, 1, 0],
                                               "ortho_height": 20})"),
                                "o.json");
  EXPECT_EQ(o.up, (CameraVec3{0, 1, 0}));
  EXPECT_DOUBLE_EQ(o.ortho_height, 20);
  EXPECT_EQ(o.width, 1024);
  EXPECT_EQ(o.height, 768);

  const Camera d = parse_camera(json::parse(R"({"position": [0, -5, 0], "target": [0, 0, 0]})"), "d.json");
  EXPECT_DOUBLE_EQ(d.fov_deg, 40);
  EXPECT_EQ(d.ortho_height, 0);
}

TEST(Camera, RejectsBadDocuments) {
  EXPECT_NE(parse_error(R"([1, 2, 3])").find("object"), std::string::npos);
  EXPECT_NE(parse_error(R"({"target": [0, 0, 0]})").find("'position' is missing"), std::string::npos);
  EXPECT_NE(parse_error(R"({"position": [0, -1, 0]})").find("'target' is missing"), std::string::npos);
  EXPECT_NE(parse_error(R"({"position": [0, -1], "target": [0, 0, 0]})").find("'position'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"position": [0, -1, "a"], "target": [0, 0, 0]})").find("'position'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"position": [0, -1, 0], "target": [0, 0, null]})").find("'target'"), std::string::npos);
  EXPECT_NE(parse_error(R"({"position": [1, 1, 1], "target": [1, 1, 1]})").find("distinct"), std::string::npos);
  EXPECT_NE(parse_error(R"({"position": [0, 0, 5], "target": [0, 0, 0]})").find("parallel"), std::string::npos);
  EXPECT_NE(parse_error(R"({"position": [0, -1, 0], "target": [0, 0, 0], "up": [0, 0, 0]})").find("'up'"),
            std::string::npos);
  EXPECT_NE(
      parse_error(R"({"position": [0, -1, 0], "target": [0, 0, 0], "fov": 30, "ortho_height": 5})").find("not both"),
      std::string::npos);
  for (const char* fov : {"0", "180", "-10", "\"wide\""})
    EXPECT_NE(
        parse_error(std::string(R"({"position": [0, -1, 0], "target": [0, 0, 0], "fov": )") + fov + "}").find("'fov'"),
        std::string::npos)
        << fov;
  for (const char* h : {"0", "-2", "[1]"})
    EXPECT_NE(parse_error(std::string(R"({"position": [0, -1, 0], "target": [0, 0, 0], "ortho_height": )") + h + "}")
                  .find("'ortho_height'"),
              std::string::npos)
        << h;
  for (const char* size : {"[0, 10]", "[10, 0]", "[16385, 10]", "[10, 16385]", "[10.5, 10]", "[10]", "\"big\""})
    EXPECT_NE(parse_error(std::string(R"({"position": [0, -1, 0], "target": [0, 0, 0], "size": )") + size + "}")
                  .find("'size'"),
              std::string::npos)
        << size;
  EXPECT_EQ(parse_error(R"({"position": [0, -1, 0], "target": [0, 0, 0], "size": [16384, 1]})"), "");
}

TEST(Camera, FrameIsOrthonormalAndImageKeepsXRightAndZUp) {
  Camera c;  // at (0, -10, 0) looking at the origin, z up
  const CameraVec3 f = c.forward(), r = c.right(), d = c.down();
  EXPECT_NEAR(f[1], 1, 1e-12);
  EXPECT_NEAR(r[0], 1, 1e-12);
  EXPECT_NEAR(d[2], -1, 1e-12);
  EXPECT_NEAR(dot(f, r), 0, 1e-12);
  EXPECT_NEAR(dot(f, d), 0, 1e-12);
  EXPECT_NEAR(dot(r, d), 0, 1e-12);

  for (const double ortho : {0.0, 8.0}) {
    c.ortho_height = ortho;
    double x0, y0, z0, x, y, depth;
    ASSERT_TRUE(project(c, {0, 0, 0}, x0, y0, z0));
    EXPECT_NEAR(x0, c.width / 2.0, 1e-9);  // the target is at the image centre
    EXPECT_NEAR(y0, c.height / 2.0, 1e-9);
    EXPECT_NEAR(z0, 10, 1e-12);
    ASSERT_TRUE(project(c, {1, 0, 0}, x, y, depth));
    EXPECT_GT(x, x0 + 1);  // +x to the right
    EXPECT_NEAR(y, y0, 1e-9);
    ASSERT_TRUE(project(c, {0, 0, 1}, x, y, depth));
    EXPECT_LT(y, y0 - 1);  // +z up
    EXPECT_NEAR(x, x0, 1e-9);
  }
}

TEST(Camera, ScaleFollowsFovAndOrthoHeight) {
  Camera c;
  c.fov_deg = 90;  // tan(45 deg) = 1: at depth 10, 10 m fills half the image height
  double x, y, depth;
  ASSERT_TRUE(project(c, {0, 0, 10}, x, y, depth));
  EXPECT_NEAR(y, 0, 1e-9);
  c.ortho_height = 20;  // 20 m over 768 pixels
  ASSERT_TRUE(project(c, {5, 0, 0}, x, y, depth));
  EXPECT_NEAR(x, 512 + 5 * 768 / 20.0, 1e-9);
}

TEST(Camera, PixelRayProjectsBackToItsPixel) {
  Camera c;
  c.position = {3, -12, 4};
  c.target = {-1, 2, 0.5};
  c.width = 640;
  c.height = 360;
  for (const double ortho : {0.0, 15.0}) {
    c.ortho_height = ortho;
    const std::array<std::pair<double, double>, 4> pixels{{{0.5, 0.5}, {320.0, 180.0}, {639.5, 12.25}, {100.0, 359.0}}};
    for (const auto& [px, py] : pixels) {
      CameraVec3 o, dir;
      pixel_ray(c, px, py, o, dir);
      EXPECT_NEAR(dot(dir, dir), 1, 1e-12);
      for (const double t : {1.0, 7.5, 40.0}) {
        const CameraVec3 p{o[0] + t * dir[0], o[1] + t * dir[1], o[2] + t * dir[2]};
        double x, y, depth;
        ASSERT_TRUE(project(c, p, x, y, depth));
        EXPECT_NEAR(x, px, 1e-7) << "ortho " << ortho << " t " << t;
        EXPECT_NEAR(y, py, 1e-7) << "ortho " << ortho << " t " << t;
        EXPECT_GT(depth, 0);
      }
    }
  }
}

TEST(Camera, PointBehindPerspectiveCameraIsNotProjected) {
  Camera c;
  double x, y, depth;
  EXPECT_FALSE(project(c, {0, -20, 0}, x, y, depth));
  EXPECT_LT(depth, 0);
  EXPECT_FALSE(project(c, {3, -10, 2}, x, y, depth));  // in the camera's own plane
  c.ortho_height = 10;  // an orthographic camera sees along parallel rays: the image position still exists
  EXPECT_TRUE(project(c, {0, -20, 0}, x, y, depth));
  EXPECT_NEAR(x, c.width / 2.0, 1e-9);
}

}  // namespace
