// Medial axis of a polygon with holes: the inner skeleton of its segment
// Voronoi diagram, as polyline branches between junctions and leaves.
//
// Input:  a Polygon in local metres (outer ring plus holes, any orientation).
//         Its rings must not cross or overlap one another (validation is done
//         elsewhere); rings may touch at shared vertices.
// Output: branches in metres. Every point carries its clearance, the distance
//         to the polygon boundary (geo::distance_to_boundary, un-snapped
//         polygon). An open branch runs between two nodes whose degree is not
//         2 (junctions, leaves); a closed loop (e.g. around a hole) repeats its
//         first point at the end. Leaf spurs that survive pruning (sharp
//         corners) end at the corner, with clearance of at most about `snap`.
//         When pruning leaves nothing (a square, a disc-like shape), a single
//         branch with one point is returned: the inscribed-circle centre
//         (the skeleton node with the largest clearance).
//         The output is deterministic: branches are sorted by their points
//         (x, then y); an open branch starts at its lexicographically smaller
//         end, a loop starts at its lexicographically smallest point.
// Errors: gf::InputError("medial axis", ...) for options out of range, an
//         outer ring with fewer than 3 vertices, non-finite coordinates, an
//         extent too large for the integer grid, or rings that cross or overlap
//         once snapped to the grid. A polygon that collapses to nothing on the
//         grid gives the single centroid point.
#pragma once

#include <vector>

#include "geo/polygon.h"

namespace gf::geo {

struct MedialAxisOptions {
  // Leaf branches shorter than prune_ratio times the clearance at their inner
  // end are dropped (removes the spurs to convex corners). 0 keeps every spur.
  double prune_ratio = 2.0;
  // Curved (parabolic) Voronoi edges are discretised with at most this step, metres.
  double curve_step = 0.5;
  // Input is snapped to an integer grid of this size for the Voronoi construction, metres.
  double snap = 0.01;
};

struct MedialBranch {
  std::vector<Vec2> points;       // polyline, >= 1 point (a single point = the inscribed-circle centre fallback)
  std::vector<double> clearance;  // distance to the polygon boundary at each point, same size
};

// Medial axis (inner Voronoi skeleton) of `polygon` as branches between junctions / leaves.
std::vector<MedialBranch> medial_axis(const Polygon& polygon, const MedialAxisOptions& options = {});

}  // namespace gf::geo
