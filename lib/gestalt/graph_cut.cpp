// Alpha-expansion with label costs on Boost's Boykov-Kolmogorov max-flow.
//
// References (written from the papers, no code taken from any implementation):
//   [BVZ]  Y. Boykov, O. Veksler, R. Zabih, "Fast approximate energy minimization via
//          graph cuts", IEEE TPAMI 23(11), 2001: §3 (expansion moves), §4 (one move =
//          one minimum cut), Theorem 6.1 (factor-2 bound for Potts).
//   [KZ]   V. Kolmogorov, R. Zabih, "What energy functions can be minimized via graph
//          cuts?", IEEE TPAMI 26(2), 2004: §4, the graph of a regular pairwise term.
//   [DOIB] A. Delong, A. Osokin, H. Isack, Y. Boykov, "Fast approximate energy
//          minimization with label costs", IJCV 96(1), 2012: §3 (label costs in
//          alpha-expansion: each label cost is a higher-order term over the sites that
//          hold the label, representable with one auxiliary variable).
//   [BK]   Y. Boykov, V. Kolmogorov, "An experimental comparison of min-cut/max-flow
//          algorithms", IEEE TPAMI 26(9), 2004 (the max-flow solver, Boost.Graph).
//
// An expansion move gives every site one binary variable x_p: 0 keeps its label,
// 1 takes alpha. In the cut, source side S means x_p = 0 and sink side T x_p = 1:
// an arc u->v of capacity c costs c exactly when u is in S and v in T.
#include "gestalt/graph_cut.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/error.h"

namespace gf::gestalt {
namespace {

constexpr const char* kWhere = "graph_cut";
constexpr double kInf = std::numeric_limits<double>::infinity();

void check(bool ok, const std::string& what) {
  if (!ok) throw InputError(kWhere, what);
}

void validate(const LabelingProblem& pb) {
  check(pb.labels > 0 || pb.sites == 0, "a problem with sites needs at least one label");
  check(pb.labels <= std::numeric_limits<std::uint32_t>::max(), "too many labels");
  check(pb.sites <= std::numeric_limits<std::uint32_t>::max(), "too many sites");
  check(pb.data.size() == pb.sites * pb.labels,
        "data has " + std::to_string(pb.data.size()) +
            " costs, expected sites x labels = " + std::to_string(pb.sites * pb.labels));
  for (double d : pb.data) check(!std::isnan(d) && d != -kInf, "data cost is NaN or -infinity");
  for (const auto& e : pb.edges) {
    check(e.p < pb.sites && e.q < pb.sites, "edge refers to a site out of range");
    check(std::isfinite(e.weight) && e.weight >= 0, "edge weight must be finite and >= 0");
  }
  check(pb.label_cost.empty() || pb.label_cost.size() == pb.labels,
        "label_cost must be empty or have one cost per label");
  for (double h : pb.label_cost) check(std::isfinite(h) && h >= 0, "label cost must be finite and >= 0");
}

void validate_labels(const LabelingProblem& pb, const std::vector<std::uint32_t>& f) {
  check(f.size() == pb.sites,
        "labeling has " + std::to_string(f.size()) + " entries, expected " + std::to_string(pb.sites));
  for (std::uint32_t l : f) check(l < pb.labels, "label out of range");
}

double label_cost_of(const LabelingProblem& pb, std::uint32_t l) {
  return pb.label_cost.empty() ? 0.0 : pb.label_cost[l];
}
double data_of(const LabelingProblem& pb, std::size_t p, std::uint32_t l) { return pb.data[p * pb.labels + l]; }
bool allowed(const LabelingProblem& pb, std::size_t p, std::uint32_t l) { return data_of(pb, p, l) != kInf; }

// The energy split so that labelings with forbidden labels still compare:
// fewer forbidden sites first, then the energy of everything else.
struct Score {
  std::size_t forbidden = 0;
  double data = 0, smoothness = 0, label_costs = 0;
  double finite() const { return data + smoothness + label_costs; }
  bool better_than(const Score& o) const {
    return forbidden != o.forbidden ? forbidden < o.forbidden : finite() < o.finite();
  }
};

Score score(const LabelingProblem& pb, const std::vector<std::uint32_t>& f) {
  Score s;
  std::vector<char> used(pb.labels, 0);
  for (std::size_t p = 0; p < pb.sites; ++p) {
    const double d = data_of(pb, p, f[p]);
    if (d == kInf)
      ++s.forbidden;
    else
      s.data += d;
    used[f[p]] = 1;
  }
  for (const auto& e : pb.edges)
    if (f[e.p] != f[e.q]) s.smoothness += e.weight;
  for (std::size_t l = 0; l < pb.labels; ++l)
    if (used[l]) s.label_costs += label_cost_of(pb, static_cast<std::uint32_t>(l));
  return s;
}

// Boost.Graph types for the BK solver: bundled properties give it the
// capacity, residual, reverse-edge, predecessor, colour and distance maps.
using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
struct VertexProps {
  boost::default_color_type color{};
  long distance = 0;
  Traits::edge_descriptor predecessor{};
};
struct EdgeProps {
  std::int64_t capacity = 0;
  std::int64_t residual = 0;
  Traits::edge_descriptor reverse{};
};
using FlowGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, VertexProps, EdgeProps>;

// The move's network before it is built: node 0 = source, 1 = sink, then the
// variables, then auxiliary nodes; capacities in the problem's units.
struct MoveNetwork {
  static constexpr std::size_t source = 0, sink = 1;
  std::vector<double> cost0, cost1;  // unary cost of x_v = 0 / x_v = 1, per variable
  struct Arc {
    std::size_t from, to;
    double capacity;
  };
  std::vector<Arc> arcs;
  std::size_t aux = 0;

