// Test shapes for the gestalt unit tests.
#pragma once

#include <cstdint>

#include "mesh/model.h"

namespace gestalt_test {

// Box [lo, lo + size] as 12 outward triangles, vertex k at lo + size * (k&1, k>>1&1, k>>2&1).
inline gf::mesh::Element box(gf::mesh::Vec3 lo, gf::mesh::Vec3 size) {
  constexpr int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  gf::mesh::Element e;
  for (int k = 0; k < 8; ++k)
    e.positions.push_back({lo[0] + size[0] * (k & 1), lo[1] + size[1] * (k >> 1 & 1), lo[2] + size[2] * (k >> 2 & 1)});
  for (const auto& q : quads)
    for (int t : {q[0], q[1], q[2], q[0], q[2], q[3]}) e.triangles.push_back(static_cast<std::uint32_t>(t));
  return e;
}

}  // namespace gestalt_test
