// Street blocks: the areas enclosed by road centre lines.
//
// street_blocks() polygonises the planar arrangement of the roads:
//  * Every road is cut into its segments (zero-length segments are skipped)
//    and all segments are inserted together with their intersections
//    computed exactly (noding): roads cross wherever their lines cross, with
//    or without a shared vertex, and overlapping stretches are merged.
//  * Every bounded face of the arrangement becomes one block. Its outer ring
//    is the face's outer boundary; its holes are the road networks lying
//    inside the face without touching its outer boundary and enclosing area
//    of their own (an isolated ring road inside a block makes a hole).
//  * Dead ends ("antennas": edges with the block on both sides) and road
//    trees inside a block belong to no ring, so they do not change a block's
//    area. A loop hanging off the boundary by such a road becomes a hole;
//    one touching the boundary at a single vertex stays part of the outer
//    ring, which then touches itself there.
//  * Rings carry no repeated closing vertex; the outer ring runs counter-
//    clockwise and holes clockwise. A vertex is kept wherever a road ends,
//    bends or meets another, so consecutive collinear vertices may occur.
//    Coordinates are rounded from exact values to double.
//  * Blocks whose area (outer ring minus holes) lies outside
//    [min_area, max_area] are dropped. Output is sorted by centroid x, then
//    centroid y, then area, so equal input gives equal output.
//  * Throws gf::InputError when a road has a non-finite coordinate.
// The implementation (adapters/cgal_street_blocks.cpp) uses CGAL; this header
// does not.
#pragma once

#include <vector>

#include "geo/polygon.h"

namespace gf::geo {

using Polyline = std::vector<Vec2>;

struct StreetBlockOptions {
  double min_area = 50.0;   // blocks smaller than this (m²) are dropped
  double max_area = 5.0e6;  // larger faces (m²) are dropped as not being a block
};

std::vector<Polygon> street_blocks(const std::vector<Polyline>& roads, const StreetBlockOptions& options = {});

}  // namespace gf::geo
