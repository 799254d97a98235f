// The geometry of a group's members, gathered once for the operators:
// their vertices and triangles as one soup, box, principal axes and whether
// they lie on one plane. Metres, z up.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "abstraction/geometry.h"
#include "mesh/model.h"
#include "mesh/pca.h"

namespace gf::abstraction {

struct Members {
  std::vector<std::uint32_t> ids;  // element ids, as given
  TriangleMesh soup;               // every member's vertices and triangles, in member order
  std::size_t triangles = 0;       // = soup.triangle_count()
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};   // axis-aligned box of the vertices
  double diagonal = 0;             // |hi - lo|
  mesh::PointPca pca;              // of the vertices
  Vec3 extents{0, 0, 0};           // vertex extent along pca.axes
};

Members gather_members(const mesh::Model& model, const std::vector<std::uint32_t>& ids);

// Flat: the vertices lie within max(abs_tol, rel_tol x the second extent) of
// one plane (LoD3 windows are flat quads within 1 cm of their walls; 3D
// window frames 10-20 cm deep are not).
bool is_flat(const Members& m, double abs_tol = 0.01, double rel_tol = 0.01);

// Which way is out: a surface's unit normal at a point, turned to the side
// a viewer outside the model stands on (see outside.h for the rule the
// tools use). Decided from the geometry, never from the triangles' winding:
// LoD3 windows are often wound inwards.
using FrontOf = std::function<Vec3(const Vec3& point, const Vec3& normal)>;

// The simple rule: away from `centre`; +z (or the normal) when the point
// lies on the centre's plane.
FrontOf away_from(const Vec3& centre);

// The members' plane normal (pca axis 2) turned by `front` at their mean.
Vec3 outward_normal(const Members& m, const FrontOf& front);

// The way most of the members' surface faces: the main eigenvector of the
// sum of area x n n^T over their triangles (winding does not matter),
// turned by `front` at their mean; outward_normal when they have no area.
// Unlike the PCA normal it holds for a single row of deep window frames,
// whose depth is no small share of their height.
Vec3 mean_outward_normal(const Members& m, const FrontOf& front);

// Area-weighted mean of an element's triangle centroids (= mesh::Descriptor
// centroid), or the vertex mean when it has no area.
Vec3 surface_centroid(const mesh::Element& e);

// Sum of triangle areas, m^2.
double surface_area(const TriangleMesh& m);

}  // namespace gf::abstraction
