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
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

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
  check(pb.row_begin.size() == pb.sites + 1 || (pb.sites == 0 && pb.row_begin.empty()),
        "row_begin has " + std::to_string(pb.row_begin.size()) +
            " entries, expected sites + 1 = " + std::to_string(pb.sites + 1));
  check(pb.row_labels.size() == pb.row_costs.size(), "row_labels and row_costs differ in size");
  if (pb.row_begin.empty()) {
    check(pb.row_labels.empty(), "costs listed without rows");
  } else {
    check(pb.row_begin.front() == 0 && pb.row_begin.back() == pb.row_labels.size(),
          "row_begin must run from 0 to the number of listed costs");
    for (std::size_t p = 0; p < pb.sites; ++p) {
      check(pb.row_begin[p] <= pb.row_begin[p + 1], "row_begin is not increasing");
      for (std::size_t i = pb.row_begin[p]; i < pb.row_begin[p + 1]; ++i) {
        check(pb.row_labels[i] < pb.labels, "data lists a label out of range");
        check(i == pb.row_begin[p] || pb.row_labels[i - 1] < pb.row_labels[i],
              "the labels of a site's row are not strictly increasing");
      }
    }
  }
  for (double d : pb.row_costs) check(!std::isnan(d) && d != -kInf, "data cost is NaN or -infinity");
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

// The energy split so that labelings with forbidden labels still compare:
// fewer forbidden sites first, then the energy of everything else.
struct Score {
  std::size_t forbidden = 0;
  double data = 0, smoothness = 0, label_costs = 0;
};

