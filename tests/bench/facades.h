// Synthetic facades for the benchmarks (gestalt_bench, abstract_bench):
// walls side by side, each with a 10 x 6 grid of windows (boxes 0.1 m deep)
// on its front face; every element a box of 12 triangles. Metres, z up.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "mesh/model.h"

namespace gf::bench {

inline void add_box(mesh::Model& m, const std::string& name, mesh::Vec3 lo, mesh::Vec3 hi) {
  mesh::Element e;
  e.id = static_cast<std::uint32_t>(m.elements.size());
  e.name = name;
  for (int k = 0; k < 8; ++k)
    e.positions.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  e.triangles = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  m.elements.push_back(std::move(e));
}

// Facades side by side until the model has `elements` elements: a wall
// each, with a grid of windows in front.
inline mesh::Model facades(int elements) {
  mesh::Model m;
  const int cols = 10, rows = 6;
  for (int f = 0; static_cast<int>(m.elements.size()) < elements; ++f) {
    const double x0 = f * 25.0;
    add_box(m, "wall-" + std::to_string(f), {x0, 0, 0}, {x0 + 22, 0.3, 20});
    for (int j = 0; j < rows && static_cast<int>(m.elements.size()) < elements; ++j)
      for (int i = 0; i < cols && static_cast<int>(m.elements.size()) < elements; ++i)
        add_box(m, "window-" + std::to_string(f) + "-" + std::to_string(j) + "-" + std::to_string(i),
                {x0 + 1 + 2.1 * i, -0.1, 1 + 3.1 * j}, {x0 + 2.2 + 2.1 * i, 0.0, 2.6 + 3.1 * j});
  }
  return m;
}

}  // namespace gf::bench
