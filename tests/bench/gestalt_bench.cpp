// gestalt grouping benchmark (run by scripts/bench; not a test): time of
// the grouping stages against element count on synthetic facades (walls
// with window grids, 12 triangles per box), 256 surface samples per
// element, k = 6. The thesis took 2.8 s for 1,396 segments (Table 3.2, i7
// 3.2 GHz); the aim here is under 1 s for 1,400 elements and under 20 s for
// 10,000 on 2 cores.
#include <chrono>
#include <cstdio>

#include "core/rng.h"
#include "facades.h"
#include "gestalt/candidates.h"
#include "gestalt/proximity.h"
#include "mesh/descriptors.h"

using namespace gf;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main() {
  for (int n : {754, 1400, 10000}) {
    const mesh::Model model = bench::facades(n);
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
