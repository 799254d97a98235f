// Private to lod/baseline: the one indexed mesh both decimators work on, and
// the way back to elements. Defined in adapters/meshopt_baseline.cpp (which
// holds `decimate`); openmesh_baseline.cpp defines decimate_openmesh.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lod/baseline.h"
#include "mesh/model.h"

namespace gf::lod::detail {

// Every element welded (mesh::weld) and appended; vertices of different
// elements are never merged. Global vertex g belongs to welded[source[g]]
// as its vertex g - first_vertex[source[g]].
struct Concatenation {
  std::vector<mesh::Element> welded;        // one per input element, in order
  std::vector<std::uint32_t> first_vertex;  // per element: its first global vertex
  std::vector<std::uint32_t> source;        // per global vertex: its element's position in `welded`
  std::vector<mesh::Vec3> centred;          // per global vertex: metres, minus the model's box centre
  std::vector<std::uint32_t> indices;       // 3 global vertices per triangle
  std::size_t weld_dropped = 0;             // triangles the weld made degenerate
};

// Throws InputError when the vertices do not fit 32-bit indices.
Concatenation concatenate(const mesh::Model& model);

// The triangles in `indices` (global vertices, 3 per triangle) back into
// elements: each triangle goes to its first vertex's element; ids, names,
// labels and materials are the source element's, vertices are compacted in
// order of first use with the welded input's double positions, and elements
// without triangles are left out. `dropped` is added to the input's
// dropped_degenerate together with the weld's.
BaselineResult split_elements(const mesh::Model& model, const Concatenation& c,
                              const std::vector<std::uint32_t>& indices, std::string method, std::size_t dropped = 0);

BaselineResult decimate_openmesh(const mesh::Model& model, std::size_t target_triangles);

}  // namespace gf::lod::detail
