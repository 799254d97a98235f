// gestalt grouping benchmark (run by scripts/bench; not a test): time of
// the grouping stages against element count on synthetic facades (walls
// with window grids, 12 triangles per box), 256 surface samples per
// element, k = 6. The thesis took 2.8 s for 1,396 segments (Table 3.2, i7
// 3.2 GHz); the aim here is under 1 s for 1,400 elements and under 20 s for
// 10,000 on 2 cores.
#include <chrono>
#include <cstdio>

#include "core/rng.h"
#include "gestalt/candidates.h"
#include "gestalt/proximity.h"
#include "mesh/descriptors.h"

using namespace gf;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void add_box(mesh::Model& m, const std::string& name, mesh::Vec3 lo, mesh::Vec3 hi) {
  mesh::Element e;
  e.id = static_cast<std::uint32_t>(m.elements.size());
  e.name = name;
  for (int k = 0; k < 8; ++k) e.positions.push_back({k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  e.triangles = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  m.elements.push_back(std::move(e));
}

// Facades side by side: a wall each, with a grid of windows in front.
mesh::Model facades(int elements) {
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

}  // namespace

int main() {
  for (int n : {754, 1400, 10000}) {
    const mesh::Model model = facades(n);
    const auto t0 = std::chrono::steady_clock::now();
    Rng rng(1);
    const std::vector<mesh::Descriptor> d = mesh::describe_all(model, rng);
    const double t_desc = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const auto edges = gestalt::proximity_graph(model, d, gestalt::ProximityOptions{}, rng);
    const double t_graph = seconds_since(t1);
    const auto t2 = std::chrono::steady_clock::now();
    const auto groups = gestalt::candidate_groups(model, d, edges, gestalt::CandidateOptions{});
    const double t_cand = seconds_since(t2);
    std::printf("grouping      %5zu elements: descriptors %.3f s, proximity graph %.3f s (%zu edges), candidates %.3f s "
                "(%zu groups); total %.3f s\n",
                model.elements.size(), t_desc, t_graph, edges.size(), t_cand, groups.size(), t_desc + t_graph + t_cand);
  }
  return 0;
}
