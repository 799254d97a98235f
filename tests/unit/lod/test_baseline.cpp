// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "lod/baseline.h"

namespace {

using gf::lod::BaselineMethod;
using gf::lod::BaselineResult;
using gf::lod::decimate;
using gf::mesh::Element;
using gf::mesh::Model;
using gf::mesh::Vec3;

constexpr BaselineMethod methods[] = {BaselineMethod::meshopt, BaselineMethod::openmesh};

// A box of 6 x 2 n^2 triangles, faces outward, with its seam vertices
// duplicated (the baseline welds them); `sphere` pushes every vertex onto
// the sphere of radius half.x around the centre.
Element tessellated_box(std::uint32_t id, const std::string& name, const Vec3& centre, const Vec3& half, int n,
                        bool sphere) {
  Element e;
  e.id = id;
  e.name = name;
  e.label = name + "-label";
  e.material = name + "-material";
  for (int a = 0; a < 3; ++a)
    for (const double s : {1.0, -1.0}) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;  // e_b x e_c = e_a
      const auto first = static_cast<std::uint32_t>(e.positions.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Vec3 q{};
          q[a] = s;
          q[b] = -1.0 + 2.0 * i / n;
          q[c] = -1.0 + 2.0 * j / n;
          const double l = sphere ? std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) : 1.0;
          e.positions.push_back(
              {centre[0] + half[0] * q[0] / l, centre[1] + half[1] * q[1] / l, centre[2] + half[2] * q[2] / l});
        }
      auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (n + 1) + i); };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::uint32_t v00 = at(i, j), v10 = at(i + 1, j), v11 = at(i + 1, j + 1), v01 = at(i, j + 1);
          if (s > 0)
            e.triangles.insert(e.triangles.end(), {v00, v10, v11, v00, v11, v01});
          else
            e.triangles.insert(e.triangles.end(), {v00, v11, v10, v00, v01, v11});
        }
    }
  return e;
}

// A sphere of 2028 triangles far from the origin (UTM-like coordinates) and
// a slab of 48 beside it.
Model sphere_and_slab() {
  const Vec3 origin{691000.0, 5335000.0, 370.0};
  Model m;
  m.source = "sphere_and_slab";
  m.elements.push_back(tessellated_box(0, "sphere", origin, {5, 5, 5}, 13, true));
  m.elements.push_back(tessellated_box(1, "slab", {origin[0] + 12, origin[1], origin[2] - 4}, {4, 3, 0.5}, 2, false));
  return m;
}

// 99 quads (11 x 9) in the x-z plane, one element each: `step` apart, `size`
// a side. step 2.5, size 1.2: windows on a facade; step 1, size 1: tiles
// whose corners lie on their neighbours' (separate vertices, same places).
Model quad_grid(double step, double size) {
  Model m;
  m.source = "quad_grid";
  for (std::uint32_t k = 0; k < 99; ++k) {
    const double x = step * (k % 11), z = step * (k / 11);
    Element w;
    w.id = k;
    w.name = "window-" + std::to_string(k);
    w.label = "Window";
    w.positions = {{x, 0, z}, {x + size, 0, z}, {x + size, 0, z + size}, {x, 0, z + size}};
    w.triangles = {0, 1, 2, 0, 2, 3};
    m.elements.push_back(std::move(w));
  }
  return m;
}

std::size_t triangles_of(const Model& m) {
  std::size_t n = 0;
  for (const auto& e : m.elements) n += e.triangle_count();
  return n;
}

void expect_same_model(const Model& a, const Model& b) {
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (std::size_t k = 0; k < a.elements.size(); ++k) {
    const Element& x = a.elements[k];
    const Element& y = b.elements[k];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.label, y.label);
    EXPECT_EQ(x.material, y.material);
    EXPECT_EQ(x.positions, y.positions);
    EXPECT_EQ(x.triangles, y.triangles);
  }
}

const char* name_of(BaselineMethod m) { return m == BaselineMethod::meshopt ? "meshopt" : "openmesh"; }

TEST(LodBaseline, DecimatesTwoElementsToTheCount) {
  const Model in = sphere_and_slab();
  ASSERT_EQ(triangles_of(in), 2028u + 48u);
  std::set<Vec3> input_vertices;
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  for (const auto& e : in.elements)
    for (const auto& p : e.positions) {
      input_vertices.insert(p);
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
  for (const BaselineMethod method : methods) {
    SCOPED_TRACE(name_of(method));
    const BaselineResult r = decimate(in, 500, method);
    if (method == BaselineMethod::meshopt)
      EXPECT_TRUE(r.method == "meshopt_simplify" || r.method == "meshopt_simplifySloppy") << r.method;
    else
      EXPECT_EQ(r.method, "openmesh_decimater");
    EXPECT_EQ(r.triangles, triangles_of(r.model));
    EXPECT_LE(r.triangles, 550u);
    EXPECT_GE(r.triangles, 400u);  // the count is reached, not undershot by much
    ASSERT_EQ(r.model.elements.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const Element& e = r.model.elements[k];
      EXPECT_EQ(e.id, in.elements[k].id);
      EXPECT_EQ(e.name, in.elements[k].name);
      EXPECT_EQ(e.label, in.elements[k].label);
      EXPECT_EQ(e.material, in.elements[k].material);
      EXPECT_GE(e.triangle_count(), 1u);
      std::vector<bool> used(e.positions.size(), false);
      for (const std::uint32_t i : e.triangles) {
        ASSERT_LT(i, e.positions.size());
        used[i] = true;
      }
      EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](bool u) { return u; })) << "vertices compacted";
      for (const auto& p : e.positions) {
        for (int c = 0; c < 3; ++c) {
          EXPECT_GE(p[c], lo[c] - 1e-6);
          EXPECT_LE(p[c], hi[c] + 1e-6);
        }
        // Doubles of the input, not float round trips near 5.3e6 m.
        EXPECT_TRUE(input_vertices.count(p)) << p[0] << " " << p[1] << " " << p[2];
      }
    }
    // The seams weld without a degenerate face, and OpenMesh takes every face.
    EXPECT_EQ(r.model.dropped_degenerate, 0u);
  }
}

