// abstraction benchmark (run by scripts/bench; not a test): the time of the
// `abstract` tool's operators on the final groups of three models, grouped
// in memory (gestalt/grouping.h, default options): the 1,400-element
// synthetic facade (facades.h), Ingolstadt LoD3 building 4018115 (z up) and
// the IFC duplex (y up) from the shared data (GF_SHARED_DATA, else
// <source>/../shared/data; a missing file is skipped with a line saying so).
//
// Per operator, over every final group it applies to: box, obb, hull, wrap
// (gather_members + embrace; wrap up to 5,000 member triangles), summary
// (regularity groups with >= 3 cells along their direction, k = max(2, n/2))
// and relief (base_shape of groups with planarity <= 0.1). Then one user
// interaction: abstract_model with default options, and the graph cut
// followed by it. Times are nearest-rank p50/p95 over repeated sweeps of
// the calls: until they total >= 0.3 s, at least 20 and at most 200, but no
// more than 8 s per measurement (the line says how many calls it left
// unreached), since the wrap of one small thin group can take seconds.
//
// Aims on 2 cores: box, hull and summary p95 < 5 ms; relief < 50 ms; wrap
// < 250 ms up to 5k triangles; an interaction < 110 ms. The thesis took
// 4.7-216 ms per operation (Table 3.2, i7 3.2 GHz).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "abstraction/abstract.h"
#include "abstraction/embrace.h"
#include "abstraction/gestalt_groups.h"
#include "abstraction/members.h"
#include "abstraction/outside.h"
#include "abstraction/relief.h"
#include "abstraction/summarize.h"
#include "core/error.h"
#include "core/progress.h"
#include "facades.h"
#include "gestalt/candidates.h"
#include "gestalt/graph_cut.h"
#include "gestalt/grouping.h"
#include "mesh/read.h"

using namespace gf;
namespace ab = gf::abstraction;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Results go here so that no timed call can be optimised away.
volatile std::size_t g_sink = 0;

// Repeats: sweeps until they total >= 0.3 s, at least 20, at most 200; but
// a measurement stops when it has taken 8 s, so that the bench ends in about
// a minute on 2 cores: the wrap of one small thin group can take seconds.
constexpr double kMinTotalMs = 300, kBudgetMs = 8000;
constexpr int kMinRuns = 20, kMaxRuns = 200;

// One timed call: an operator on one group (member triangles), or an interaction.
struct Call {
  std::function<void()> run;
  std::size_t triangles = 0;
};

struct Timing {
  std::vector<double> ms;                               // every timed call, sorted
  int runs = 0;                                         // sweeps over the calls
  std::size_t measured = 0, failed = 0, unreached = 0;  // calls
  std::size_t largest = 0;                              // member triangles of the largest group measured
  std::string first_failure;
};

// Times every call once per sweep, sweeping by the rule above, so that each
// group gives the same number of samples and a slow group weighs as much as
// a fast one. A call that throws (an operator rejecting a group) is counted
// and left out; calls the budget leaves unreached in the first sweep are
// counted, and a sweep starts only if one more fits the budget. The first
// call runs once untimed: it pays one-time costs (allocation pools, CGAL's
// statics, cold caches) that a process pays once.
Timing time_calls(const std::vector<Call>& calls) {
  Timing t;
  if (calls.empty()) return t;
  try {
    calls.front().run();
  } catch (const Error&) {
    // counted in the first sweep
  }
  std::vector<const Call*> ok;
  double total = 0;
  for (const Call& c : calls) {
    if (total >= kBudgetMs) {
      ++t.unreached;
      continue;
    }
    const auto t0 = Clock::now();
    try {
      c.run();
    } catch (const Error& e) {
      if (t.failed++ == 0) t.first_failure = e.what();
      continue;
    }
    const double ms = ms_since(t0);
    t.ms.push_back(ms);
    total += ms;
    ok.push_back(&c);
    t.largest = std::max(t.largest, c.triangles);
  }
  t.measured = ok.size();
  t.runs = 1;
  double sweep = total;
  while (!ok.empty() && t.runs < kMaxRuns && (t.runs < kMinRuns || total < kMinTotalMs) && total + sweep <= kBudgetMs) {
    sweep = 0;
    for (const Call* c : ok) {
      const auto t0 = Clock::now();
      c->run();
      const double ms = ms_since(t0);
      t.ms.push_back(ms);
      sweep += ms;
    }
    total += sweep;
    ++t.runs;
  }
  std::sort(t.ms.begin(), t.ms.end());
  return t;
}

