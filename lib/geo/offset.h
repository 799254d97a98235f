// Insets: the part of a polygon at least a distance inside its boundary,
// with mitred corners, as the straight skeleton gives it (CGAL, in
// adapters/cgal_straight_skeleton.cpp; this header does not include CGAL).
#pragma once

#include <vector>

#include "geo/polygon.h"

namespace gf::geo {

// The polygons (with holes) at distance >= d inside `polygon` (outer ring
// counter-clockwise, holes clockwise, valid), in a fixed order; empty when
// nothing is that far inside. d > 0.
std::vector<Polygon> inset(const Polygon& polygon, double d);

}  // namespace gf::geo
