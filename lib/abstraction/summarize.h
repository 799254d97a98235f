// Visual summarization (thesis 3.5.1): a regular group of n elements along
// one lattice direction becomes k exemplars that keep the group's extent.
//
// With spacing s (the lattice step), member length L along the direction
// (the mean of the members' vertex extents) and extent E = (n - 1) s + L,
// the exemplars are spaced s' = E / (k - 1 + L / s) and scaled to
// L' = s' L / s, so that (k - 1) s' + L' = E: the first exemplar starts where
// the group started and the last ends where it ended. Each exemplar is a copy
// of the member of its lattice line nearest its place, scaled by s'/s about
// its centroid along its principal axis nearest the direction (the
// projection of the direction into the plane of two axes whose spreads are
// within 10 % of each other, where PCA cannot tell them apart: a square
// window), then moved along the direction only.
//
// A 2D lattice is summarized line by line: direction `columns` keeps the
// rows and turns each row's columns into k (4 x 5 windows -> 4 x k);
// `rows` keeps the columns. Every line uses the extent of the whole group,
// so the exemplars of all lines stand in columns again. `automatic` takes
// the direction with more lattice cells (columns on ties).
//
// k = max(2, round(n (1 - a))), a = strength (1 - tau-bar / 2): more
// occlusion, fewer exemplars (summary_count).
//
// Bad input (InputError): a group without cells or steps, a direction with
// no step (rows of a path), k < 1 or k >= n.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/model.h"

namespace gf::abstraction {

using Vec3 = mesh::Vec3;

enum class SummaryDirection { automatic, rows, columns };

struct Lattice {
  std::vector<std::uint32_t> order;       // member ids, row-major
  std::vector<std::array<int, 2>> cells;  // [row, column] per member of `order`
  Vec3 step_u{0, 0, 0}, step_v{0, 0, 0};  // metres; step_v zero for a path
  int rows = 0, columns = 0;
};

struct Exemplar {
  mesh::Element element;  // the scaled, moved copy (name and id of its source)
  std::uint32_t source = 0;
  int line = 0, index = 0;  // lattice line (row or column) and place in it
};

struct SummaryResult {
  std::vector<Exemplar> exemplars;  // line by line, along the direction
  SummaryDirection direction = SummaryDirection::columns;
  int n = 0, k = 0;                            // cells along the direction, exemplars per line
  double spacing = 0, length = 0, extent = 0;  // s, L, E (metres)
  double new_spacing = 0, new_length = 0;      // s', L'
  double scale = 1;                            // s' / s
  double max_axis_angle_deg = 0;               // largest angle between a scaled axis and the direction
};

int summary_count(int n, double strength, double dominance);

// `k` exemplars per line along `direction` (automatic resolved as above).
SummaryResult summarize(const mesh::Model& model, const Lattice& lattice, SummaryDirection direction, int k);

// The direction `automatic` resolves to for this lattice (a path: along
// itself, whatever was asked).
SummaryDirection resolve_direction(const Lattice& lattice, SummaryDirection direction);

struct LatticeAxis {
  SummaryDirection direction = SummaryDirection::columns;  // resolved
  bool along_columns = true;                               // places are columns (cells[1]); else rows (cells[0])
  Vec3 step{0, 0, 0};                                      // the lattice step along the places, metres
  int cells = 0;                                           // n: places from the lowest to the highest one taken
};
LatticeAxis lattice_axis(const Lattice& lattice, SummaryDirection direction);

const char* summary_direction_name(SummaryDirection d);  // "auto", "rows", "columns"

}  // namespace gf::abstraction
