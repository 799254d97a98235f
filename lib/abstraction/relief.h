// Base shape substitution (thesis 3.5.1-3.5.2): a group lying mostly on a
// plane (sigma3 <= 0.1 sigma2 of its vertices) becomes a plate with its
// members as a bas-relief of bounded depth.
//
// - The plate is the members' 2D convex hull in the plane (the plane's
//   normal turned to the outside, members.h FrontOf, is "front"), of thickness
//   t = 2 % of the hull's diameter, at least `min_thickness`; its front face
//   lies on the members' mean plane.
// - Each member's outline (the 2D convex hull of its vertices) is extruded
//   from the front face to h = the member's front-most offset from that
//   plane, compressed linearly into [-d, d] (d = t / 2, or `depth`) when
//   the offsets exceed it: raised in front, engraved behind. A member within
//   d / 4 of the plane is raised d / 4, so that every member shows. A
//   `depth` above t / 2 is cut to t / 2: an engraving never reaches the back.
//   Where outlines overlap, the one of largest |h| wins (lower index on ties).
// - The surface is 2.5D: a constrained Delaunay triangulation of the hull
//   with the outlines as constraints (geometry.h), each triangle at its
//   height, vertical walls wherever neighbouring heights differ and around
//   the plate, and the plate's back. Walls are split at every height met at
//   their ends, so the result is closed without booleans.
//
// Without a plate (`plate` false; abstract.h uses it for common-region
// groups, the openings of one wall, whose wall already is the plate): each
// member becomes its own closed prism, its outline extruded from the mean
// plane to its height as above but always raised (at least d / 4), so a
// window sunk into its wall still shows once its hole is filled. Prisms are
// not merged; outlines that overlap stay overlapping. A flat member (within
// 1 cm of the plane's direction) becomes only its raised outline face: as
// closed as it was, and no more triangles than its own.
//
// Bad input: a group off its plane throws InputError giving sigma3/sigma2.
#pragma once

#include <cstddef>

#include "abstraction/geometry.h"
#include "abstraction/members.h"

namespace gf::abstraction {

struct ReliefOptions {
  double depth = 0;          // d, metres; 0 = t / 2
  double min_thickness = 0;  // metres
  bool plate = true;         // false: the members' prisms only (the host surface is the plate)
  // The plane's outward normal (zero = the members' PCA normal, turned by
  // `front`). Given, the planarity bound is the caller's to check.
  Vec3 normal{0, 0, 0};
};

struct Relief {
  TriangleMesh mesh;
  double thickness = 0, depth = 0, diameter = 0;  // t, d, hull diameter (metres)
  double planarity = 0;                           // sigma3 / sigma2
  std::size_t raised = 0, engraved = 0;           // members above / below the front face
};

// sigma3 / sigma2 of the members' vertices (0 for a perfect plane).
double planarity(const Members& members);

Relief base_shape(const mesh::Model& model, const Members& members, const FrontOf& front,
                  const ReliefOptions& options = {});

}  // namespace gf::abstraction