TEST(LodBaseline, TargetAtOrAboveTheInputReturnsItUnchanged) {
  const Model in = sphere_and_slab();
  for (const BaselineMethod method : methods) {
    SCOPED_TRACE(name_of(method));
    for (const std::size_t target : {triangles_of(in), triangles_of(in) + 1000}) {
      const BaselineResult r = decimate(in, target, method);
      EXPECT_EQ(r.method, method == BaselineMethod::meshopt ? "meshopt_simplify" : "openmesh_decimater");
      EXPECT_EQ(r.triangles, triangles_of(in));
      expect_same_model(r.model, in);  // not even welded
    }
  }
}

TEST(LodBaseline, IsDeterministic) {
  const Model in = sphere_and_slab();
  for (const BaselineMethod method : methods) {
    SCOPED_TRACE(name_of(method));
    const BaselineResult a = decimate(in, 300, method);
    const BaselineResult b = decimate(in, 300, method);
    EXPECT_EQ(a.method, b.method);
    EXPECT_EQ(a.triangles, b.triangles);
    expect_same_model(a.model, b.model);
  }
}

void expect_windows_kept(const BaselineResult& r, bool whole) {
  EXPECT_EQ(r.triangles, triangles_of(r.model));
  EXPECT_LT(r.model.elements.size(), 99u);  // windows without triangles are dropped
  for (const auto& e : r.model.elements) {
    EXPECT_GE(e.triangle_count(), 1u);
    if (whole) {
      EXPECT_EQ(e.triangle_count(), 2u);
    }
    EXPECT_EQ(e.label, "Window");
    EXPECT_EQ(e.name, "window-" + std::to_string(e.id));
  }
}

// What 0.18 does with 99 separate windows (198 triangles) to 20: simplify
// itself gets there, by collapsing whole windows away (each quad's diagonal
// takes both its triangles); no fallback.
TEST(LodBaseline, MeshoptSimplifyRemovesWholeSeparateWindows) {
  const Model in = quad_grid(2.5, 1.2);
  ASSERT_EQ(triangles_of(in), 198u);
  const BaselineResult r = decimate(in, 20, BaselineMethod::meshopt);
  EXPECT_EQ(r.method, "meshopt_simplify");
  EXPECT_LE(r.triangles, 22u);
  EXPECT_GE(r.triangles, 18u);
  expect_windows_kept(r, true);
}

// Tiles whose corners coincide with other elements' vertices: 0.18 locks
// every such vertex, simplify stalls at all 198, sloppy clustering takes
// over and undershoots (12 of 20).
TEST(LodBaseline, MeshoptFallsBackToSloppyWhenSimplifyStalls) {
  const Model in = quad_grid(1.0, 1.0);
  const BaselineResult r = decimate(in, 20, BaselineMethod::meshopt);
  EXPECT_EQ(r.method, "meshopt_simplifySloppy");
  EXPECT_LE(r.triangles, 22u);
  EXPECT_GE(r.triangles, 1u);
  expect_windows_kept(r, false);
}

// The Decimater never collapses a part's last triangle: 99 windows stay 99
// triangles, whatever the target below that.
TEST(LodBaseline, OpenmeshKeepsOneTrianglePerWindow) {
  const BaselineResult r = decimate(quad_grid(2.5, 1.2), 20, BaselineMethod::openmesh);
  EXPECT_EQ(r.method, "openmesh_decimater");
  EXPECT_EQ(r.triangles, 99u);
  EXPECT_EQ(r.model.elements.size(), 99u);
}

// Three faces on one edge: OpenMesh takes two, the third is counted as dropped.
TEST(LodBaseline, OpenmeshCountsTheFacesItCannotAdd) {
  Model in = sphere_and_slab();
  Element fins;
  fins.id = 2;
  fins.name = "fins";
  fins.positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {-1, -1, 0}};
  fins.triangles = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  in.elements.push_back(fins);
  const BaselineResult r = decimate(in, 500, BaselineMethod::openmesh);
  EXPECT_EQ(r.model.dropped_degenerate, 1u);
  EXPECT_LE(r.triangles, 550u);
  const BaselineResult m = decimate(in, 500, BaselineMethod::meshopt);
  EXPECT_EQ(m.model.dropped_degenerate, 0u);
}

}  // namespace
