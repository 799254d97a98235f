// Shape statistics of a grown skeleton (growth/skeleton.h): what tests and
// reports compare between species, ages and environments. Metres, degrees.
#pragma once

#include "growth/skeleton.h"

namespace gf::growth {

struct ShapeStats {
  double height = 0.0;        // highest node above the base
  double width_x = 0.0;       // x extent of the leaf nodes
  double width_y = 0.0;       // y extent of the leaf nodes
  double width = 0.0;         // mean of the two extents
  double height_width = 0.0;  // height / width (0 without width)
  Vec3 crown_centroid;        // mean of the leaf nodes
  std::size_t internodes = 0;
  std::size_t tips = 0;            // leaf nodes
  double mean_branch_angle = 0.0;  // degrees, between a branch's first internode and its parent axis
  std::size_t branch_points = 0;   // branches measured for the angle
};

// Branch points: at a node with several children, the child closest in
// direction to the incoming internode continues the axis, the others branch.
ShapeStats shape_stats(const Skeleton& skeleton);

// Branch tips (leaf nodes) whose horizontal direction from the base lies
// within 90 degrees of `direction` (x, y; z ignored). Tips right above the
// base (closer than 1 cm horizontally) are not counted.
std::size_t tips_toward(const Skeleton& skeleton, Vec3 direction);

}  // namespace gf::growth
