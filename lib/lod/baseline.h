// The plain-decimation baseline lod-chain measures itself against: the
// whole model welded per element and decimated as one mesh to a triangle
// count.
//
// - meshopt (lib/adapters/meshopt_baseline.cpp, meshoptimizer 0.18):
//   meshopt_simplify with no error limit (target_error 1) to the count;
//   where it stalls above 1.05 x the count, meshopt_simplifySloppy takes over
//   from the original indices. 0.18 has neither attribute-aware
//   simplification nor component pruning.
// - openmesh (lib/adapters/openmesh_baseline.cpp): OpenMesh's Decimater
//   with ModQuadric and ModNormalFlipping, collapsing to the count.
//   Positions go to both as float/double relative to the model's box centre.
// Output: one element per source element that kept triangles (id, name,
// label and material of its source), so the metrics and labels still apply;
// vertices are the welded input's (doubles, never moved; compacted per
// element). A triangle belongs to its first vertex's element (sloppy
// clustering can join elements). Deterministic.
// A target at or above the input's triangle count returns the input as it is
// (not welded). Neither method promises the count: sloppy may undershoot it,
// and the Decimater never removes a part's last triangle (99 separate quads
// stay 99 triangles). Model::dropped_degenerate adds the faces the weld made
// degenerate and, for openmesh, the faces its halfedge structure rejects
// (complex edges of a non-manifold element); those are left out.
#pragma once

#include <cstddef>
#include <string>

#include "mesh/model.h"

namespace gf::lod {

enum class BaselineMethod { meshopt, openmesh };

struct BaselineResult {
  mesh::Model model;
  std::string method;         // "meshopt_simplify", "meshopt_simplifySloppy", "openmesh_decimater"
  std::size_t triangles = 0;  // reached
};

BaselineResult decimate(const mesh::Model& model, std::size_t target_triangles, BaselineMethod method);

}  // namespace gf::lod
