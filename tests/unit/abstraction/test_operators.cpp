// The abstraction operators against known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "../gestalt/boxes.h"
#include "abstraction/abstract.h"
#include "abstraction/embrace.h"
#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "abstraction/openings.h"
#include "abstraction/outside.h"
#include "abstraction/relief.h"
#include "abstraction/summarize.h"
#include "core/error.h"
#include "mesh/vec3.h"

namespace {

namespace ab = gf::abstraction;
using gf::mesh::Element;
using gf::mesh::Model;
using gf::mesh::Vec3;

Model model_of(std::vector<Element> elements) {
  Model m;
  for (std::uint32_t i = 0; i < elements.size(); ++i) {
    elements[i].id = i;
    elements[i].name = "e" + std::to_string(i);
    m.elements.push_back(std::move(elements[i]));
  }
  return m;
}

// A row of n unit boxes, centres `spacing` apart along x.
ab::Lattice row_lattice(int n, double spacing) {
  ab::Lattice l;
  for (int i = 0; i < n; ++i) l.order.push_back(static_cast<std::uint32_t>(i)), l.cells.push_back({0, i});
  l.step_u = {spacing, 0, 0};
  l.rows = 1, l.columns = n;
  return l;
}

std::pair<double, double> extent_x(const std::vector<ab::Exemplar>& ex) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& e : ex)
    for (const auto& p : e.element.positions) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
  return {lo, hi};
}

TEST(AbstractionSummary, RowOf24AtSixKeepsTheExtent) {
  std::vector<Element> boxes;
  for (int i = 0; i < 24; ++i) boxes.push_back(gestalt_test::box({2.0 * i, 0, 0}, {1, 1, 1}));
  const Model m = model_of(boxes);
  const ab::SummaryResult r = ab::summarize(m, row_lattice(24, 2.0), ab::SummaryDirection::columns, 6);
  ASSERT_EQ(r.exemplars.size(), 6u);
  EXPECT_NEAR(r.extent, 47.0, 1e-9);
  EXPECT_NEAR(r.new_spacing, 47.0 / 5.5, 1e-9);  // 8.545...
  EXPECT_NEAR(r.new_spacing, 8.545, 5e-4);
  const auto [lo, hi] = extent_x(r.exemplars);
  EXPECT_NEAR(lo, 0.0, 1e-6);
  EXPECT_NEAR(hi, 47.0, 1e-6);
  for (std::size_t j = 1; j < r.exemplars.size(); ++j) {
    const double a = ab::surface_centroid(r.exemplars[j - 1].element)[0],
                 b = ab::surface_centroid(r.exemplars[j].element)[0];
    EXPECT_NEAR(b - a, 8.545454545, 1e-6) << j;
  }
  // Scaled along x only: 1 m -> s'/s = 4.27 m long, 1 m wide and high.
  for (const auto& e : r.exemplars) {
    double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
    for (const auto& p : e.element.positions)
      xl = std::min(xl, p[0]), xh = std::max(xh, p[0]), yl = std::min(yl, p[1]), yh = std::max(yh, p[1]);
    EXPECT_NEAR(xh - xl, 47.0 / 5.5 / 2.0, 1e-6);
    EXPECT_NEAR(yh - yl, 1.0, 1e-9);
  }
  EXPECT_NEAR(r.max_axis_angle_deg, 0.0, 1e-6);
}

TEST(AbstractionSummary, GridColumnsKeepRowsAndAlign) {
  // 4 rows x 5 columns of windows (1.2 x 0.05 x 1.5 m) on a facade in the x-z plane.
  std::vector<Element> w;
  ab::Lattice l;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c) {
      l.order.push_back(static_cast<std::uint32_t>(w.size()));
      l.cells.push_back({r, c});
      w.push_back(gestalt_test::box({3.0 * c, 0, 3.2 * r}, {1.2, 0.05, 1.5}));
    }
  l.step_u = {3.0, 0, 0}, l.step_v = {0, 0, 3.2};
  l.rows = 4, l.columns = 5;
  const Model m = model_of(w);
  const ab::SummaryResult r = ab::summarize(m, l, ab::SummaryDirection::columns, 3);
  ASSERT_EQ(r.exemplars.size(), 12u);
  std::map<int, int> per_row;
  std::map<long, int> columns;  // exemplar x centre (mm) -> count
  for (const auto& e : r.exemplars) {
    ++per_row[e.line];
    ++columns[std::lround(ab::surface_centroid(e.element)[0] * 1000)];
  }
  EXPECT_EQ(per_row.size(), 4u);
  for (const auto& [row, n] : per_row) EXPECT_EQ(n, 3) << row;
  EXPECT_EQ(columns.size(), 3u);  // the exemplars of every row stand in three columns
  const auto [lo, hi] = extent_x(r.exemplars);
  EXPECT_NEAR(lo, 0.0, 1e-6);
  EXPECT_NEAR(hi, 13.2, 1e-6);
  // Rows along v keep the columns instead.
  const ab::SummaryResult rr = ab::summarize(m, l, ab::SummaryDirection::rows, 2);
  EXPECT_EQ(rr.exemplars.size(), 10u);
  EXPECT_THROW(ab::summarize(m, l, ab::SummaryDirection::columns, 5), gf::InputError);  // k must be below n
}

TEST(AbstractionSummary, CountFollowsOcclusion) {
  EXPECT_EQ(ab::summary_count(10, 0.5, 0.0), 5);  // hidden: a = 0.5
  EXPECT_EQ(ab::summary_count(10, 0.5, 1.0), 8);  // fully seen: a = 0.25 -> 7.5 -> 8
  EXPECT_EQ(ab::summary_count(10, 1.0, 0.0), 2);  // never fewer than two
  EXPECT_GT(ab::summary_count(40, 0.5, 0.9), ab::summary_count(40, 0.5, 0.1));
}