// Nearest rank: the smallest sample with at least p % of the samples at or below it.
double percentile(const std::vector<double>& sorted, double p) {
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

// 1076 -> "1,076".
std::string thousands(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

// One line: model, what, [group count,] p50, p95 and what else there is to say.
void print_timing(const std::string& model, const std::string& what, bool per_group, const Timing& t) {
  std::string note;
  const auto add = [&note](const std::string& s) { note += (note.empty() ? "" : ", ") + s; };
  if (per_group && t.measured > 0) add("largest " + thousands(t.largest) + " triangles");
  if (t.unreached > 0)
    add(std::to_string(t.unreached) + " more not reached in " + std::to_string(static_cast<int>(kBudgetMs / 1000)) +
        " s");
  if (t.failed > 0) add(std::to_string(t.failed) + " failed: " + t.first_failure);
  const std::string count = per_group ? "n=" + std::to_string(t.measured) : "";
  if (t.ms.empty()) {
    std::printf("%-12s%-18s%-7s  (none applies%s%s)\n", model.c_str(), what.c_str(), count.c_str(),
                note.empty() ? "" : "; ", note.c_str());
    return;
  }
  add(std::to_string(t.runs) + (t.runs == 1 ? " run" : " runs"));
  std::printf("%-12s%-18s%-7s  p50 %7.2f ms  p95 %7.2f ms  (%s)\n", model.c_str(), what.c_str(), count.c_str(),
              percentile(t.ms, 50), percentile(t.ms, 95), note.c_str());
}

void bench_model(const std::string& name, const mesh::Model& model) {
  Progress quiet;
  auto t0 = Clock::now();
  const gestalt::Grouping grouping = gestalt::group_model(model, gestalt::GroupingOptions{}, quiet);
  const double t_group = ms_since(t0);
  const std::vector<ab::Group> groups = ab::groups_of(grouping);
  std::size_t model_triangles = 0;
  for (const auto& e : model.elements) model_triangles += e.triangle_count();
  std::printf("%-12s%-18s%s elements, %s triangles, %zu final groups: %.3f s\n", name.c_str(), "grouping",
              thousands(model.elements.size()).c_str(), thousands(model_triangles).c_str(), groups.size(),
              t_group / 1000);

  t0 = Clock::now();
  const ab::FrontOf front = ab::sky_side(model);
  std::printf("%-12s%-18s%.2f ms\n", name.c_str(), "sky side", ms_since(t0));

  // Members gathered once here only to choose the groups an operator applies
  // to; the embrace timings gather them again, as abstract does.
  std::vector<ab::Members> members;
  for (const auto& g : groups) members.push_back(ab::gather_members(model, g.elements));

  const auto report = [&name](const char* what, const std::vector<Call>& calls, bool per_group) {
    print_timing(name, what, per_group, time_calls(calls));
  };

  for (const ab::EmbraceShape shape :
       {ab::EmbraceShape::box, ab::EmbraceShape::obb, ab::EmbraceShape::hull, ab::EmbraceShape::wrap}) {
    std::vector<Call> calls;
    for (std::size_t k = 0; k < groups.size(); ++k) {
      if (shape == ab::EmbraceShape::wrap && members[k].triangles > 5000) continue;
      const std::vector<std::uint32_t>& ids = groups[k].elements;
      calls.push_back({[&model, &front, &ids, shape] {
                         const ab::Members m = ab::gather_members(model, ids);
                         g_sink = g_sink + ab::embrace(model, m, shape, front).mesh.triangle_count();
                       },
                       members[k].triangles});
    }
    report(ab::embrace_shape_name(shape), calls, true);
  }

  std::vector<Call> summary;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    if (groups[k].type != "regularity") continue;
    const int n = ab::lattice_axis(groups[k].lattice, ab::SummaryDirection::automatic).cells;
    if (n < 3) continue;
    const ab::Lattice& lattice = groups[k].lattice;
    const int k_exemplars = std::max(2, n / 2);
    summary.push_back({[&model, &lattice, k_exemplars] {
                         const auto r = ab::summarize(model, lattice, ab::SummaryDirection::automatic, k_exemplars);
                         g_sink = g_sink + r.exemplars.size();
                       },
                       members[k].triangles});
  }
  report("summary", summary, true);

  std::vector<Call> relief;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    if (ab::planarity(members[k]) > 0.1) continue;
    const ab::Members& m = members[k];
    relief.push_back({[&model, &front, &m] { g_sink = g_sink + ab::base_shape(model, m, front).mesh.triangle_count(); },
                      m.triangles});
  }
  report("relief", relief, true);

  const auto abstract = [&model](const std::vector<ab::Group>& list) {
    g_sink = g_sink + ab::abstract_model(model, list, ab::AbstractOptions{}).model.elements.size();
  };
  report("interaction", {{[&] { abstract(groups); }}}, false);
  // A re-cut after the user changed data costs: here the same energy, so
  // the same labeling and groups, but the cut and final groups are paid.
  report("cut + operations", {{[&] {
           const gestalt::LabelingResult cut = gestalt::alpha_expansion(grouping.energy.problem);
           abstract([&] {
             const auto finals = gestalt::final_groups(grouping.energy, cut.label);
             return ab::groups_of(grouping, &finals);
           }());
         }}},
         false);
}

}  // namespace

int main() {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it is measured, also into a pipe
  std::printf(
      "abstraction: aim on 2 cores: box, hull and summary p95 < 5 ms; relief < 50 ms; wrap < 250 ms up to 5k "
      "triangles; an interaction < 110 ms (thesis Table 3.2: 4.7-216 ms per operation, i7 3.2 GHz)\n");
  const char* env = std::getenv("GF_SHARED_DATA");
  const std::filesystem::path shared =
      env && *env ? std::filesystem::path(env) : std::filesystem::path(GF_SOURCE_DIR) / ".." / "shared" / "data";
  struct Source {
    const char* name;
    std::filesystem::path path;
    mesh::Up up;
  };
  try {
    bench_model("facades", bench::facades(1400));
    for (const Source& s : {Source{"4018115", shared / "meshes/ingolstadt-lod3/4018115.obj", mesh::Up::z},
                            Source{"duplex", shared / "meshes/ifc-duplex/duplex.obj", mesh::Up::y}}) {
      if (!std::filesystem::exists(s.path)) {
        std::printf("%-12sskipped: %s not found\n", s.name, s.path.string().c_str());
        continue;
      }
      bench_model(s.name, mesh::read_model(s.path.string(), mesh::ElementMode::automatic, s.up));
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "abstract_bench: error: %s%s%s\n", e.where().c_str(), e.where().empty() ? "" : ": ", e.what());
    return 1;
  }
  return 0;
}
