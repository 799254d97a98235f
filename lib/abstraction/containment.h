// Whether a point lies inside a closed triangle mesh, and how deep: for the
// rule that an embracing shape must not swallow parts that are not its
// members (a hull of a building's walls would bury the shop windows of a
// recessed ground floor). Brute force over the triangles (embracing shapes
// have few), after a box test.
#pragma once

#include "abstraction/geometry.h"

namespace gf::abstraction {

// Distance from p to the mesh's surface when p is inside (ray parity, the
// majority of three fixed skew directions), else 0. The mesh should be
// closed; an open mesh gives an answer by parity all the same.
double depth_inside(const TriangleMesh& mesh, const Vec3& p);

// For a one-sided plate (a flat embracing shape): whether p lies behind it,
// i.e. projects along the triangles' normals into one of them and lies 0 to
// `max_depth` metres behind its plane (hidden by it from the front).
bool behind_plate(const TriangleMesh& plate, const Vec3& p, double max_depth);

}  // namespace gf::abstraction
