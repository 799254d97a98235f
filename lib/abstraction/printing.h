// 3D printing (thesis 3.7.1, 1.1): how thin the parts of a model are at a
// print scale, and a watertight wrap of the whole for the printer.
//
// - Thickness of a part: the 5th percentile of inward ray lengths. From up
//   to 256 points spread over its surface (area-weighted, from the seed), a
//   ray runs against the triangle's normal to the next surface of the same
//   part (Embree, through gestalt/visibility.h's ElementScene). Rays that
//   leave the part (an open sheet, a one-sided LoD3 polygon) count as 0: a
//   sheet has no thickness a printer can make. Parts wound inwards are
//   measured both ways and the longer reading kept.
// - Print scale 1:N and a minimum feature of F millimetres on the print is
//   F / 1000 x N metres in the model.
// - watertight(): CGAL's alpha wrap of every triangle of the model with
//   alpha = the minimum feature (else 1/200 of the model's box diagonal)
//   and offset = half of it, so that any sheet becomes a solid at least as
//   thick as the minimum; a minimum under 1/2000 of the model's diagonal
//   throws InputError (the wrap would not fit in memory). check_print() says whether a mesh may be sent to
//   the printer: closed, 2-manifold, outward, free of self-intersections,
//   volume > 0 and thickness >= 0.9 x the minimum.
// Deterministic.
#pragma once

#include <cstdint>
#include <string>

#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "mesh/model.h"

namespace gf::abstraction {

// p5 of the inward ray lengths, metres (0 for a sheet or an empty part).
double part_thickness(const mesh::Element& part, std::uint64_t seed = 1);

// Model metres of a print feature: `millimetres` on a 1:`scale` print.
inline double model_length(double millimetres, double scale) { return millimetres / 1000.0 * scale; }

struct Watertight {
  TriangleMesh mesh;
  double alpha = 0, offset = 0;  // metres
};

// min_feature <= 0: alpha = 1/200 of the model's box diagonal.
Watertight watertight(const mesh::Model& model, double min_feature);

struct PrintCheck {
  MeshCheck mesh;
  double thickness = 0;    // part_thickness of the whole, metres
  double min_feature = 0;  // metres (0 = no thickness demand)
  bool passed = false;
  std::string failure;  // the first check that failed, in words; empty when passed
};

PrintCheck check_print(const TriangleMesh& mesh, double min_feature);

// Makes one part at least `min_feature` thick (thesis 3.7.1), and says how:
// - "extruded": a sheet (its vertices on one plane within 1 cm) becomes a
//   slab: the sheet, a copy `min_feature` behind it (away from `front`'s
//   outside) and walls along its boundary edges; closed where the sheet was
//   a manifold with boundary;
// - "scaled": a thin solid is stretched along its thinnest principal axis
//   about its centroid, by at most 3;
// - "wrapped": anything else (or a solid that would need more than 3) is
//   replaced by its alpha wrap, alpha = max(min_feature, 1/20 of its
//   diagonal), offset min_feature (its rounded rim is thick enough too);
// - "": it was thick enough already.
std::string thicken(mesh::Element& part, double min_feature, const FrontOf& front);

}  // namespace gf::abstraction