TEST(AbstractionEmbrace, BoxesAreClosedAndHoldTheMembers) {
  const Model m = model_of({gestalt_test::box({0, 0, 0}, {1, 1, 1}), gestalt_test::box({2, 0.5, 0}, {1, 1, 2})});
  const ab::Members g = ab::gather_members(m, {0, 1});
  for (const ab::EmbraceShape s :
       {ab::EmbraceShape::box, ab::EmbraceShape::aabb, ab::EmbraceShape::obb, ab::EmbraceShape::hull}) {
    const ab::Embraced e = ab::embrace(m, g, s, ab::away_from({1.5, 0.75, -5}));
    const ab::MeshCheck c = ab::check_mesh(e.mesh);
    EXPECT_TRUE(c.closed && c.outward && !c.self_intersecting) << ab::embrace_shape_name(s);
    for (const Vec3& p : g.soup.positions) {  // every member vertex inside or on the shape
      for (std::size_t t = 0; t + 2 < e.mesh.triangles.size(); t += 3) {
        const Vec3 &a = e.mesh.positions[e.mesh.triangles[t]], &b = e.mesh.positions[e.mesh.triangles[t + 1]],
                   &cc = e.mesh.positions[e.mesh.triangles[t + 2]];
        const Vec3 n = gf::mesh::cross(gf::mesh::sub(b, a), gf::mesh::sub(cc, a));
        EXPECT_LE(gf::mesh::dot(n, gf::mesh::sub(p, a)) / gf::mesh::norm(n), 1e-6) << ab::embrace_shape_name(s);
      }
    }
  }
  EXPECT_NEAR(ab::check_mesh(ab::embrace(m, g, ab::EmbraceShape::aabb, ab::away_from({0, 0, 0})).mesh).volume,
              3 * 1.5 * 2, 1e-9);
}

TEST(AbstractionEmbrace, UprightBoxFollowsTheMainHorizontalDirection) {
  // Points of a 4 x 1 x 2 box turned 30 degrees about z.
  const double a = M_PI / 6;
  std::vector<Vec3> pts;
  for (int k = 0; k < 8; ++k) {
    const double x = 4.0 * (k & 1), y = 1.0 * (k >> 1 & 1), z = 2.0 * (k >> 2 & 1);
    pts.push_back({std::cos(a) * x - std::sin(a) * y + 10, std::sin(a) * x + std::cos(a) * y + 5, z});
  }
  const ab::OrientedBox b = ab::upright_box(pts);
  EXPECT_NEAR(std::abs(b.axes[0][0] * std::cos(a) + b.axes[0][1] * std::sin(a)), 1.0, 1e-9);
  EXPECT_NEAR(b.half[0], 2.0, 1e-9);
  EXPECT_NEAR(b.half[1], 0.5, 1e-9);
  EXPECT_NEAR(b.half[2], 1.0, 1e-9);
  EXPECT_NEAR(ab::check_mesh(ab::box_mesh(b)).volume, 8.0, 1e-9);
}

TEST(AbstractionEmbrace, FlatGroupsGetFlatShapesFacingOut) {
  // Three window quads in the plane y = 0 of a building whose centre is at y = 5.
  std::vector<Element> w;
  for (int i = 0; i < 3; ++i) {
    Element e;
    e.positions = {{2.0 * i, 0, 1}, {2.0 * i + 1, 0, 1}, {2.0 * i + 1, 0, 2.5}, {2.0 * i, 0, 2.5}};
    e.triangles = {0, 1, 2, 0, 2, 3};
    w.push_back(e);
  }
  const Model m = model_of(w);
  const ab::Members g = ab::gather_members(m, {0, 1, 2});
  ASSERT_TRUE(ab::is_flat(g));
  for (const ab::EmbraceShape s : {ab::EmbraceShape::box, ab::EmbraceShape::hull, ab::EmbraceShape::obb}) {
    const ab::Embraced e = ab::embrace(m, g, s, ab::away_from({2.5, 5, 1.5}));
    EXPECT_TRUE(e.flat);
    EXPECT_EQ(e.mesh.triangle_count(), 2u) << ab::embrace_shape_name(s);  // the 5 x 1.5 m rectangle
    EXPECT_NEAR(ab::surface_area(e.mesh), 5 * 1.5, 1e-9);
    for (std::size_t t = 0; t + 2 < e.mesh.triangles.size(); t += 3) {
      const Vec3 &a = e.mesh.positions[e.mesh.triangles[t]], &b = e.mesh.positions[e.mesh.triangles[t + 1]],
                 &c = e.mesh.positions[e.mesh.triangles[t + 2]];
      EXPECT_LT(gf::mesh::cross(gf::mesh::sub(b, a), gf::mesh::sub(c, a))[1], 0) << "faces -y, away from the centre";
    }
  }
}

TEST(AbstractionEmbrace, AutomaticShapeByDominanceAndFill) {
  const Model m = model_of({gestalt_test::box({0, 0, 0}, {1, 1, 1}), gestalt_test::box({1.2, 0, 0}, {1, 1, 1})});
  const ab::Members g = ab::gather_members(m, {0, 1});
  EXPECT_EQ(ab::choose_embrace_shape(m, g, 0.1).shape, ab::EmbraceShape::box);
  EXPECT_NEAR(ab::hull_fill(m, g), 2.0 / 2.2, 1e-9);
  EXPECT_EQ(ab::choose_embrace_shape(m, g, 0.8).shape, ab::EmbraceShape::hull);
  // Two cubes at the ends of a long gap fill little of their hull: wrap.
  const Model far = model_of({gestalt_test::box({0, 0, 0}, {1, 1, 1}), gestalt_test::box({5, 5, 0}, {1, 1, 1})});
  EXPECT_EQ(ab::choose_embrace_shape(far, ab::gather_members(far, {0, 1}), 0.8).shape, ab::EmbraceShape::wrap);
  // The wrap's alpha is the gap on the spanning tree (vertex to vertex: (4, 4, 0) -> sqrt 32).
  EXPECT_NEAR(ab::wrap_alpha(far, ab::gather_members(far, {0, 1})), std::sqrt(32.0), 1e-9);
}

