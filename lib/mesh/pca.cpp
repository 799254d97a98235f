// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/pca.h"

#include <algorithm>
#include <cmath>

#include "mesh/vec3.h"

namespace gf::mesh {

void symmetric_eigen3(Mat3 a, Vec3& w, Mat3& v) {
  v = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off <= 1e-24 * diag) break;  // off-diagonal below 1e-12 relative
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // a = a * J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // a = J^T * a
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  w = {a[0][0], a[1][1], a[2][2]};
}

PointPca point_pca(const std::vector<Vec3>& points) {
  PointPca out;
  if (points.empty()) return out;
  const double n = static_cast<double>(points.size());
  for (const Vec3& p : points) out.mean = add(out.mean, scale(p, 1.0 / n));
  Mat3 cov{};
  for (const Vec3& p : points) {
    const Vec3 d = sub(p, out.mean);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cov[i][j] += d[i] * d[j] / n;
  }
  Vec3 w;
  Mat3 v;
  symmetric_eigen3(cov, w, v);
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int x, int y) { return w[x] > w[y] || (w[x] == w[y] && x < y); });
  for (int k = 0; k < 3; ++k) {
    out.axes[k] = {v[0][order[k]], v[1][order[k]], v[2][order[k]]};
    out.sigma[k] = std::sqrt(std::max(0.0, w[order[k]]));
  }
  out.axes[2] = cross(out.axes[0], out.axes[1]);
  return out;
}

}  // namespace gf::mesh
