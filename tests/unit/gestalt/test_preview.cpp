#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "boxes.h"
#include "core/error.h"
#include "core/rng.h"
#include "gestalt/preview.h"
#include "mesh/descriptors.h"

namespace {

using gf::mesh::Element;
using gf::mesh::Model;
using gf::mesh::Vec3;

using gestalt_test::box;

// A one-sided quad in the plane y = y0, wound so that its normal points to +y.
Element quad_facing_north(double x, double y0, double z, double w, double h) {
  Element e;
  e.positions = {{x, y0, z}, {x, y0, z + h}, {x + w, y0, z + h}, {x + w, y0, z}};
  e.triangles = {0, 1, 2, 0, 2, 3};
  return e;
}

void add(Model& m, Element e) {
  e.id = static_cast<std::uint32_t>(m.elements.size());
  e.name = "e" + std::to_string(e.id);
  m.elements.push_back(std::move(e));
}

// A wall whose windows sit 1 cm behind its south face, wound inwards (as in
// LoD3 exports): the preview must look from the south, where the layer rule
// shows them, although their normals point north. (Without the layer rule
// no view sees them and the first azimuth, north-north-east, would win.)
TEST(GestaltPreview, ViewFindsWindowsBehindTheirWallPlaneWhateverTheirWinding) {
  Model m;
  add(m, box({0, 0, 0}, {12, 0.3, 8}));
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 4; ++c) add(m, quad_facing_north(1 + 2.8 * c, 0.01, 1.5 + 3.5 * r, 1.2, 1.6));
  gf::Rng rng(1);
  const auto d = gf::mesh::describe_all(m, rng);
  const std::vector<int> layers = gf::gestalt::element_layers(d);
  EXPECT_EQ(layers[0], 0);
  for (std::size_t e = 1; e < layers.size(); ++e) EXPECT_GE(layers[e], 2) << e;  // 1.9 m2 against 216 m2
  std::vector<std::int32_t> group_of(m.elements.size(), 0);
  group_of[0] = -1;
  const double az = gf::gestalt::preview_azimuth(m, group_of, layers, 35.0);
  EXPECT_LT(std::cos(az * M_PI / 180.0), -0.5) << "camera at azimuth " << az << ", not south of the wall";
  const std::string png = gf::gestalt::group_preview_png(m, d, group_of);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_THROW(gf::gestalt::preview_azimuth(m, std::vector<std::int32_t>(2, 0), layers, 35.0), gf::InputError);
}

TEST(GestaltPreview, LayersStepByFactorFourOfArea) {
  std::vector<gf::mesh::Descriptor> d(4);
  d[0].area = 64, d[1].area = 16, d[2].area = 3.9, d[3].area = 0;
  EXPECT_EQ(gf::gestalt::element_layers(d), (std::vector<int>{0, 1, 2, 31}));
}

}  // namespace