TEST(AbstractionRelief, OffsetsStayWithinDepthAndTheResultIsClosed) {
  // 3 x 3 balusters on the plane y = 0, some standing out in front (-y), one set back.
  std::vector<Element> parts;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const double out = (r * 3 + c) % 4 == 0 ? 0.08 : ((r * 3 + c) % 4 == 1 ? -0.05 : 0.0);
      parts.push_back(gestalt_test::box({1.0 * c, -0.02 - out, 1.0 * r}, {0.2, 0.04, 0.6}));
    }
  const Model m = model_of(parts);
  std::vector<std::uint32_t> ids(9);
  for (std::uint32_t i = 0; i < 9; ++i) ids[i] = i;
  const ab::Members g = ab::gather_members(m, ids);
  const ab::Relief rel = ab::base_shape(m, g, ab::away_from({1, 10, 1}));  // model centre behind: front is -y
  EXPECT_NEAR(rel.thickness, 0.02 * rel.diameter, 1e-12);
  EXPECT_NEAR(rel.depth, rel.thickness / 2, 1e-12);
  // Along the plate's normal (the members' plane, facing away from the centre),
  // every vertex lies within [-t, d] of the mean plane.
  const Vec3 n = ab::outward_normal(g, ab::away_from({1, 10, 1}));
  EXPECT_LT(n[1], -0.9);
  for (const Vec3& p : rel.mesh.positions) {
    const double h = gf::mesh::dot(gf::mesh::sub(p, g.pca.mean), n);
    EXPECT_LE(h, rel.depth + 1e-9);
    EXPECT_GE(h, -rel.thickness - 1e-9);
  }
  EXPECT_GT(rel.raised, 0u);
  const ab::MeshCheck c = ab::check_mesh(rel.mesh);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.outward);
  EXPECT_GT(c.volume, 0);
  // A group off its plane is refused.
  const Model cube = model_of({gestalt_test::box({0, 0, 0}, {1, 1, 1}), gestalt_test::box({0, 0, 3}, {1, 1, 1}),
                               gestalt_test::box({3, 3, 0}, {1, 1, 1})});
  EXPECT_THROW(ab::base_shape(cube, ab::gather_members(cube, {0, 1, 2}), ab::away_from({0, 0, 0})), gf::InputError);
}

// Without a plate (a common-region group: the wall is the plate) every
// member is its own prism, raised in front of the members' plane: a window
// set back into its wall still shows, a flat one is its outline face only.
TEST(AbstractionRelief, WithoutAPlateEachMemberIsItsOwnRaisedPrism) {
  // Two deep frames, one set back by 6 cm, and a flat quad, on the plane y = 0; the model lies at +y.
  Element flat;
  flat.positions = {{4, 0, 0}, {5, 0, 0}, {5, 0, 1.5}, {4, 0, 1.5}};
  flat.triangles = {0, 1, 2, 0, 2, 3};
  const Model m =
      model_of({gestalt_test::box({0, 0, 0}, {1, 0.2, 1.5}), gestalt_test::box({2, 0.06, 0}, {1, 0.2, 1.5}), flat});
  const ab::Members g = ab::gather_members(m, {0, 1, 2});
  const ab::FrontOf front = ab::away_from({2.5, 10, 0.75});
  ab::ReliefOptions o;
  o.plate = false;
  o.normal = ab::mean_outward_normal(g, front);
  EXPECT_NEAR(o.normal[1], -1.0, 1e-9);  // out of the wall, whatever the winding
  const ab::Relief r = ab::base_shape(m, g, front, o);
  EXPECT_EQ(r.raised, 3u);
  EXPECT_EQ(r.engraved, 0u);
  // Two closed boxes (12 triangles each) and the quad's two triangles.
  EXPECT_EQ(r.mesh.triangle_count(), 26u);
  EXPECT_LE(r.mesh.triangle_count(), g.triangles);  // boxes stay boxes: never more
  // Every vertex within [0, d] in front of the members' mean plane, and each
  // member's front face at least d / 4 out.
  std::map<int, double> front_of;  // by x column of the member
  for (const Vec3& p : r.mesh.positions) {
    const double h = -(p[1] - g.pca.mean[1]);
    EXPECT_GE(h, -1e-9);
    EXPECT_LE(h, r.depth + 1e-9);
    const int col = static_cast<int>(std::floor(p[0] / 2.0));
    front_of[col] = std::max(front_of[col], h);
  }
  ASSERT_EQ(front_of.size(), 3u);
  for (const auto& [col, h] : front_of) EXPECT_GE(h, r.depth / 4 - 1e-9) << col;
  // The two prisms are closed and outward: check them on their own.
  ab::TriangleMesh prisms{r.mesh.positions, {r.mesh.triangles.begin(), r.mesh.triangles.begin() + 72}};
  const ab::MeshCheck c = ab::check_mesh(prisms);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.outward);
}

// A 6 x 4 m wall in the plane y = 0 with a 1 x 1.5 m window hole, and the
// window quad 5 cm behind it in the hole.
Model wall_with_window() {
  Element wall;
  const std::vector<ab::Vec2> outer{{0, 0}, {6, 0}, {6, 4}, {0, 4}}, hole{{2, 1}, {3, 1}, {3, 2.5}, {2, 2.5}};
  for (const auto& p : outer) wall.positions.push_back({p[0], 0, p[1]});
  for (const auto& p : hole) wall.positions.push_back({p[0], 0, p[1]});
  wall.triangles = ab::triangulate_polygon(outer, {hole});
  // triangulate_polygon winds counter-clockwise in (x, z): normal -y, the outside.
  Element win;
  win.positions = {{2, 0.05, 1}, {3, 0.05, 1}, {3, 0.05, 2.5}, {2, 0.05, 2.5}};
  win.triangles = {0, 2, 1, 0, 3, 2};
  Element win2 = win;
  for (auto& p : win2.positions) p[2] += 10;  // a second window, on no wall
  // A back wall so the model's centre lies behind the facade (+y).
  Element back;
  back.positions = {{0, 8, 0}, {6, 8, 0}, {6, 8, 4}, {0, 8, 4}};
  back.triangles = {0, 1, 2, 0, 2, 3};
  return model_of({wall, win, win2, back});
}