Score score(const LabelingProblem& pb, const std::vector<std::uint32_t>& f) {
  Score s;
  std::vector<char> used(pb.labels, 0);
  for (std::size_t p = 0; p < pb.sites; ++p) {
    const double d = pb.cost(p, f[p]);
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

// The state of a run of expansion moves: the labeling, and the indexes that
// let the move of alpha touch only the sites that allow alpha (per label, in
// site order) and their edges (per site, in edge order). Scratch arrays are
// per site and per label, reset after each move, so one move costs about the
// size of its own graph, never sites x labels.
class Expansion {
 public:
  Expansion(const LabelingProblem& pb, std::vector<std::uint32_t> f) : pb_(pb), f_(std::move(f)) {
    const std::size_t n = pb.sites;
    std::vector<std::size_t> begin(pb.labels + 1, 0);
    for (std::size_t i = 0; i < pb.costs(); ++i)
      if (pb.row_costs[i] != kInf) ++begin[pb.row_labels[i] + 1];
    for (std::size_t l = 0; l < pb.labels; ++l) begin[l + 1] += begin[l];
    allowing_begin_ = begin;
    allowing_.resize(begin[pb.labels]);
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t i = pb.row_begin[p]; i < pb.row_begin[p + 1]; ++i)
        if (pb.row_costs[i] != kInf)
          allowing_[begin[pb.row_labels[i]]++] = {static_cast<std::uint32_t>(p), pb.row_costs[i]};

    edge_begin_.assign(n + 1, 0);
    for (const auto& e : pb.edges)
      if (e.p != e.q) ++edge_begin_[e.p + 1], ++edge_begin_[e.q + 1];
    for (std::size_t p = 0; p < n; ++p) edge_begin_[p + 1] += edge_begin_[p];
    incident_.resize(edge_begin_[n]);
    std::vector<std::size_t> at(edge_begin_.begin(), edge_begin_.end() - 1);
    for (std::size_t k = 0; k < pb.edges.size(); ++k) {
      const auto& e = pb.edges[k];
      if (e.p != e.q) incident_[at[e.p]++] = k, incident_[at[e.q]++] = k;
    }

    current_cost_.resize(n);
    count_.assign(pb.labels, 0);
    for (std::size_t p = 0; p < n; ++p) current_cost_[p] = pb.cost(p, f_[p]), ++count_[f_[p]];
    var_.assign(n, kFixed);
    forced_count_.assign(pb.labels, 0);
  }

  const std::vector<std::uint32_t>& labels() const { return f_; }
  std::vector<std::uint32_t>& labels() { return f_; }

  // The optimal expansion of alpha, applied when it lowers the energy
  // (fewer forbidden sites, else a lower energy). Returns whether it did.
  bool move(std::uint32_t alpha);

 private:
  static constexpr std::int64_t kFixed = -1, kForced = -2;
  struct Allowing {
    std::uint32_t site;
    double cost;
  };

  const LabelingProblem& pb_;
  std::vector<std::uint32_t> f_;
  std::vector<std::size_t> allowing_begin_;  // per label: range in allowing_
  std::vector<Allowing> allowing_;           // sites that allow each label, ascending
  std::vector<std::size_t> edge_begin_;      // per site: range in incident_
  std::vector<std::size_t> incident_;        // edge indices per site, ascending
  std::vector<double> current_cost_;         // D(p, f_p)
  std::vector<std::uint32_t> count_;         // sites per label
  // Scratch, reset at the end of every move.
  std::vector<std::int64_t> var_;            // per site: variable index, kFixed or kForced
  std::vector<std::uint32_t> forced_count_;  // per label: forced sites leaving it
};

bool Expansion::move(std::uint32_t alpha) {
  std::vector<std::uint32_t> site_of_var, forced;
  std::vector<double> alpha_cost_of_var, alpha_cost_of_forced;
  for (std::size_t i = allowing_begin_[alpha]; i < allowing_begin_[alpha + 1]; ++i) {
    const std::uint32_t p = allowing_[i].site;
    if (f_[p] == alpha) continue;
    // A site is a variable only if both choices are allowed. Where alpha is
    // forbidden it keeps its label (it is not listed here); a forbidden label
    // is left for alpha.
    if (current_cost_[p] != kInf) {
      var_[p] = static_cast<std::int64_t>(site_of_var.size());
      site_of_var.push_back(p);
      alpha_cost_of_var.push_back(allowing_[i].cost);
    } else {
      var_[p] = kForced;
      forced.push_back(p);
      alpha_cost_of_forced.push_back(allowing_[i].cost);
      ++forced_count_[f_[p]];
    }
  }
  const std::size_t vars = site_of_var.size();
  // The label a site that is not a variable ends with.
  const auto final_label = [&](std::uint32_t p) { return var_[p] == kForced ? alpha : f_[p]; };

  std::vector<bool> x(vars, false);
  if (vars > 0) {
    MoveNetwork net;
    net.cost0.resize(vars);
    net.cost1 = alpha_cost_of_var;
    for (std::size_t v = 0; v < vars; ++v) net.cost0[v] = current_cost_[site_of_var[v]];
    // Potts terms ([BVZ] §4 builds the same move with auxiliary nodes for pairs
    // with different labels; [KZ]'s construction of the regular term needs none).
    // Only edges at a variable matter (the others are constant), taken in the
    // order of pb.edges.
    std::vector<std::size_t> near;
    for (std::uint32_t p : site_of_var)
      near.insert(near.end(), incident_.begin() + static_cast<std::ptrdiff_t>(edge_begin_[p]),
                  incident_.begin() + static_cast<std::ptrdiff_t>(edge_begin_[p + 1]));
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (std::size_t k : near) {
      const auto& e = pb_.edges[k];
      const std::int64_t vp = var_[e.p], vq = var_[e.q];
      const double w = e.weight;
      if (vp >= 0 && vq >= 0) {
        // Both are variables, so neither holds alpha now: E01 = E10 = w, E11 = 0.
        net.add_pair(static_cast<std::size_t>(vp), static_cast<std::size_t>(vq), f_[e.p] != f_[e.q] ? w : 0.0, w, w,
                     0.0);
        continue;
      }
      // One variable u (current label a) next to a fixed site with final label b.
      const bool p_var = vp >= 0;
      const auto u = static_cast<std::size_t>(p_var ? vp : vq);
      const std::uint32_t a = f_[p_var ? e.p : e.q], b = final_label(p_var ? e.q : e.p);
      net.cost0[u] += a != b ? w : 0.0;
      net.cost1[u] += alpha != b ? w : 0.0;
    }
    // Label costs, [DOIB] §3. For l != alpha, h_l [some site keeps l] is a
    // higher-order term over the sites labelled l; with one auxiliary node y:
    // arc y->sink (h_l) is cut iff y is in S, arcs v->y (h_l) forbid (at a price no
    // lower than h_l) a site in S with y in T. So the cut pays h_l exactly when some
    // site keeps l. Labels that a fixed site keeps are paid anyway: a constant.
    // Labels in increasing order, variables in site order within each.
    std::vector<std::pair<std::uint32_t, std::size_t>> by_label(vars);
    for (std::size_t v = 0; v < vars; ++v) by_label[v] = {f_[site_of_var[v]], v};
    std::sort(by_label.begin(), by_label.end());
    for (std::size_t i = 0; i < vars;) {
      std::size_t j = i;
      const std::uint32_t l = by_label[i].first;
      while (j < vars && by_label[j].first == l) ++j;
      const double h = label_cost_of(pb_, l);
      const bool kept_by_fixed = count_[l] > (j - i) + forced_count_[l];
      if (h > 0 && !kept_by_fixed) {
        const std::size_t y = net.add_aux();
        net.add_arc(y, MoveNetwork::sink, h);
        for (std::size_t k = i; k < j; ++k) net.add_arc(net.node_of_variable(by_label[k].second), y, h);
      }
      i = j;
    }
    // h_alpha, if alpha is not used yet: h_alpha [some site takes alpha], the
    // mirror image with one auxiliary node z: source->z (h) cut iff z in T, z->v (h)
    // cut iff z in S and v in T. Also submodular, so the move stays exact.
    const double h_alpha = label_cost_of(pb_, alpha);
    const bool alpha_used_by_fixed = count_[alpha] > 0 || !forced.empty();
    if (h_alpha > 0 && !alpha_used_by_fixed) {
      const std::size_t z = net.add_aux();
      net.add_arc(MoveNetwork::source, z, h_alpha);
      for (std::size_t v = 0; v < vars; ++v) net.add_arc(z, net.node_of_variable(v), h_alpha);
    }
    x = min_cut(net);
  }

  // The sites that take alpha, marked kForced from here on, and the change
  // of energy the move brings (forced sites leave a forbidden label).
  std::vector<std::uint32_t> moved = forced;
  std::vector<double> moved_cost = alpha_cost_of_forced;
  double delta_data = 0;
  for (double d : alpha_cost_of_forced) delta_data += d;
  for (std::size_t v = 0; v < vars; ++v) {
    const std::uint32_t p = site_of_var[v];
    var_[p] = x[v] ? kForced : kFixed;
    if (!x[v]) continue;
    moved.push_back(p);
    moved_cost.push_back(alpha_cost_of_var[v]);
    delta_data += alpha_cost_of_var[v] - current_cost_[p];
  }
  double delta_smooth = 0;
  for (std::uint32_t p : moved)
    for (std::size_t i = edge_begin_[p]; i < edge_begin_[p + 1]; ++i) {
      const auto& e = pb_.edges[incident_[i]];
      const std::uint32_t q = e.p == p ? e.q : e.p;
      if (var_[q] == kForced && q < p) continue;  // counted from q
      const bool was_cut = f_[p] != f_[q], is_cut = alpha != final_label(q);
      if (was_cut != is_cut) delta_smooth += is_cut ? e.weight : -e.weight;
    }
  double delta_labels = 0;
  if (!moved.empty() && count_[alpha] == 0) delta_labels += label_cost_of(pb_, alpha);
  // Labels left by every site that held them, each once (forced_count_ now
  // counts every moved site per label it leaves).
  for (std::size_t v = 0; v < vars; ++v)
    if (x[v]) ++forced_count_[f_[site_of_var[v]]];
  for (std::uint32_t p : moved) {
    const std::uint32_t l = f_[p];
    if (forced_count_[l] == count_[l]) delta_labels -= label_cost_of(pb_, l);
    forced_count_[l] = 0;  // once per label; also resets the scratch
  }
  // Kept when it lowers the energy: fewer forbidden sites, else a negative
  // change summed over the moved sites only (a sweep never totals the whole
  // labeling; the two agree except where rounding alone separates them).
  const double delta = delta_data + delta_smooth + delta_labels;
  const bool better = !forced.empty() || delta < 0;

  for (std::uint32_t p : site_of_var) var_[p] = kFixed;
  for (std::uint32_t p : forced) var_[p] = kFixed;
  if (!better) return false;
  for (std::size_t k = 0; k < moved.size(); ++k) {
    const std::uint32_t p = moved[k];
    --count_[f_[p]];
    ++count_[alpha];
    f_[p] = alpha;
    current_cost_[p] = moved_cost[k];
  }
  return true;
}

std::vector<std::uint32_t> argmin_data(const LabelingProblem& pb) {
  std::vector<std::uint32_t> f(pb.sites, 0);
  for (std::size_t p = 0; p < pb.sites; ++p) {
    double best = kInf;
    for (std::size_t i = pb.row_begin[p]; i < pb.row_begin[p + 1]; ++i)
      if (pb.row_costs[i] < best) best = pb.row_costs[i], f[p] = pb.row_labels[i];
  }
  return f;
}

}  // namespace

