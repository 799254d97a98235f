// Geometry kernels the abstraction operators stand on. Each family lives in
// one adapter file under lib/adapters/ (the only files that include CGAL):
//
//   cgal_hull.cpp         convex_hull, convex_hull_2d, oriented_bounding_box
//   cgal_alpha_wrap.cpp   alpha_wrap
//   cgal_mesh_checks.cpp  check_mesh
//   cgal_triangulate.cpp  triangulate_polygon, constrained_triangulation
//
// Plain data in and out: metres, z up, triangles as index triples wound
// counter-clockwise seen from outside (outward normals). Deterministic: the
// same input gives the same output, vertex order included. A non-finite
// coordinate throws InputError everywhere.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh/model.h"

namespace gf::abstraction {

using Vec3 = mesh::Vec3;
using Vec2 = std::array<double, 2>;

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> triangles;  // 3 indices per triangle
  std::size_t triangle_count() const { return triangles.size() / 3; }
};

// Closed convex hull, outward. Needs four points not on one plane; fewer, or
// coplanar points, throw InputError (callers make a flat hull instead, see
// convex_hull_2d). The vertices are the extreme input points, numbered in
// the order they first appear in `points`; coplanar hull faces come
// triangulated.
TriangleMesh convex_hull(const std::vector<Vec3>& points);

// Convex hull of 2D points, counter-clockwise, no collinear points, first
// vertex the lowest-then-leftmost. Fewer than 3 distinct points return what
// there is (0, 1 or 2 points); so do points all on one line (its two ends).
std::vector<Vec2> convex_hull_2d(const std::vector<Vec2>& points);

// A box: centre + sum of +-half[k] axes[k]; axes orthonormal, right-handed.
struct OrientedBox {
  Vec3 centre{0, 0, 0};
  std::array<Vec3, 3> axes{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  Vec3 half{0, 0, 0};  // half extents along the axes, metres, >= 0
};

// The minimum-volume oriented box (CGAL::oriented_bounding_box, Chang et al.
// 2011 with Nelder-Mead refinement). Axes are sorted by decreasing extent and
// made right-handed; for a box's own corners it returns that box (1e-6).
// Signs: axes[0] and axes[1] have their largest component positive, axes[2]
// is their cross product. CGAL's optimiser runs with a fixed seed and its
// result is then improved by trying boxes flush with hull faces close to
// its faces. Points on a plane give the minimum rectangle (half[2] = 0,
// axes[2] the plane's normal), on a line a segment, one point a box of zero
// size on x, y, z. Empty input throws InputError.
OrientedBox oriented_bounding_box(const std::vector<Vec3>& points);

// CGAL's 3D alpha wrapping (Portaneri et al. 2022): a closed, 2-manifold,
// outward, self-intersection-free surface enclosing the triangles at
// distance `offset` from them; `alpha` (metres, > 0) is the size of the
// largest gaps the wrap does not enter. alpha or offset <= 0, or a soup
// without triangles, throw InputError. Degenerate triangles are ignored (a
// soup of only those throws too); an index out of range throws. Output
// vertices are numbered by position (x, then y, then z) and the triangles,
// each starting at its lowest index, are sorted.
TriangleMesh alpha_wrap(const TriangleMesh& soup, double alpha, double offset);

struct MeshCheck {
  bool closed = false;             // every edge in exactly two triangles (none repeats an index)
  bool manifold = false;           // closed and every vertex's fan is one disc
  bool outward = false;            // closed, each edge used once each way, every component's volume > 0
  bool self_intersecting = false;  // two triangles meet beyond the vertices and edge they share by index
  double volume = 0;               // m^3 (signed by orientation; 0 unless closed and consistently oriented)
  double area = 0;                 // m^2
  std::size_t components = 0;      // connected components of the triangles (by shared vertex indices)
};

// Checks a triangle mesh (vertices are used as they are: weld first).
// Works on the index triples as a soup, so non-manifold input is reported,
// never refused. An index out of range, or a triangle index count that is
// not a multiple of 3, throws InputError; no triangles: all false and 0.
MeshCheck check_mesh(const TriangleMesh& mesh);

// Constrained Delaunay triangulation of a simple polygon with holes (2D, any
// orientation of the input loops): triangles index the concatenation of
// `outer` then each hole's points, counter-clockwise, covering exactly the
// polygon minus the holes. Degenerate input (fewer than 3 points in the
// outer loop, or no area) returns no triangles. A repeated point (a closing
// point equal to the first, say) is indexed as its first occurrence. Loops
// that cross each other throw InputError (see constrained_triangulation).
std::vector<std::uint32_t> triangulate_polygon(const std::vector<Vec2>& outer,
                                               const std::vector<std::vector<Vec2>>& holes = {});

// Constrained Delaunay triangulation of the inside of `outer` with the edges
// of every loop in `loops` as constraints (loops may cross each other and
// `outer`'s inside; crossings become new vertices). `points` starts with
// outer's points, then every loop's, then crossings; triangles are
// counter-clockwise and cover exactly the inside of `outer`. Used for
// reliefs: the caller decides per triangle (by its centroid) which loops hold
// it. Crossings are numbered in (x, y) order; a repeated point is indexed as
// its first occurrence. Fewer than 3 points in `outer`: points, no triangles.
struct Subdivision {
  std::vector<Vec2> points;
  std::vector<std::uint32_t> triangles;
};
Subdivision constrained_triangulation(const std::vector<Vec2>& outer, const std::vector<std::vector<Vec2>>& loops);

}  // namespace gf::abstraction