std::size_t boundary_edges(const Element& e) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = e.triangles[t + k], b = e.triangles[t + (k + 1) % 3];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t n = 0;
  for (const auto& [edge, c] : count) n += c == 1;
  return n;
}

TEST(AbstractionOpenings, RemovingAWindowClosesItsHole) {
  const Model m = wall_with_window();
  ASSERT_EQ(boundary_edges(m.elements[0]), 8u);  // outline and hole
  ab::OpeningIndex index(m, ab::sky_side(m));
  ASSERT_EQ(index.holes().size(), 1u);
  EXPECT_EQ(index.holes_of(m.elements[1], {1, 2}).size(), 1u);
  EXPECT_TRUE(index.holes_of(m.elements[2], {1, 2}).empty());  // 10 m above: no hole

  ab::Group g;
  g.id = 0;
  g.type = "similarity";
  g.elements = {1, 2};
  ab::AbstractOptions o;
  o.requests = {{0, ab::Operator::hull, 0, ab::SummaryDirection::automatic, 0}};
  const ab::AbstractResult r = ab::abstract_model(m, {g}, o);
  ASSERT_EQ(r.operations.size(), 1u);
  EXPECT_EQ(r.operations[0].holes_filled, 1u);
  EXPECT_EQ(r.operations[0].hosts, std::vector<std::uint32_t>{0});
  ASSERT_EQ(r.model.elements.size(), 3u);  // wall, hull, back
  const Element& wall = r.model.elements[0];
  EXPECT_EQ(r.made_by[0], -2);
  EXPECT_EQ(boundary_edges(wall), 4u);  // only the outline is left
  EXPECT_NEAR(ab::surface_area({wall.positions, wall.triangles}), 24.0, 1e-9);
  // The fill is wound as the wall: the wall's edges all pair up in opposite directions.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t + 2 < wall.triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) ++directed[{wall.triangles[t + k], wall.triangles[t + (k + 1) % 3]}];
  for (const auto& [edge, c] : directed) EXPECT_EQ(c, 1);
  // The window's replacement now stands in front of the closed wall (y < 0).
  const Element& hull = r.model.elements[1];
  EXPECT_EQ(hull.name, "group-0.hull");
  EXPECT_EQ(r.made_by[1], 0);
  double front = INFINITY;
  for (const Vec3& p : hull.positions) front = std::min(front, p[1]);
  EXPECT_LT(front, 0.0);
  EXPECT_EQ(r.extras[1]["operation"], "hull");
  EXPECT_EQ(r.extras[1]["sources"].size(), 2u);
  EXPECT_TRUE(r.extras[0].is_null());
}

