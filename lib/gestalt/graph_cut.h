// Multi-label energy minimisation by alpha-expansion with label costs: the
// conflict-resolution step of gestalt-group (SPEC §3, eq. 3.8).
//
//   E(f) = sum_p D(p, f_p) + sum_{(p,q) in N} w_pq [f_p != f_q] + sum_l h_l [exists p: f_p = l]
//
// Each expansion move is solved exactly as one s-t minimum cut (Boykov,
// Veksler, Zabih 2001; Delong, Osokin, Isack, Boykov 2012). The result is a
// local minimum with respect to every expansion move; without label costs its
// energy is at most twice the optimum (Potts bound, BVZ 2001 Theorem 6.1).
// Units: whatever the caller's costs are in; all terms are added as they are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gf::gestalt {

struct LabelingProblem {
  std::size_t sites = 0, labels = 0;
  // Data costs D(p, l) in compressed rows, one row per site: site p may take
  // the labels row_labels[row_begin[p] .. row_begin[p + 1]) (strictly
  // increasing), at the costs row_costs[same range]. A label not listed at p,
  // or listed at +infinity, is not allowed there; a large finite value is just
  // a large cost. row_begin has sites + 1 entries, from 0 to row_labels.size()
  // (may be empty when there are no sites). Memory: the number of listed
  // costs, not sites x labels.
  std::vector<std::size_t> row_begin;
  std::vector<std::uint32_t> row_labels;
  std::vector<double> row_costs;
  struct Edge {
    std::uint32_t p, q;
    double weight;  // Potts weight w_pq >= 0, finite
  };
  std::vector<Edge> edges;  // neighbours; p != q; a pair listed twice counts twice
  // h_l >= 0 and finite, paid once if any site uses l. Empty = no label costs.
  std::vector<double> label_cost;

  // D(site, label); +infinity where the label is not listed. Needs well-formed
  // rows and site < sites.
  double cost(std::size_t site, std::uint32_t label) const;
  // The stored cost of a listed label, to change it in place; nullptr if not listed.
  double* find_cost(std::size_t site, std::uint32_t label);
  std::size_t costs() const { return row_costs.size(); }  // listed costs
  // The index of (site, label) in row_labels / row_costs; costs() if not listed.
  std::size_t entry(std::size_t site, std::uint32_t label) const;

  // From a dense sites x labels table, row-major (data[p * labels + l] =
  // D(p, l)); +infinity entries are left out. Throws gf::InputError if
  // data.size() != sites x labels.
  static LabelingProblem from_dense(std::size_t sites, std::size_t labels, const std::vector<double>& data,
                                    std::vector<Edge> edges = {}, std::vector<double> label_cost = {});
};

struct LabelingOptions {
  int max_sweeps = 20;  // a sweep tries the expansion of every label once, in index order
  // Starting labeling (one label per site). Empty = per site the allowed label
  // with the lowest data cost (lowest index on ties).
  std::vector<std::uint32_t> initial;
};

struct LabelingResult {
  std::vector<std::uint32_t> label;  // one per site
  double energy = 0;                 // data + smoothness + label_costs
  double data = 0, smoothness = 0, label_costs = 0;
  int sweeps = 0;  // sweeps run, including the last one that found no improvement
};

// Minimises E from options.initial (or argmin data). Deterministic: the same
// input gives the same output. Never moves a site to a forbidden (+infinity)
// label; a site whose current label is forbidden is moved to any allowed
// alpha that is tried. Throws gf::InputError on malformed input (sizes,
// indices, rows not strictly increasing, negative or non-finite weights and
// label costs, NaN or -infinity data).
// Cost per sweep: the expansion of alpha involves only the sites that allow
// alpha and their edges, so a sweep is about linear in the listed costs and
// edges (plus the min cuts), not sites x labels.
LabelingResult alpha_expansion(const LabelingProblem& problem, const LabelingOptions& options = {});

// The energy of a labeling, and optionally its three parts. +infinity if a
// site has a forbidden label. Throws gf::InputError on a malformed labeling.
double energy(const LabelingProblem& problem, const std::vector<std::uint32_t>& labels, double* data = nullptr,
              double* smooth = nullptr, double* label_cost = nullptr);

// One expansion move: the labeling of least energy among those that give each
// site either its current label or alpha (forbidden labels excluded), found
// by one minimum cut. Exposed for tests and for callers that drive their own
// move order; returns `labels` itself if no move is better.
std::vector<std::uint32_t> expansion_move(const LabelingProblem& problem, const std::vector<std::uint32_t>& labels,
                                          std::uint32_t alpha);

}  // namespace gf::gestalt
