// Principal axes of point sets, and the small symmetric eigen-solver behind
// them and behind mesh::describe.
#pragma once

#include <array>
#include <vector>

#include "mesh/model.h"

namespace gf::mesh {

using Mat3 = std::array<std::array<double, 3>, 3>;

// Cyclic Jacobi for a symmetric 3x3 matrix: eigenvalues in `w`, eigenvectors
// in the columns of `v` (unsorted). Exact enough for PCA (off-diagonal below
// 1e-12 relative) and never iterates unbounded.
void symmetric_eigen3(Mat3 a, Vec3& w, Mat3& v);

struct PointPca {
  Vec3 mean{0, 0, 0};
  std::array<Vec3, 3> axes{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};  // unit, right-handed, by decreasing spread
  Vec3 sigma{0, 0, 0};                                                    // standard deviation along each axis, metres
};

// PCA of the points as given (each counts once). Empty input: the defaults.
PointPca point_pca(const std::vector<Vec3>& points);

}  // namespace gf::mesh