std::size_t LabelingProblem::entry(std::size_t site, std::uint32_t label) const {
  const auto first = row_labels.begin() + static_cast<std::ptrdiff_t>(row_begin[site]);
  const auto last = row_labels.begin() + static_cast<std::ptrdiff_t>(row_begin[site + 1]);
  const auto it = std::lower_bound(first, last, label);
  return it != last && *it == label ? static_cast<std::size_t>(it - row_labels.begin()) : row_labels.size();
}

double LabelingProblem::cost(std::size_t site, std::uint32_t label) const {
  const std::size_t i = entry(site, label);
  return i < row_costs.size() ? row_costs[i] : kInf;
}

double* LabelingProblem::find_cost(std::size_t site, std::uint32_t label) {
  const std::size_t i = entry(site, label);
  return i < row_costs.size() ? &row_costs[i] : nullptr;
}

LabelingProblem LabelingProblem::from_dense(std::size_t sites, std::size_t labels, const std::vector<double>& data,
                                            std::vector<Edge> edges, std::vector<double> label_cost) {
  check(labels == 0 || sites <= data.size() / labels, "dense data is smaller than sites x labels");
  check(data.size() == sites * labels, "dense data has " + std::to_string(data.size()) +
                                           " costs, expected sites x labels = " + std::to_string(sites * labels));
  LabelingProblem pb;
  pb.sites = sites;
  pb.labels = labels;
  pb.row_begin.reserve(sites + 1);
  pb.row_begin.push_back(0);
  for (std::size_t p = 0; p < sites; ++p) {
    for (std::size_t l = 0; l < labels; ++l) {
      const double d = data[p * labels + l];
      if (d == kInf) continue;
      pb.row_labels.push_back(static_cast<std::uint32_t>(l));
      pb.row_costs.push_back(d);
    }
    pb.row_begin.push_back(pb.row_labels.size());
  }
  pb.edges = std::move(edges);
  pb.label_cost = std::move(label_cost);
  return pb;
}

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
  Expansion run(problem, labels);
  run.move(alpha);
  return std::move(run.labels());
}

LabelingResult alpha_expansion(const LabelingProblem& problem, const LabelingOptions& options) {
  validate(problem);
  LabelingResult r;
  r.label = options.initial.empty() ? argmin_data(problem) : options.initial;
  validate_labels(problem, r.label);
  // [BVZ] §3.1: cycle through the labels until a whole cycle brings no
  // improvement; a move is kept only if the energy drops.
  Expansion run(problem, std::move(r.label));
  while (r.sweeps < options.max_sweeps) {
    ++r.sweeps;
    bool improved = false;
    for (std::uint32_t alpha = 0; alpha < problem.labels; ++alpha) improved |= run.move(alpha);
    if (!improved) break;
  }
  r.label = std::move(run.labels());
  r.energy = energy(problem, r.label, &r.data, &r.smoothness, &r.label_costs);
  return r;
}

}  // namespace gf::gestalt
