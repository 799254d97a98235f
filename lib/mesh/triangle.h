// Point and ray queries on one triangle, shared by the abstraction's
// containment tests and the level-of-detail metrics.
#pragma once

#include "mesh/model.h"

namespace gf::mesh {

// Squared distance from p to the closest point of triangle abc (Ericson,
// Real-Time Collision Detection, 2005, 5.1.5: Voronoi regions of vertices,
// edges and face); a sliver whose area rounds to 0 gives its nearest vertex.
double point_triangle_distance_squared(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// The t > 0 at which the ray origin + t direction crosses triangle abc
// (Moeller and Trumbore, 1997; edges count as inside), or +infinity.
double ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace gf::mesh