// A box that would bury a part refuses it while the part is seen (the
// group is left as it is), and takes the part in once nobody sees it.
TEST(AbstractionAutomatic, AShapeTakesInTheHiddenPartsItBuriesButNotSeenOnes) {
  // Two 1 m cubes 1 m apart, and a small part between them, inside their box.
  const Model m = model_of({gestalt_test::box({0, 0, 0}, {1, 1, 1}), gestalt_test::box({2, 0, 0}, {1, 1, 1}),
                            gestalt_test::box({1.4, 0.4, 0.4}, {0.2, 0.2, 0.2})});
  ab::Group g;
  g.id = 0, g.type = "similarity", g.elements = {0, 1}, g.dominance = 0.1;  // little seen: a box will do
  ab::AbstractOptions o;
  const ab::AbstractResult seen = ab::abstract_model(m, {g}, o);
  ASSERT_EQ(seen.operations.size(), 1u);
  EXPECT_EQ(seen.operations[0].op, "none") << seen.operations[0].reason;
  EXPECT_NE(seen.operations[0].reason.find("bury"), std::string::npos) << seen.operations[0].reason;
  EXPECT_EQ(seen.model.elements.size(), 3u);
  o.hidden = {false, false, true};
  const ab::AbstractResult hidden = ab::abstract_model(m, {g}, o);
  ASSERT_EQ(hidden.operations.size(), 1u);
  EXPECT_EQ(hidden.operations[0].op, "box") << hidden.operations[0].reason;
  EXPECT_EQ(hidden.operations[0].sources, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(hidden.operations[0].parameters["absorbed"], 1);
  EXPECT_EQ(hidden.model.elements.size(), 1u);
  // A part outside the region (frozen) is never taken in.
  o.frozen = {false, false, true};
  EXPECT_EQ(ab::abstract_model(m, {g}, o).operations[0].op, "none");
  // A later group loses a member taken in; with one left it stays as it is.
  o.frozen.clear();
  const Model four =
      model_of({m.elements[0], m.elements[1], m.elements[2], gestalt_test::box({10, 0, 0}, {0.2, 0.2, 0.2})});
  ab::Group later;
  later.id = 1, later.type = "similarity", later.elements = {2, 3}, later.dominance = 0.2;
  o.hidden = {false, false, true, false};
  const ab::AbstractResult both = ab::abstract_model(four, {g, later}, o);
  ASSERT_EQ(both.operations.size(), 2u);
  EXPECT_EQ(both.operations[0].op, "box");
  EXPECT_EQ(both.operations[1].op, "none");
  EXPECT_NE(both.operations[1].reason.find("taken in"), std::string::npos) << both.operations[1].reason;
  EXPECT_EQ(both.model.elements.size(), 2u);
}

// A common-region group (the openings of one wall, of two shapes): no
// embracing plate over the wall, but its openings as raised outlines, one
// part, with the wall's holes closed.
TEST(AbstractionAutomatic, ACommonRegionBecomesItsOutlinesOnTheClosedWall) {
  Element wall;
  const std::vector<ab::Vec2> outer{{0, 0}, {10, 0}, {10, 4}, {0, 4}};
  const std::vector<std::vector<ab::Vec2>> holes{
      {{1, 1}, {2, 1}, {2, 2.5}, {1, 2.5}}, {{4, 1}, {5, 1}, {5, 2.5}, {4, 2.5}}, {{7, 0.5}, {9, 0.5}, {9, 3}, {7, 3}}};
  for (const auto& p : outer) wall.positions.push_back({p[0], 0, p[1]});
  for (const auto& h : holes)
    for (const auto& p : h) wall.positions.push_back({p[0], 0, p[1]});
  wall.triangles = ab::triangulate_polygon(outer, holes);
  std::vector<Element> parts{wall};
  for (const auto& h : holes)  // frames 10 cm deep, set 2 cm back into the wall
    parts.push_back(gestalt_test::box({h[0][0], 0.02, h[0][1]}, {h[1][0] - h[0][0], 0.1, h[2][1] - h[0][1]}));
  Element back;
  back.positions = {{0, 8, 0}, {10, 8, 0}, {10, 8, 4}, {0, 8, 4}};
  back.triangles = {0, 1, 2, 0, 2, 3};
  parts.push_back(back);
  const Model m = model_of(parts);
  ab::Group g;
  g.id = 0, g.type = "similarity", g.region = true, g.elements = {1, 2, 3}, g.dominance = 0.5;
  const ab::AbstractResult r = ab::abstract_model(m, {g}, {});
  ASSERT_EQ(r.operations.size(), 1u);
  const ab::OperationRecord& op = r.operations[0];
  EXPECT_EQ(op.op, "relief") << op.reason;
  EXPECT_EQ(op.parameters["plate"], false);
  EXPECT_EQ(op.holes_filled, 3u);
  ASSERT_EQ(r.model.elements.size(), 3u);  // wall, outlines, back
  EXPECT_EQ(boundary_edges(r.model.elements[0]), 4u);
  const Element& made = r.model.elements[1];
  EXPECT_EQ(made.triangle_count(), 36u);  // three closed prisms
  // In front of the closed wall (y < 0), no deeper than the relief's depth, and
  // no wider than the openings: nothing covers the wall between them.
  double front = INFINITY, area = 0;
  for (const Vec3& p : made.positions) front = std::min(front, p[1]);
  EXPECT_LT(front, 0.0);
  EXPECT_GT(front, -op.parameters["depth"].get<double>() - 0.01);
  for (std::size_t t = 0; t + 2 < made.triangles.size(); t += 3) {
    const Vec3 a = made.positions[made.triangles[t]], b = made.positions[made.triangles[t + 1]],
               c = made.positions[made.triangles[t + 2]];
    const Vec3 n = gf::mesh::cross(gf::mesh::sub(b, a), gf::mesh::sub(c, a));
    if (n[1] < 0) area += 0.5 * -n[1];  // faces toward the street, projected
  }
  EXPECT_NEAR(area, 1.5 + 1.5 + 5.0, 1e-6);
}

// Like parts far apart for their size (buildings across a district) are
// left as they are: any shape around them is mostly empty space. Closer
// than twice their size, they are embraced.
TEST(AbstractionAutomatic, PartsFarApartAreNotEmbraced) {
  for (const double gap : {0.5, 1.5, 2.5, 4.0, 20.0}) {
    SCOPED_TRACE(gap);
    // Box diagonal sqrt(3) = 1.73 m: embraced up to a gap of 3.46 m.
    const Model m = model_of({gestalt_test::box({0, 0, 0}, {1, 1, 1}), gestalt_test::box({1 + gap, 0, 0}, {1, 1, 1}),
                              gestalt_test::box({2 + 2 * gap, 0, 0}, {1, 1, 1})});
    ab::Group g;
    g.id = 0, g.type = "similarity", g.elements = {0, 1, 2}, g.dominance = 0.1;
    const ab::AbstractResult r = ab::abstract_model(m, {g}, {});
    ASSERT_EQ(r.operations.size(), 1u);
    if (gap < 2 * std::sqrt(3.0)) {
      EXPECT_EQ(r.operations[0].op, "box") << r.operations[0].reason;
    } else {
      EXPECT_EQ(r.operations[0].op, "none");
      EXPECT_NE(r.operations[0].reason.find("too far apart"), std::string::npos) << r.operations[0].reason;
    }
  }
}

TEST(AbstractionAutomatic, RowsOfMoreThanTwentyAreSummarizedAndHiddenOnesHarder) {
  std::vector<Element> boxes;
  for (int i = 0; i < 24; ++i) boxes.push_back(gestalt_test::box({2.0 * i, 0, 0}, {1, 1, 1}));
  for (int i = 0; i < 24; ++i) boxes.push_back(gestalt_test::box({2.0 * i, 10, 0}, {1, 1, 1}));
  const Model m = model_of(boxes);
  ab::Group seen, hidden;
  seen.id = 0, hidden.id = 1;
  seen.type = hidden.type = "regularity";
  seen.lattice = row_lattice(24, 2.0);
  hidden.lattice = row_lattice(24, 2.0);
  for (auto& id : hidden.lattice.order) id += 24;
  seen.elements = seen.lattice.order, hidden.elements = hidden.lattice.order;
  seen.dominance = 1.0, hidden.dominance = 0.0;
  ab::AbstractOptions o;
  o.strength = 0.5;
  const ab::AbstractResult r = ab::abstract_model(m, {seen, hidden}, o);
  ASSERT_EQ(r.operations.size(), 2u);
  EXPECT_EQ(r.operations[0].group, 1u);  // the hidden group goes first
  EXPECT_EQ(r.operations[0].op, "summary");
  EXPECT_EQ(r.operations[1].op, "summary");
  EXPECT_EQ(r.operations[0].results.size(), 12u);  // a = 0.5
  EXPECT_EQ(r.operations[1].results.size(), 18u);  // a = 0.25
  EXPECT_EQ(r.model.elements.size(), 30u);
  // strength 0 changes nothing.
  o.strength = 0;
  EXPECT_EQ(ab::abstract_model(m, {seen, hidden}, o).model.elements.size(), 48u);
}

TEST(AbstractionAutomatic, UnfitRequestsAreRefused) {
  const Model m = model_of({gestalt_test::box({0, 0, 0}, {1, 1, 1}), gestalt_test::box({0, 0, 3}, {1, 1, 1}),
                            gestalt_test::box({3, 3, 0}, {1, 1, 1})});
  ab::Group g;
  g.type = "proximity";
  g.elements = {0, 1, 2};
  ab::AbstractOptions o;
  o.requests = {{0, ab::Operator::summary, 0, ab::SummaryDirection::automatic, 0}};
  EXPECT_THROW(ab::abstract_model(m, {g}, o), gf::InputError);
  o.requests = {{0, ab::Operator::relief, 0, ab::SummaryDirection::automatic, 0}};
  try {
    ab::abstract_model(m, {g}, o);
    FAIL() << "a relief off the plane must be refused";
  } catch (const gf::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sigma3/sigma2"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

TEST(AbstractionOutside, TheSkySideOfAnLShapedBuildingsInnerWall) {
  // An L of two blocks: the box centre (5, 5) lies in the courtyard, outside
  // the building, so "away from the centre" turns the inner wall y = 2 inwards.
  const Model m = model_of({gestalt_test::box({0, 0, 0}, {10, 2, 3}), gestalt_test::box({0, 2, 0}, {2, 8, 3})});
  const Vec3 on_wall{6, 2, 1.5}, normal{0, -1, 0};
  EXPECT_LT(ab::away_from({5, 5, 1.5})(on_wall, normal)[1], 0);
  EXPECT_GT(ab::sky_side(m)(on_wall, normal)[1], 0.99);
  EXPECT_GT(ab::sky_side(m)(Vec3{6, 0, 1.5}, Vec3{0, 1, 0})[1], -1.01);
  EXPECT_LT(ab::sky_side(m)(Vec3{6, 0, 1.5}, Vec3{0, 1, 0})[1], -0.99);  // the street side faces -y
}

}  // namespace

#include "abstraction/transfer.h"
#include "core/rng.h"
#include "gestalt/proximity.h"
#include "mesh/descriptors.h"

namespace {

// A portal: two 0.3 m columns 3 m high and a beam across, turned by `turn`
// about z and moved to `at`; `column` sets the columns' section.
std::vector<Element> portal(Vec3 at, double turn, double column = 0.3) {
  std::vector<Element> parts = {gestalt_test::box({0, 0, 0}, {column, column, 3}),
                                gestalt_test::box({4 - column, 0, 0}, {column, column, 3}),
                                gestalt_test::box({0, 0, 3}, {4, column, 0.3})};
  const double c = std::cos(turn), s = std::sin(turn);
  for (auto& e : parts)
    for (auto& p : e.positions) p = {c * p[0] - s * p[1] + at[0], s * p[0] + c * p[1] + at[1], p[2] + at[2]};
  return parts;
}

TEST(AbstractionTransfer, FindsEveryCopyOfAConfigurationButNotADistractor) {
  std::vector<Element> all;
  for (const auto& [at, turn, column] : std::vector<std::tuple<Vec3, double, double>>{
           {{0, 0, 0}, 0.0, 0.3},         // the pattern: elements 0, 1, 2
           {{12, 0, 0}, 0.0, 0.3},        // a copy beside it
           {{0, 12, 0}, M_PI / 2, 0.3},   // a copy turned a quarter
           {{24, 10, 0}, M_PI / 6, 0.3},  // a copy turned 30 degrees
           {{12, 12, 0}, 0.0, 0.9}})      // a distractor: the same layout, columns three times as thick
    for (auto& e : portal(at, turn, column)) all.push_back(std::move(e));
  const Model m = model_of(all);
  gf::Rng rng(1);
  const auto d = gf::mesh::describe_all(m, rng);
  const auto edges = gf::gestalt::proximity_graph(m, d, {}, rng);
  const auto matches = ab::like_configurations(d, edges, {0, 1, 2}, {});
  ASSERT_EQ(matches.size(), 3u);
  std::set<std::uint32_t> found;
  for (const auto& mt : matches) found.insert(mt.elements.begin(), mt.elements.end());
  for (std::uint32_t e = 3; e < 12; ++e) EXPECT_TRUE(found.count(e)) << e;
  for (std::uint32_t e = 12; e < 15; ++e) EXPECT_FALSE(found.count(e)) << "the distractor's part " << e;
  // The quarter-turned copy is found with its turn, column for column.
  for (const auto& mt : matches)
    if (mt.elements[0] >= 6 && mt.elements[0] < 9) {
      EXPECT_NEAR(std::remainder(mt.turn - M_PI / 2, 2 * M_PI), 0.0, 1e-6);
      EXPECT_EQ(mt.elements[2], 8u);  // beam to beam
    }
  // A group carried to a match keeps its lattice, turned.
  ab::Group g;
  g.id = 4;
  g.type = "regularity";
  g.elements = {0, 1, 2};
  g.lattice.order = {0, 1, 2};
  g.lattice.cells = {{0, 0}, {0, 1}, {0, 2}};
  g.lattice.step_u = {1, 0, 0};
  for (const auto& mt : matches)
    if (mt.elements[0] >= 6 && mt.elements[0] < 9) {
      const ab::Group t = ab::transferred_group(g, g.elements, mt, 1);
      EXPECT_EQ(t.display_name(), "group-4.t1");
      EXPECT_EQ(t.transferred_from, 4);
      EXPECT_NEAR(t.lattice.step_u[1], 1.0, 1e-6);
      EXPECT_EQ(t.lattice.order, (std::vector<std::uint32_t>{6, 7, 8}));
    }
}

}  // namespace

#include "abstraction/printing.h"

namespace {

TEST(AbstractionPrinting, ThicknessIsTheThinnestFewPercentOfInwardRays) {
  const Element slab = gestalt_test::box({0, 0, 0}, {2, 1, 0.2});
  EXPECT_NEAR(ab::part_thickness(slab), 0.2, 1e-6);
  Element inward = slab;  // wound inwards: measured the other way
  for (std::size_t t = 0; t + 2 < inward.triangles.size(); t += 3)
    std::swap(inward.triangles[t + 1], inward.triangles[t + 2]);
  EXPECT_NEAR(ab::part_thickness(inward), 0.2, 1e-6);
  Element sheet;  // a one-sided LoD3 polygon has no thickness
  sheet.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};
  sheet.triangles = {0, 1, 2, 0, 2, 3};
  EXPECT_EQ(ab::part_thickness(sheet), 0.0);
  EXPECT_NEAR(ab::model_length(0.8, 200), 0.16, 1e-12);
}

TEST(AbstractionPrinting, WatertightTurnsSheetsIntoASolidThickEnough) {
  Element sheet;
  sheet.positions = {{0, 0, 0}, {4, 0, 0}, {4, 0, 3}, {0, 0, 3}};
  sheet.triangles = {0, 1, 2, 0, 2, 3};
  const Model m = model_of({sheet, gestalt_test::box({0, 1, 0}, {1, 1, 1})});
  const ab::Watertight w = ab::watertight(m, 0.2);
  EXPECT_NEAR(w.alpha, 0.2, 1e-12);
  EXPECT_NEAR(w.offset, 0.1, 1e-12);
  const ab::PrintCheck c = ab::check_print(w.mesh, 0.2);
  EXPECT_TRUE(c.passed) << c.failure;
  EXPECT_GE(c.thickness, 0.9 * 0.2);
  // The same demand on the bare sheet fails, and says why.
  const ab::PrintCheck bare = ab::check_print({sheet.positions, sheet.triangles}, 0.2);
  EXPECT_FALSE(bare.passed);
  EXPECT_EQ(bare.failure, "not closed");
}

}  // namespace

#include "abstraction/categories.h"
#include "core/paths.h"
#include "io/geojson.h"

namespace {

ab::CategoryRules shipped_rules() {
  const std::string path = gf::config_file("building-categories.json");
  return ab::parse_category_rules(gf::io::read_json_file(path), path);
}

// A facade: a wall and three floors of windows, the ground floor's twice as wide.
Model shop_facade() {
  std::vector<Element> parts;
  Element wall;
  wall.positions = {{0, 0, 0}, {20, 0, 0}, {20, 0, 10}, {0, 0, 10}};
  wall.triangles = {0, 1, 2, 0, 2, 3};
  wall.label = "WallSurface";
  parts.push_back(wall);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const double w = r == 0 ? 2.4 : 1.2;
      Element win = gestalt_test::box({1 + 4.5 * c, -0.1, 1 + 3.0 * r}, {w, 0.1, 1.5});
      win.label = "Window";
      parts.push_back(win);
    }
  return model_of(parts);
}

TEST(AbstractionCategories, FloorsFromWindowBandsAndTheFeatures) {
  const ab::CategoryRules rules = shipped_rules();
  EXPECT_EQ(ab::part_class(rules, "WallSurface"), "wall");
  EXPECT_EQ(ab::part_class(rules, "IfcWindow"), "window");
  EXPECT_EQ(ab::part_class(rules, "BuildingInstallation"), "balcony");
  const Model m = shop_facade();
  const ab::Floors f = ab::floors_of(m, rules);
  ASSERT_EQ(f.bands.size(), 3u);
  EXPECT_TRUE(f.has_ground);
  EXPECT_GT(f.ground_line, 2.5);
  EXPECT_LT(f.ground_line, 4.0);
  const ab::Features x = ab::features(m, rules);
  EXPECT_EQ(x.windows, 12);
  EXPECT_EQ(x.floors, 3);
  EXPECT_NEAR(x.floor_height, 3.0, 1e-9);
  EXPECT_NEAR(x.ground_upper_ratio, 2.0, 1e-9);  // 2.4 x 1.5 against 1.2 x 1.5
  EXPECT_TRUE(x.ground_floor_different);
  EXPECT_EQ(x.windows_per_facade, std::vector<int>{12});
  const double windows = 4 * 2.4 * 1.5 + 8 * 1.2 * 1.5;
  EXPECT_NEAR(x.window_to_wall, windows / (windows + 200.0), 1e-9);
}

TEST(AbstractionCategories, ShopsKeepTheirGroundFloorApart) {
  const ab::CategoryRules rules = shipped_rules();
  const Model m = shop_facade();
  // One group of all twelve windows, as a grouping might give.
  ab::Group g;
  g.id = 0;
  g.type = "similarity";
  for (std::uint32_t i = 1; i <= 12; ++i) g.elements.push_back(i);
  std::vector<std::string> notes;
  const auto parts = ab::constrain_groups(m, {g}, rules, rules.categories.at("BWS"), notes);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].display_name(), "group-0.ground");
  EXPECT_EQ(parts[0].elements, (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(parts[1].elements.size(), 8u);
  // Free, one plate of all windows would break the ground/upper ratio; in the
  // category the ratio stays within 20 %.
  ab::AbstractOptions o;
  const ab::Features before = ab::features(m, rules);
  const auto free_run = ab::abstract_model(m, {g}, o);
  const auto kept = ab::abstract_in_category(m, {g}, o, rules, rules.categories.at("BWS"), notes);
  const double r_free = ab::features(free_run.model, rules).ground_upper_ratio;
  const double r_kept = ab::features(kept.model, rules).ground_upper_ratio;
  EXPECT_TRUE(r_free == 0 || std::abs(r_free / before.ground_upper_ratio - 1) > 0.2) << r_free;
  EXPECT_LE(std::abs(r_kept / before.ground_upper_ratio - 1), 0.2) << r_kept;
  // A kept class never enters a group: MFB keeps the ground floor.
  const auto mfb = ab::constrain_groups(m, {g}, rules, rules.categories.at("MFB"), notes);
  ASSERT_EQ(mfb.size(), 1u);
  EXPECT_EQ(mfb[0].elements.size(), 8u);
}

}  // namespace

