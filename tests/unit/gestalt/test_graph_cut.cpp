#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "core/error.h"
#include "core/rng.h"
#include "gestalt/graph_cut.h"

namespace {

using gf::gestalt::LabelingOptions;
using gf::gestalt::LabelingProblem;
using Labels = std::vector<std::uint32_t>;

constexpr double kInf = std::numeric_limits<double>::infinity();

LabelingProblem random_problem(gf::Rng& rng, std::size_t sites, std::size_t labels, double edge_chance,
                               bool label_costs) {
  std::vector<double> data;
  for (std::size_t i = 0; i < sites * labels; ++i) data.push_back(rng.uniform());
  LabelingProblem pb = LabelingProblem::from_dense(sites, labels, data);
  for (std::uint32_t p = 0; p < sites; ++p)
    for (std::uint32_t q = p + 1; q < sites; ++q)
      if (rng.chance(edge_chance)) pb.edges.push_back({p, q, rng.uniform(0.0, 0.6)});
  if (label_costs)
    for (std::size_t l = 0; l < labels; ++l) pb.label_cost.push_back(rng.uniform(0.0, 1.5));
  return pb;
}

// Calls visit(labels) for every labeling of the problem (labels^sites of them).
template <class Visit>
void for_each_labeling(const LabelingProblem& pb, Visit visit) {
  Labels f(pb.sites, 0);
  while (true) {
    visit(f);
    std::size_t p = 0;
    while (p < pb.sites && ++f[p] == pb.labels) f[p++] = 0;
    if (p == pb.sites) return;
  }
}

double brute_force_optimum(const LabelingProblem& pb) {
  double best = kInf;
  for_each_labeling(pb, [&](const Labels& f) { best = std::min(best, gf::gestalt::energy(pb, f)); });
  return best;
}

// The least energy over all expansion moves of f for alpha (2^k of them).
double brute_force_move(const LabelingProblem& pb, const Labels& f, std::uint32_t alpha) {
  std::vector<std::size_t> free;
  for (std::size_t p = 0; p < pb.sites; ++p)
    if (f[p] != alpha) free.push_back(p);
  double best = kInf;
  for (std::uint64_t mask = 0; mask < (1ull << free.size()); ++mask) {
    Labels g = f;
    for (std::size_t i = 0; i < free.size(); ++i)
      if (mask >> i & 1) g[free[i]] = alpha;
    best = std::min(best, gf::gestalt::energy(pb, g));
  }
  return best;
}

std::size_t used_labels(const Labels& f) { return std::set<std::uint32_t>(f.begin(), f.end()).size(); }

TEST(GraphCut, EnergyPartsAddUp) {
  gf::Rng rng(7);
  const LabelingProblem pb = random_problem(rng, 6, 3, 0.5, true);
  const Labels f = {0, 1, 1, 2, 0, 0};
  double data = 0, smooth = 0, label = 0;
  const double e = gf::gestalt::energy(pb, f, &data, &smooth, &label);
  double want_data = 0, want_smooth = 0;
  for (std::size_t p = 0; p < 6; ++p) want_data += pb.cost(p, f[p]);
  for (const auto& edge : pb.edges) want_smooth += f[edge.p] != f[edge.q] ? edge.weight : 0.0;
  EXPECT_DOUBLE_EQ(data, want_data);
  EXPECT_DOUBLE_EQ(smooth, want_smooth);
  EXPECT_DOUBLE_EQ(label, pb.label_cost[0] + pb.label_cost[1] + pb.label_cost[2]);
  EXPECT_DOUBLE_EQ(e, data + smooth + label);

  const auto r = gf::gestalt::alpha_expansion(pb);
  EXPECT_DOUBLE_EQ(r.energy, r.data + r.smoothness + r.label_costs);
  EXPECT_DOUBLE_EQ(r.energy, gf::gestalt::energy(pb, r.label));
}

TEST(GraphCut, ForbiddenLabelHasInfiniteEnergy) {
  const LabelingProblem pb = LabelingProblem::from_dense(2, 2, {0.0, kInf, 1.0, 2.0}, {{0, 1, 0.5}});
  EXPECT_EQ(pb.costs(), 3u);  // the forbidden one is not stored
  EXPECT_EQ(pb.cost(0, 1), kInf);
  EXPECT_EQ(gf::gestalt::energy(pb, {1, 0}), kInf);
  EXPECT_DOUBLE_EQ(gf::gestalt::energy(pb, {0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(gf::gestalt::energy(pb, {0, 1}), 2.5);
}

// Each move is an exact minimum cut: compare with all 2^k moves, label costs
// (including h_alpha for an unused alpha) and forbidden labels included.
TEST(GraphCut, ExpansionMoveIsTheBestMove) {
  gf::Rng rng(11);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t sites = 2 + rng.below(6), labels = 2 + rng.below(3);
    LabelingProblem pb = random_problem(rng, sites, labels, 0.5, trial % 2 == 0);
    Labels f(sites);
    for (auto& l : f) l = static_cast<std::uint32_t>(rng.below(labels));
    if (trial % 3 == 0)  // forbid some labels a site does not hold now
      for (std::size_t p = 0; p < sites; ++p)
        for (std::uint32_t l = 0; l < labels; ++l)
          if (l != f[p] && rng.chance(0.2)) *pb.find_cost(p, l) = kInf;
    for (std::uint32_t alpha = 0; alpha < labels; ++alpha) {
      const Labels g = gf::gestalt::expansion_move(pb, f, alpha);
      const double before = gf::gestalt::energy(pb, f), after = gf::gestalt::energy(pb, g);
      const double best = brute_force_move(pb, f, alpha);
      EXPECT_NEAR(after, std::min(before, best), 1e-9) << "trial " << trial << " alpha " << alpha;
      for (std::size_t p = 0; p < sites; ++p) EXPECT_TRUE(g[p] == f[p] || g[p] == alpha);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

struct GapStats {
  int problems = 0, exact = 0;
  double worst_ratio = 1, sum_ratio = 0;
  void add(double e, double opt) {
    ++problems;
    const double ratio = opt > 0 ? e / opt : 1.0;
    exact += e <= opt + 1e-9;
    worst_ratio = std::max(worst_ratio, ratio);
    sum_ratio += ratio;
  }
  void print(const char* what) const {
    std::printf("[ stats    ] %s: %d problems, %d optimal (%.1f%%), mean E/E* %.4f, worst %.4f\n", what, problems,
                exact, 100.0 * exact / problems, sum_ratio / problems, worst_ratio);
  }
};

// BVZ 2001 Theorem 6.1: for Potts, a local minimum for expansion moves is
// within a factor 2 of the optimum.
TEST(AlphaExpansion, WithinPottsBoundOfBruteForce) {
  gf::Rng rng(2024);
  GapStats stats;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t sites = 2 + rng.below(6);  // 2..7
    const LabelingProblem pb = random_problem(rng, sites, 3, 0.6, false);
    const double opt = brute_force_optimum(pb);
    const auto r = gf::gestalt::alpha_expansion(pb);
    EXPECT_GE(r.energy, opt - 1e-9);
    EXPECT_LE(r.energy, 2 * opt + 1e-9) << "trial " << trial;
    stats.add(r.energy, opt);
  }
  stats.print("Potts, 2-7 sites x 3 labels");
  EXPECT_GE(stats.exact, stats.problems * 3 / 4);
}

// With label costs there is no factor-2 bound (Delong et al. 2012 give a
// weaker one); check that the result is a local minimum for every expansion
// and report how far it is from the optimum.
TEST(AlphaExpansion, LabelCostsLocalMinimumNearBruteForce) {
  gf::Rng rng(99);
  GapStats stats;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t sites = 2 + rng.below(6);
    const LabelingProblem pb = random_problem(rng, sites, 3, 0.6, true);
    const double opt = brute_force_optimum(pb);
    const auto r = gf::gestalt::alpha_expansion(pb);
    EXPECT_GE(r.energy, opt - 1e-9);
    for (std::uint32_t alpha = 0; alpha < 3; ++alpha)
      EXPECT_GE(brute_force_move(pb, r.label, alpha), r.energy - 1e-9) << "trial " << trial;
    stats.add(r.energy, opt);
  }
  stats.print("Potts + label costs, 2-7 sites x 3 labels");
  EXPECT_GE(stats.exact, stats.problems / 2);
}

TEST(AlphaExpansion, LabelCostsMakeSitesShareALabel) {
  constexpr std::size_t n = 6;
  std::vector<double> data;
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t l = 0; l < n; ++l) data.push_back(p == l ? 0.0 : 1.0);
  LabelingProblem pb = LabelingProblem::from_dense(n, n, data);
  const auto free = gf::gestalt::alpha_expansion(pb);
  EXPECT_EQ(used_labels(free.label), n);
  EXPECT_DOUBLE_EQ(free.energy, 0.0);

  pb.label_cost.assign(n, 10.0);
  const auto costly = gf::gestalt::alpha_expansion(pb);
  EXPECT_EQ(used_labels(costly.label), 1u);
  EXPECT_DOUBLE_EQ(costly.energy, (n - 1) * 1.0 + 10.0);
  EXPECT_DOUBLE_EQ(costly.label_costs, 10.0);
}

TEST(AlphaExpansion, StrongSmoothnessChainGetsOneLabel) {
  gf::Rng rng(5);
  constexpr std::size_t n = 20, labels = 4;
  LabelingProblem pb = random_problem(rng, n, labels, 0.0, false);
  for (std::uint32_t p = 0; p + 1 < n; ++p) pb.edges.push_back({p, p + 1, 30.0});  // > any data difference
  const auto r = gf::gestalt::alpha_expansion(pb);
  ASSERT_EQ(used_labels(r.label), 1u);
  std::uint32_t best = 0;
  double best_sum = kInf;
  for (std::uint32_t l = 0; l < labels; ++l) {
    double sum = 0;
    for (std::size_t p = 0; p < n; ++p) sum += pb.cost(p, l);
    if (sum < best_sum) best_sum = sum, best = l;
  }
  EXPECT_EQ(r.label[0], best);
  EXPECT_NEAR(r.energy, best_sum, 1e-12);
  LabelingProblem no_edges = pb;
  no_edges.edges.clear();
  EXPECT_GT(used_labels(gf::gestalt::alpha_expansion(no_edges).label), 1u);
}

LabelingProblem grid_problem(std::uint64_t seed, std::size_t rows, std::size_t cols, std::size_t labels) {
  gf::Rng rng(seed);
  LabelingProblem pb = random_problem(rng, rows * cols, labels, 0.0, true);
  for (std::uint32_t r = 0; r < rows; ++r)
    for (std::uint32_t c = 0; c < cols; ++c) {
      const std::uint32_t p = r * static_cast<std::uint32_t>(cols) + c;
      if (c + 1 < cols) pb.edges.push_back({p, p + 1, rng.uniform(0.1, 0.4)});
      if (r + 1 < rows) pb.edges.push_back({p, p + static_cast<std::uint32_t>(cols), rng.uniform(0.1, 0.4)});
    }
  for (double& h : pb.label_cost) h *= 2;
  return pb;
}

TEST(AlphaExpansion, Deterministic) {
  const LabelingProblem pb = grid_problem(31, 8, 10, 12);
  const auto a = gf::gestalt::alpha_expansion(pb);
  const auto b = gf::gestalt::alpha_expansion(pb);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_EQ(a.sweeps, b.sweeps);
}

TEST(AlphaExpansion, NeverPicksAForbiddenLabel) {
  gf::Rng rng(77);
  for (int trial = 0; trial < 50; ++trial) {
    LabelingProblem pb = random_problem(rng, 12, 5, 0.3, trial % 2 == 0);
    for (std::size_t p = 0; p < pb.sites; ++p) {
      const auto keep = rng.below(pb.labels);  // one allowed label at least
      for (std::size_t l = 0; l < pb.labels; ++l)
        if (l != keep && rng.chance(0.5)) *pb.find_cost(p, static_cast<std::uint32_t>(l)) = kInf;
    }
    LabelingOptions options;
    if (trial % 3 == 0) options.initial.assign(pb.sites, 0);  // may start on forbidden labels
    const auto r = gf::gestalt::alpha_expansion(pb, options);
    EXPECT_TRUE(std::isfinite(r.energy)) << "trial " << trial;
    for (std::size_t p = 0; p < pb.sites; ++p) EXPECT_NE(pb.cost(p, r.label[p]), kInf);
  }
}

TEST(AlphaExpansion, HonoursInitialAndSweepLimit) {
  const LabelingProblem pb = grid_problem(3, 4, 5, 6);
  LabelingOptions options;
  options.initial.assign(pb.sites, 2);
  options.max_sweeps = 0;
  const auto r = gf::gestalt::alpha_expansion(pb, options);
  EXPECT_EQ(r.label, options.initial);
  EXPECT_EQ(r.sweeps, 0);
  options.max_sweeps = 20;
  EXPECT_LT(gf::gestalt::alpha_expansion(pb, options).energy, r.energy);
}

TEST(AlphaExpansion, RejectsMalformedInput) {
  const LabelingProblem pb = LabelingProblem::from_dense(2, 2, {0, 1, 1, 0}, {{0, 1, 1.0}});
  EXPECT_NO_THROW(gf::gestalt::alpha_expansion(pb));
  EXPECT_THROW(LabelingProblem::from_dense(2, 2, {0, 1, 1}), gf::InputError);
  auto bad = pb;
  bad.row_costs.pop_back();
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  bad.row_begin.pop_back();
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  bad.row_begin[1] = 5;  // row_begin not increasing
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  std::swap(bad.row_labels[0], bad.row_labels[1]);  // a row not increasing
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  bad.row_labels[3] = 2;  // no label 2
  EXPECT_THROW(gf::gestalt::energy(bad, {0, 0}), gf::InputError);
  bad = pb;
  bad.edges[0].q = 5;
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  bad.edges[0].weight = -1;
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  bad.label_cost = {1.0};
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  bad.row_costs[0] = std::nan("");
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  bad = pb;
  bad.row_costs[0] = -kInf;
  EXPECT_THROW(gf::gestalt::alpha_expansion(bad), gf::InputError);
  LabelingOptions options;
  options.initial = {0, 7};
  EXPECT_THROW(gf::gestalt::alpha_expansion(pb, options), gf::InputError);
}

// Thesis Fig. 3.7 in miniature, with eq. 3.8's weighting: the same six
// elements form a front-layer group (well visible: A and tau high) and an
// interior group (A and tau low); each element also has its singleton label.
// Data (1 - A) D, label costs (1 - tau) h: the visible group must win, and
// swapping the visibilities must swap the winner.
LabelingProblem fig37_problem(double a_front, double tau_front, double a_interior, double tau_interior) {
  constexpr std::size_t n = 6;
  constexpr double fit = 0.3, singleton_fit = 0.5, group_h = 1.0, singleton_h = 0.5, element_a = 0.5;
  std::vector<double> data;  // labels: 0 interior group, 1 front group, 2 + p singleton of p
  for (std::size_t p = 0; p < n; ++p) {
    data.push_back((1 - a_interior) * fit);
    data.push_back((1 - a_front) * fit);
    for (std::size_t s = 0; s < n; ++s) data.push_back(s == p ? (1 - element_a) * singleton_fit : kInf);
  }
  LabelingProblem pb = LabelingProblem::from_dense(n, 2 + n, data);
  for (std::uint32_t p = 0; p + 1 < n; ++p) pb.edges.push_back({p, p + 1, 0.05});
  pb.label_cost = {(1 - tau_interior) * group_h, (1 - tau_front) * group_h};
  for (std::size_t s = 0; s < n; ++s) pb.label_cost.push_back((1 - element_a) * singleton_h);
  return pb;
}

TEST(AlphaExpansion, VisibleGroupWinsFig37) {
  LabelingOptions start_interior;
  start_interior.initial.assign(6, 0);
  const auto r = gf::gestalt::alpha_expansion(fig37_problem(0.9, 0.8, 0.2, 0.1), start_interior);
  for (std::uint32_t l : r.label) EXPECT_EQ(l, 1u);
  EXPECT_NEAR(r.energy, 6 * 0.1 * 0.3 + 0.2, 1e-12);

  LabelingOptions start_front;
  start_front.initial.assign(6, 1);
  const auto swapped = gf::gestalt::alpha_expansion(fig37_problem(0.2, 0.1, 0.9, 0.8), start_front);
  for (std::uint32_t l : swapped.label) EXPECT_EQ(l, 0u);
}

TEST(AlphaExpansion, Grid200Sites30LabelsRuns) {
  const LabelingProblem pb = grid_problem(2025, 10, 20, 30);
  const double start = gf::gestalt::energy(pb, gf::gestalt::alpha_expansion(pb, {0, {}}).label);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = gf::gestalt::alpha_expansion(pb);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ timing   ] 200 sites x 30 labels, %zu edges: %.1f ms, %d sweeps, E %.4f -> %.4f, %zu labels used\n",
              pb.edges.size(), ms, r.sweeps, start, r.energy, used_labels(r.label));
  EXPECT_LT(r.energy, start);
  ASSERT_LT(r.sweeps, 20);  // converged, so no expansion improves the result
  for (std::uint32_t alpha = 0; alpha < pb.labels; ++alpha)
    EXPECT_EQ(gf::gestalt::expansion_move(pb, r.label, alpha), r.label) << "alpha " << alpha;
}

}  // namespace
