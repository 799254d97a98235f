// Validity checks for planar polygons (local metres), in the spirit of the
// OGC simple-feature rules, and a small repair step.
//
// Contract:
//  * A reason names the ring the way a GeoJSON polygon numbers its rings:
//    "outer ring", "hole 1" (the first hole, polygon.holes[0]), "hole 2", ...;
//    MultiPolygon parts are numbered from 0 ("part 0", "parts 0 and 2").
//  * The checks work on a copy of each ring with consecutive duplicate
//    vertices (within `tolerance`) and a repeated closing vertex removed, so
//    such duplicates alone do not make a polygon invalid; call
//    remove_duplicate_vertices() to drop them for good.
//  * Checked, first problem found wins: non-finite coordinates; rings with
//    fewer than 3 distinct vertices; zero area (|ring area| < 1e-6 m²);
//    edges of one ring crossing, touching or overlapping collinearly
//    (adjacent edges sharing their vertex are fine, but doubling back along
//    the previous edge is not); any contact between edges of two different
//    rings (a hole may not touch the outer ring or another hole); holes
//    outside the outer ring; holes inside other holes. Two points closer
//    than `tolerance` count as touching.
//  * Edge pairs are found through a uniform grid, so the cost is roughly
//    linear in the number of edges for ordinary shapes.
//  * Orientation is not checked (the library assumes none).
#pragma once

#include <functional>
#include <string>

#include "geo/polygon.h"

namespace gf::geo {

// Empty when `polygon` is valid, else a short reason, e.g.
// "outer ring: self-intersection near (12.3, 45.6)",
// "hole 1: fewer than 3 distinct vertices", "zero area", "hole 2: zero area",
// "hole 1 lies outside the outer ring", "hole 1 crosses the outer ring near (1, 2)",
// "hole 1 touches the outer ring near (1, 2)", "holes 1 and 3 overlap near (4, 5)",
// "holes 1 and 3 touch near (4, 5)", "holes 1 and 3 overlap (hole 3 lies inside hole 1)",
// "outer ring: non-finite coordinate".
// How a position is printed in a reason; the default prints local metres
// "(x, y)" with up to 3 decimals (a caller may print input lon/lat instead).
using PointFormat = std::function<std::string(Vec2)>;

std::string polygon_problem(const Polygon& polygon, double tolerance = 1e-9, const PointFormat& format = {});

// As polygon_problem() for every part ("part 2: hole 1: zero area"), and
// also "parts 0 and 2 overlap near (x, y)" when the interiors of two parts
// share area. Parts may touch each other at points or along edges.
std::string multipolygon_problem(const MultiPolygon& polygons, double tolerance = 1e-9, const PointFormat& format = {});

// Removes consecutive duplicate vertices (closer than or at `tolerance`) and
// a repeated closing vertex from every ring. Rings may end up with fewer than
// 3 vertices; nothing is removed from `polygon.holes`.
void remove_duplicate_vertices(Polygon& polygon, double tolerance = 1e-9);

}  // namespace gf::geo
