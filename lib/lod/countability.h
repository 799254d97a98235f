// Countability (lod-chain metrics): can a viewer still count a wall's
// windows in a level of detail? Plain decimation merges a facade's windows
// into the wall or into each other long before the silhouette changes;
// depth and normals do not see LoD3 windows that lie flat within 1 cm of
// their walls, so the count is taken from labels.
//
// Groups (count_groups), from level 0: the parts whose label is of one part
// class (configs/building-categories.json, e.g. "window"), split by the wall
// they sit in: outward normal (each part's PCA plane normal turned away from
// the model's box centre) within 20 degrees and plane offset within 1 m of
// the group's first part. Groups of fewer than 3 parts are not counted.
//
// Per group, one orthographic view looking against its normal, framed on
// its parts' extent in the plane (plus 10 %), with pixels small enough that
// the median part is at least 8 px across its narrower side (at most 1024 px
// a side). In a model's view (view_buffers: the nearest hit per pixel), the
// group's pixels are those hit on a part of the group's class inside the
// level-0 parts' projected convex hull (grown by 1 px). Their 4-connected
// components of at least 25 % of level 0's median component area are
// counted. Countable: count >= min(3, level 0's count) and the counted
// areas alike: coefficient of variation <= 0.5, or <= 1.2 x level 0's where
// the wall's own windows differ more (a shop front with its upper windows),
// so that level 0 is always countable.
// Deterministic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "abstraction/categories.h"
#include "lod/metrics.h"
#include "mesh/model.h"

namespace gf::lod {

struct CountGroup {
  std::string part_class;                   // e.g. "window"
  std::vector<std::uint32_t> elements;      // level 0's parts, by index
  Vec3 normal{0, 0, 1};                     // outward, unit
  ViewSet view;                             // one direction: -normal
  std::vector<std::array<double, 2>> hull;  // projected level-0 parts' convex hull, pixels (x = column, y = row)
  int count0 = 0;                           // level 0's count
  double median_area0 = 0;                  // level 0's median component area, pixels
  double cv0 = 0;                           // level 0's coefficient of variation of the counted areas
};

struct Count {
  int count = 0;
  double cv = 0;  // of the counted components' areas (0 for fewer than two)
  bool countable = false;
};

// The groups of `level0` whose parts are of `part_class`; level 0's count
// filled in. Empty when no part has that class.
std::vector<CountGroup> count_groups(const mesh::Model& level0, const abstraction::CategoryRules& rules,
                                     const std::string& part_class = "window");

Count count_in(const mesh::Model& model, const CountGroup& group, const abstraction::CategoryRules& rules);

}  // namespace gf::lod