  std::size_t node_of_variable(std::size_t v) const { return 2 + v; }
  std::size_t add_aux() { return 2 + cost0.size() + aux++; }
  void add_arc(std::size_t from, std::size_t to, double c) {
    if (c > 0) arcs.push_back({from, to, c});
  }
  // A regular pairwise term E(x_u, x_v) with E00 + E11 <= E01 + E10, by [KZ] §4:
  // E = E00 + (E10 - E00) x_u + (E11 - E10) x_v + (E01 + E10 - E00 - E11)(1 - x_u) x_v.
  void add_pair(std::size_t u, std::size_t v, double e00, double e01, double e10, double e11) {
    cost1[u] += e10 - e00;
    cost1[v] += e11 - e10;
    add_arc(node_of_variable(u), node_of_variable(v), e01 + e10 - e00 - e11);
  }
};

// GCC 12 reports -Wmaybe-uninitialized inside Boost's edge iterator (a
// boost::optional it cannot see through) once bk_max_flow is inlined here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
// Solves the min cut of `net`; returns x_v per variable (true = sink side = alpha).
std::vector<bool> min_cut(const MoveNetwork& net) {
  const std::size_t vars = net.cost0.size();
  // Terminal arcs from the unary costs, reduced by their minimum (a constant).
  std::vector<MoveNetwork::Arc> arcs = net.arcs;
  for (std::size_t v = 0; v < vars; ++v) {
    const double diff = net.cost1[v] - net.cost0[v];
    if (diff > 0) arcs.push_back({MoveNetwork::source, net.node_of_variable(v), diff});  // cut iff x_v = 1
    if (diff < 0) arcs.push_back({net.node_of_variable(v), MoveNetwork::sink, -diff});   // cut iff x_v = 0
  }
  double total = 0;
  for (const auto& a : arcs) total += a.capacity;
  check(std::isfinite(total), "costs too large to sum in double precision");
  std::vector<bool> x(vars, false);
  if (total <= 0) return x;

  // Integer capacities: scale by the power of two that brings the sum of all
  // capacities just below 2^53, so each capacity keeps double precision
  // relative to the total and no flow can overflow int64.
  int exponent = 0;
  std::frexp(total, &exponent);  // total < 2^exponent
  const double scale = std::ldexp(1.0, 53 - exponent);

  FlowGraph g(2 + vars + net.aux);
  for (const auto& a : arcs) {
    const auto c = static_cast<std::int64_t>(std::llround(a.capacity * scale));
    if (c <= 0) continue;
    const auto fwd = boost::add_edge(a.from, a.to, g).first;
    const auto rev = boost::add_edge(a.to, a.from, g).first;
    g[fwd].capacity = c;
    g[rev].capacity = 0;
    g[fwd].reverse = rev;
    g[rev].reverse = fwd;
  }
  boost::boykov_kolmogorov_max_flow(g, boost::get(&EdgeProps::capacity, g), boost::get(&EdgeProps::residual, g),
                                    boost::get(&EdgeProps::reverse, g), boost::get(&VertexProps::predecessor, g),
                                    boost::get(&VertexProps::color, g), boost::get(&VertexProps::distance, g),
                                    boost::get(boost::vertex_index, g), MoveNetwork::source, MoveNetwork::sink);
  // Black = in the source tree = reachable from the source in the residual
  // graph: the source side of a minimum cut. Everything else is sink side.
  for (std::size_t v = 0; v < vars; ++v) x[v] = g[net.node_of_variable(v)].color != boost::black_color;
  return x;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// The labeling the optimal alpha-expansion of `f` gives (not yet compared with f).
std::vector<std::uint32_t> expand(const LabelingProblem& pb, const std::vector<std::uint32_t>& f, std::uint32_t alpha) {
  constexpr std::int64_t fixed = -1;
  std::vector<std::uint32_t> next = f;  // fixed sites hold their final label here
  std::vector<std::int64_t> var(pb.sites, fixed);
  std::vector<std::uint32_t> site_of_var;
  for (std::size_t p = 0; p < pb.sites; ++p) {
    if (f[p] == alpha) continue;
    // A site is a variable only if both choices are allowed. Where alpha is
    // forbidden it keeps its label; a forbidden label is left for alpha.
    const bool keep_ok = allowed(pb, p, f[p]), alpha_ok = allowed(pb, p, alpha);
    if (keep_ok && alpha_ok) {
      var[p] = static_cast<std::int64_t>(site_of_var.size());
      site_of_var.push_back(static_cast<std::uint32_t>(p));
    } else if (alpha_ok) {
      next[p] = alpha;
    }
  }
  const std::size_t vars = site_of_var.size();
  if (vars == 0) return next;

  MoveNetwork net;
  net.cost0.resize(vars);
  net.cost1.resize(vars);
  for (std::size_t v = 0; v < vars; ++v) {
    net.cost0[v] = data_of(pb, site_of_var[v], f[site_of_var[v]]);
    net.cost1[v] = data_of(pb, site_of_var[v], alpha);
  }
  // Potts terms ([BVZ] §4 builds the same move with auxiliary nodes for pairs
  // with different labels; [KZ]'s construction of the regular term needs none).
  for (const auto& e : pb.edges) {
    const std::int64_t vp = var[e.p], vq = var[e.q];
    const double w = e.weight;
    if (e.p == e.q || (vp == fixed && vq == fixed)) continue;  // constant
    if (vp != fixed && vq != fixed) {
      // Both are variables, so neither holds alpha now: E01 = E10 = w, E11 = 0.
      net.add_pair(static_cast<std::size_t>(vp), static_cast<std::size_t>(vq), f[e.p] != f[e.q] ? w : 0.0, w, w, 0.0);
      continue;
    }
    // One variable u (current label a) next to a fixed site with final label b.
    const bool p_var = vp != fixed;
    const auto u = static_cast<std::size_t>(p_var ? vp : vq);
    const std::uint32_t a = f[p_var ? e.p : e.q], b = next[p_var ? e.q : e.p];
    net.cost0[u] += a != b ? w : 0.0;
    net.cost1[u] += alpha != b ? w : 0.0;
  }
  // Label costs, [DOIB] §3. For l != alpha, h_l [some site keeps l] is a
  // higher-order term over the sites labelled l; with one auxiliary node y:
  // arc y->sink (h_l) is cut iff y is in S, arcs v->y (h_l) forbid (at a price no
  // lower than h_l) a site in S with y in T. So the cut pays h_l exactly when some
  // site keeps l. Labels that a fixed site keeps are paid anyway: a constant.
  const std::size_t labels = pb.labels;
  std::vector<char> kept_by_fixed(labels, 0);
  std::vector<std::vector<std::size_t>> vars_with_label(labels);
  bool alpha_used_by_fixed = false;
  for (std::size_t p = 0; p < pb.sites; ++p) {
    if (var[p] == fixed) {
      kept_by_fixed[next[p]] = 1;
      alpha_used_by_fixed |= next[p] == alpha;
    } else {
      vars_with_label[f[p]].push_back(static_cast<std::size_t>(var[p]));
    }
  }
  for (std::size_t l = 0; l < labels; ++l) {
    const double h = label_cost_of(pb, static_cast<std::uint32_t>(l));
    if (l == alpha || h <= 0 || kept_by_fixed[l] || vars_with_label[l].empty()) continue;
    const std::size_t y = net.add_aux();
    net.add_arc(y, MoveNetwork::sink, h);
    for (std::size_t v : vars_with_label[l]) net.add_arc(net.node_of_variable(v), y, h);
  }
  // h_alpha, if alpha is not used yet: h_alpha [some site takes alpha], the
  // mirror image with one auxiliary node z: source->z (h) cut iff z in T, z->v (h)
  // cut iff z in S and v in T. Also submodular, so the move stays exact.
  const double h_alpha = label_cost_of(pb, alpha);
  if (h_alpha > 0 && !alpha_used_by_fixed) {
    const std::size_t z = net.add_aux();
    net.add_arc(MoveNetwork::source, z, h_alpha);
    for (std::size_t v = 0; v < vars; ++v) net.add_arc(z, net.node_of_variable(v), h_alpha);
  }

  const std::vector<bool> x = min_cut(net);
  for (std::size_t v = 0; v < vars; ++v)
    if (x[v]) next[site_of_var[v]] = alpha;
  return next;
}

std::vector<std::uint32_t> argmin_data(const LabelingProblem& pb) {
  std::vector<std::uint32_t> f(pb.sites, 0);
  for (std::size_t p = 0; p < pb.sites; ++p) {
    double best = kInf;
    for (std::uint32_t l = 0; l < pb.labels; ++l)
      if (data_of(pb, p, l) < best) best = data_of(pb, p, l), f[p] = l;
  }
  return f;
}

}  // namespace

double energy(const LabelingProblem& problem, const std::vector<std::uint32_t>& labels, double* data, double* smooth,
              double* label_cost) {
  validate(problem);
  validate_labels(problem, labels);
  const Score s = score(problem, labels);
  const double d = s.forbidden > 0 ? kInf : s.data;
  if (data) *data = d;
  if (smooth) *smooth = s.smoothness;
  if (label_cost) *label_cost = s.label_costs;
  return d + s.smoothness + s.label_costs;
}

std::vector<std::uint32_t> expansion_move(const LabelingProblem& problem, const std::vector<std::uint32_t>& labels,
                                          std::uint32_t alpha) {
  validate(problem);
  validate_labels(problem, labels);
  check(alpha < problem.labels, "alpha out of range");
  std::vector<std::uint32_t> next = expand(problem, labels, alpha);
  return score(problem, next).better_than(score(problem, labels)) ? next : labels;
}

LabelingResult alpha_expansion(const LabelingProblem& problem, const LabelingOptions& options) {
  validate(problem);
  LabelingResult r;
  r.label = options.initial.empty() ? argmin_data(problem) : options.initial;
  validate_labels(problem, r.label);
  Score current = score(problem, r.label);
  // [BVZ] §3.1: cycle through the labels until a whole cycle brings no
  // improvement; a move is kept only if the exact energy drops.
  while (r.sweeps < options.max_sweeps) {
    ++r.sweeps;
    bool improved = false;
    for (std::uint32_t alpha = 0; alpha < problem.labels; ++alpha) {
      std::vector<std::uint32_t> next = expand(problem, r.label, alpha);
      const Score s = score(problem, next);
      if (s.better_than(current)) {
        r.label = std::move(next);
        current = s;
        improved = true;
      }
    }
    if (!improved) break;
  }
  r.energy = energy(problem, r.label, &r.data, &r.smoothness, &r.label_costs);
  return r;
}

}  // namespace gf::gestalt