namespace {

TEST(AbstractionPrinting, ThinPartsAreThickened) {
  const double min = 0.16;
  // A sheet becomes a closed slab behind its outside.
  Element sheet;
  sheet.positions = {{0, 0, 0}, {2, 0, 0}, {2, 0, 3}, {0, 0, 3}};
  sheet.triangles = {0, 1, 2, 0, 2, 3};
  EXPECT_EQ(ab::thicken(sheet, min, ab::away_from({1, 5, 1.5})), "extruded");
  const ab::MeshCheck c = ab::check_mesh({sheet.positions, sheet.triangles});
  EXPECT_TRUE(c.closed && c.outward) << c.closed << c.outward;
  EXPECT_NEAR(c.volume, 2 * 3 * min, 1e-9);
  for (const auto& p : sheet.positions) EXPECT_GE(p[1], -1e-12);  // behind: towards the centre at y = 5
  EXPECT_NEAR(ab::part_thickness(sheet), min, 1e-6);
  // A 10 cm slab is stretched to 16 cm; a 2 cm one would need 8 x and is wrapped.
  Element slab = gestalt_test::box({0, 0, 0}, {2, 1, 0.1});
  EXPECT_EQ(ab::thicken(slab, min, ab::away_from({0, 0, 5})), "scaled");
  EXPECT_NEAR(ab::part_thickness(slab), min, 1e-6);
  Element foil = gestalt_test::box({0, 0, 0}, {2, 1, 0.02});
  EXPECT_EQ(ab::thicken(foil, min, ab::away_from({0, 0, 5})), "wrapped");
  EXPECT_GE(ab::part_thickness(foil), 0.9 * min);
  EXPECT_TRUE(ab::check_mesh({foil.positions, foil.triangles}).closed);
  // Thick enough already: untouched.
  Element block = gestalt_test::box({0, 0, 0}, {1, 1, 1});
  const auto before = block.positions;
  EXPECT_EQ(ab::thicken(block, min, ab::away_from({0, 0, 5})), "");
  EXPECT_EQ(block.positions, before);
}

}  // namespace

