#include "growth/shape_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gf::growth {

ShapeStats shape_stats(const Skeleton& sk) {
  ShapeStats st;
  const std::size_t n = sk.size();
  if (n == 0) return st;
  st.internodes = n - 1;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  Vec3 sum;
  for (std::size_t i = 0; i < n; ++i) {
    st.height = std::max(st.height, sk.position[i].z - sk.base.z);
    if (!sk.leaf[i]) continue;
    ++st.tips;
    sum = sum + sk.position[i];
    xmin = std::min(xmin, sk.position[i].x), xmax = std::max(xmax, sk.position[i].x);
    ymin = std::min(ymin, sk.position[i].y), ymax = std::max(ymax, sk.position[i].y);
  }
  if (st.tips > 0) {
    st.crown_centroid = sum * (1.0 / static_cast<double>(st.tips));
    st.width_x = xmax - xmin;
    st.width_y = ymax - ymin;
    st.width = 0.5 * (st.width_x + st.width_y);
  }
  st.height_width = st.width > 0.0 ? st.height / st.width : 0.0;

  // Children per node (parents precede children).
  std::vector<std::size_t> first(n + 1, 0), kids(n);
  for (std::size_t i = 1; i < n; ++i) ++first[static_cast<std::size_t>(sk.parent[i]) + 1];
  for (std::size_t i = 1; i <= n; ++i) first[i] += first[i - 1];
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (std::size_t i = 1; i < n; ++i) kids[fill[static_cast<std::size_t>(sk.parent[i])]++] = i;
  double angle_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (first[i + 1] - first[i] < 2) continue;
    const Vec3 axis =
        i == 0 ? Vec3{0, 0, 1} : normalized(sk.position[i] - sk.position[static_cast<std::size_t>(sk.parent[i])]);
    std::size_t main = first[i];
    double best = -2.0;
    for (std::size_t c = first[i]; c < first[i + 1]; ++c) {
      const double d = dot(axis, normalized(sk.position[kids[c]] - sk.position[i]));
      if (d > best) best = d, main = c;
    }
    for (std::size_t c = first[i]; c < first[i + 1]; ++c) {
      if (c == main) continue;
      const double d = std::clamp(dot(axis, normalized(sk.position[kids[c]] - sk.position[i])), -1.0, 1.0);
      angle_sum += std::acos(d) * 180.0 / 3.14159265358979323846;
      ++st.branch_points;
    }
  }
  st.mean_branch_angle = st.branch_points > 0 ? angle_sum / static_cast<double>(st.branch_points) : 0.0;
  return st;
}

std::size_t tips_toward(const Skeleton& sk, Vec3 direction) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < sk.size(); ++i) {
    if (!sk.leaf[i]) continue;
    const double dx = sk.position[i].x - sk.base.x, dy = sk.position[i].y - sk.base.y;
    if (dx * dx + dy * dy < 1e-4) continue;
    if (dx * direction.x + dy * direction.y > 0.0) ++count;
  }
  return count;
}

}  // namespace gf::growth
