// gestalt grouping benchmark (run by scripts/bench; not a test): time of
// the grouping stages against element count on synthetic facades (walls
// with window grids, 12 triangles per box), 256 surface samples per
// element, k = 6. The thesis took 2.8 s for 1,396 segments (Table 3.2, i7
// 3.2 GHz); the aim here is under 1 s for 1,400 elements and under 20 s for
// 10,000 on 2 cores.
//
// First the whole group_model (visibility included) on streets of the same
// facades, ~1,400, 10,000 and 50,000 elements, each in a fresh process so
// that its peak resident memory (getrusage ru_maxrss) is its own: time and
// peak so far after every stage. Aim: 50,000 elements under 2 GB and 60 s
// on 2 cores. They run first: ru_maxrss carries over fork and exec, so the
// parent must still be small. `gestalt_bench pipeline N...` runs only those
// sizes (in one process: each peak then includes the ones before).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/rng.h"
#include "facades.h"
#include "gestalt/candidates.h"
#include "gestalt/grouping.h"
#include "gestalt/proximity.h"
#include "mesh/descriptors.h"

using namespace gf;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

rusage usage() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u;
}
double peak_mib() { return static_cast<double>(usage().ru_maxrss) / 1024.0; }  // ru_maxrss is in KiB on Linux
// CPU time of this process (all threads, user + system), seconds.
double cpu_seconds() {
  const rusage u = usage();
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// One group_model run, reported stage by stage.
void pipeline(int elements) {
  const mesh::Model model = bench::facades(elements);
  std::printf("pipeline      %5zu elements (model %.0f MiB peak)\n", model.elements.size(), peak_mib());
  std::fflush(stdout);
  gestalt::GroupingOptions options;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  auto last = t0;
  double last_cpu = cpu0;
  options.stage_done = [&](const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    const double cpu = cpu_seconds();
    std::printf("  %-18s %8.3f s (cpu %8.3f s)   peak %7.0f MiB\n", stage,
                std::chrono::duration<double>(now - last).count(), cpu - last_cpu, peak_mib());
    std::fflush(stdout);
    last = now, last_cpu = cpu;
  };
  Progress quiet(ProgressMode::none);
  const gestalt::Grouping g = gestalt::group_model(model, options, quiet);
  std::size_t members = 0;
  for (const auto& c : g.candidates) members += c.elements.size();
  std::printf(
      "  %-18s %8.3f s (cpu %8.3f s)   peak %7.0f MiB; %zu edges, %zu candidates (%zu members), %zu sites, "
      "%zu labels, %zu costs, %d sweeps, %zu groups\n",
      "total", seconds_since(t0), cpu_seconds() - cpu0, peak_mib(), g.edges.size(), g.candidates.size(), members,
      g.energy.problem.sites, g.energy.problem.labels, g.energy.problem.costs(), g.labeling.sweeps, g.groups.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::string(argv[1]) == "pipeline") {
    for (int i = 2; i < argc; ++i) pipeline(std::atoi(argv[i]));
    return 0;
  }
  int status = 0;
  for (const char* n : {"1400", "10000", "50000"}) {
    const pid_t child = fork();
    if (child == 0) {
      execl("/proc/self/exe", argv[0], "pipeline", n, static_cast<char*>(nullptr));
      std::perror("gestalt_bench: exec");
      _exit(1);
    }
    int st = 0;
    if (child < 0 || waitpid(child, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
      std::printf("pipeline      %5s elements: failed\n", n);
      status = 1;
    }
  }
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
    std::printf(
        "grouping      %5zu elements: descriptors %.3f s, proximity graph %.3f s (%zu edges), candidates %.3f s "
        "(%zu groups); total %.3f s\n",
        model.elements.size(), t_desc, t_graph, edges.size(), t_cand, groups.size(), t_desc + t_graph + t_cand);
  }
  return status;
}