#include "abstraction/sketch.h"

namespace {

ab::Stroke timed(std::vector<ab::Pixel2> points, double t0) {
  ab::Stroke s;
  s.points = std::move(points);
  for (std::size_t i = 0; i < s.points.size(); ++i) s.t.push_back(t0 + 0.01 * i);
  return s;
}

TEST(AbstractionSketch, StrokeKindsAndSets) {
  const double diagonal = 1000;
  EXPECT_EQ(ab::classify_stroke(timed({{0, 0}, {100, 0}, {100, 100}, {0, 100}, {0, 5}}, 0), diagonal),
            ab::StrokeKind::closed);
  EXPECT_EQ(ab::classify_stroke(timed({{0, 0}, {100, 10}, {0, 20}, {100, 30}, {0, 40}, {100, 50}}, 0), diagonal),
            ab::StrokeKind::zigzag);
  EXPECT_EQ(ab::classify_stroke(timed({{0, 0}, {50, 5}, {100, 0}}, 0), diagonal), ab::StrokeKind::line);
  // Three strokes: the second starts 0.5 s after the first ends, 10 px from it (3 % of 1000 = 30 px): one set;
  // the third starts 5 s later: a set of its own.
  ab::Sketch s;
  s.camera.width = 800, s.camera.height = 600;  // diagonal 1000
  s.strokes = {timed({{100, 100}, {200, 100}}, 0), timed({{205, 108}, {300, 100}}, 0.51),
               timed({{100, 400}, {200, 400}}, 5.5)};
  const auto sets = ab::stroke_sets(s);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].strokes, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(sets[1].strokes, (std::vector<std::size_t>{2}));
  EXPECT_EQ(sets[0].kind, ab::StrokeKind::line);
}

