// Embracing objects (thesis 3.5.1): a group replaced by one shape that holds
// all its members.
//
//   box   upright box: z kept, turned about z to the main horizontal
//         direction of the members' vertices (closed-form 2x2 PCA), as
//         buildings and their parts stand upright
//   aabb  axis-aligned box
//   obb   minimum-volume oriented box (CGAL, geometry.h)
//   hull  convex hull (CGAL)
//   wrap  CGAL's alpha wrap, our reading of the thesis' alpha shape: closed,
//         oriented and free of self-intersections by construction, which the
//         alpha complex is not. alpha = the largest gap between members on
//         the group's minimum spanning tree (closest vertex pairs), at least
//         1 % of the group's diagonal, so the wrap bridges every gap and
//         holds the group as one piece; offset = alpha / 30.
//
// Flat groups (members.h is_flat: a facade's windows) get flat shapes in
// their plane, one-sided, facing the outside (members.h FrontOf): box and obb the smallest-area rectangle with one side
// horizontal where the plane is not horizontal (box) or of any direction
// (obb, rotating calipers on the 2D hull), aabb the box when it is flat
// along an axis, hull the 2D convex hull. The plate lies at the front-most
// member vertex, so it is not hidden by its own members. wrap stays 3D.
//
// Automatic choice (3.5.2, issue rules): tau-bar < 1/3 -> box; else hull
// when the members fill >= 60 % of it (volume of the members' own hulls /
// the group hull's volume; areas for flat groups); else wrap.
//
// Bad input: an empty group or one without any vertex throws InputError.
#pragma once

#include <string>

#include "abstraction/geometry.h"
#include "abstraction/members.h"

namespace gf::abstraction {

enum class EmbraceShape { box, aabb, obb, hull, wrap };

const char* embrace_shape_name(EmbraceShape s);  // "box", "aabb", "obb", "hull", "wrap"

struct Embraced {
  TriangleMesh mesh;
  EmbraceShape shape = EmbraceShape::box;
  bool flat = false;
  double alpha = 0, offset = 0;  // wrap only, metres
};

struct EmbraceChoice {
  EmbraceShape shape = EmbraceShape::box;
  double fill = 0;     // members' share of their hull, in [0, 1]
  std::string reason;  // why, in words, for the report
};

Embraced embrace(const mesh::Model& model, const Members& members, EmbraceShape shape, const FrontOf& front);

EmbraceChoice choose_embrace_shape(const mesh::Model& model, const Members& members, double dominance);

// The members' share of their convex hull: sum of each member's own hull
// volume / the group hull's volume (areas in the plane for flat groups).
double hull_fill(const mesh::Model& model, const Members& members);

// alpha of the wrap, see above.
double wrap_alpha(const mesh::Model& model, const Members& members);

// The 12 triangles of a box, outward.
TriangleMesh box_mesh(const OrientedBox& box);

// The upright box of `points` (see above).
OrientedBox upright_box(const std::vector<Vec3>& points);

}  // namespace gf::abstraction