TEST(AbstractionSketch, PrecisionRecallAndF1OfALoopOverHalfAGroup) {
  // Two 4 x 1 x 4 m boxes side by side seen straight on by an orthographic
  // camera of 10 m over 100 px: each covers a 40 x 40 px square.
  const Model m = model_of({gestalt_test::box({-4, 0, -2}, {4, 1, 4}), gestalt_test::box({0, 0, -2}, {4, 1, 4})});
  ab::Group g;
  g.type = "proximity";
  g.elements = {0, 1};
  ab::Sketch s;
  s.camera.position = {0, -20, 0}, s.camera.target = {0, 0, 0}, s.camera.up = {0, 0, 1};
  s.camera.ortho_height = 10, s.camera.fov_deg = 0, s.camera.width = 100, s.camera.height = 100;
  // A loop around the left box's square exactly: B is 80 x 40 px, A 40 x 40 px.
  s.strokes = {timed({{10, 30}, {50, 30}, {50, 70}, {10, 70}, {10, 30}}, 0)};
  const ab::SketchIntent intent = ab::interpret_sketch(m, {g}, s);
  ASSERT_EQ(intent.ranking.size(), 1u);
  const auto& r = intent.ranking[0];
  // By hand: the stroke is drawn 1 % of the diagonal wide (0.71 px each side), so A is
  // about 41.4^2 = 1714 px of which the 1600 of the left square lie in B (3200 px):
  // P = 1600 / 3200 = 0.5, R = 1600 / 1714 = 0.933, F1 = 2PR / (P + R) = 0.651.
  EXPECT_NEAR(r.precision, 0.5, 0.03);
  EXPECT_NEAR(r.recall, 0.933, 0.03);
  EXPECT_NEAR(r.f1, 0.651, 0.03);
  EXPECT_EQ(intent.request.op, ab::Operator::embrace);
}

}  // namespace
