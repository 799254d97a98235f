#include "gestalt/energy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "mesh/vec3.h"

namespace gf::gestalt {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxSimilarityPartners = 128;

// The upright frame of a point cloud: x' = principal horizontal direction
// (closed-form 2x2 PCA of x, y), y' = its perpendicular, z.
std::array<double, 2> horizontal_axis(const CandidateGroup& g, std::span<const std::vector<Vec3>> points) {
  double n = 0, mx = 0, my = 0;
  for (std::uint32_t e : g.elements)
    for (const Vec3& v : points[e]) n += 1, mx += v[0], my += v[1];
  if (n == 0) return {1, 0};
  mx /= n, my /= n;
  double sxx = 0, syy = 0, sxy = 0;
  for (std::uint32_t e : g.elements)
    for (const Vec3& v : points[e]) {
      const double dx = v[0] - mx, dy = v[1] - my;
      sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
    }
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  return {std::cos(angle), std::sin(angle)};
}

double box_surface(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  const double a = std::max(0.0, hi[0] - lo[0]), b = std::max(0.0, hi[1] - lo[1]), c = std::max(0.0, hi[2] - lo[2]);
  return 2 * (a * b + b * c + c * a);
}

// extent(p, g) for every member: the box of g without p from the two
// extreme members per side.
std::vector<double> extent_costs(const CandidateGroup& g, std::span<const std::vector<Vec3>> points) {
  const std::size_t m = g.elements.size();
  std::vector<double> cost(m, 0.0);
  if (m < 2) return cost;
  const auto ax = horizontal_axis(g, points);
  std::vector<std::array<double, 3>> lo(m), hi(m);
  for (std::size_t i = 0; i < m; ++i) {
    lo[i].fill(kInf), hi[i].fill(-kInf);
    for (const Vec3& v : points[g.elements[i]]) {
      const std::array<double, 3> c{ax[0] * v[0] + ax[1] * v[1], -ax[1] * v[0] + ax[0] * v[1], v[2]};
      for (int k = 0; k < 3; ++k) lo[i][k] = std::min(lo[i][k], c[k]), hi[i][k] = std::max(hi[i][k], c[k]);
    }
  }
  // Per side the best and second-best member.
  std::array<double, 3> lo1, lo2, hi1, hi2;
  std::array<std::size_t, 3> lo_arg{}, hi_arg{};
  lo1.fill(kInf), lo2.fill(kInf), hi1.fill(-kInf), hi2.fill(-kInf);
  for (std::size_t i = 0; i < m; ++i)
    for (int k = 0; k < 3; ++k) {
      if (lo[i][k] < lo1[k])
        lo2[k] = lo1[k], lo1[k] = lo[i][k], lo_arg[k] = i;
      else
        lo2[k] = std::min(lo2[k], lo[i][k]);
      if (hi[i][k] > hi1[k])
        hi2[k] = hi1[k], hi1[k] = hi[i][k], hi_arg[k] = i;
      else
        hi2[k] = std::max(hi2[k], hi[i][k]);
    }
  const double whole = box_surface(lo1, hi1);
  if (!(whole > 0)) return cost;  // every member is a point or has no points
  for (std::size_t i = 0; i < m; ++i) {
    std::array<double, 3> l, h;
    for (int k = 0; k < 3; ++k) l[k] = lo_arg[k] == i ? lo2[k] : lo1[k], h[k] = hi_arg[k] == i ? hi2[k] : hi1[k];
    cost[i] = std::clamp(1.0 - box_surface(l, h) / whole, 0.0, 1.0);
  }
  return cost;
}

void check_unit(double v, const std::string& what) {
  if (!(v >= 0.0 && v <= 1.0)) throw InputError("energy", what + " " + std::to_string(v) + " is not in [0, 1]");
}

}  // namespace

std::vector<double> member_data_costs(const CandidateGroup& g, std::span<const std::vector<Vec3>> points,
                                      std::span<const mesh::Descriptor> descriptors, const EnergyOptions& options) {
  for (std::uint32_t e : g.elements)
    if (e >= points.size() || e >= descriptors.size())
      throw InputError("energy", "candidate element " + std::to_string(e) + " out of range");
  std::vector<double> cost = extent_costs(g, points);
  const std::size_t m = g.elements.size();
  const int type = static_cast<int>(g.type);
  const double lambda = g.type == GroupType::proximity ? options.proximity_dissimilarity : 1.0;
  // Similarity partners: every member, or an even spread of them.
  std::vector<std::uint32_t> partners;
  const std::size_t stride = (m + kMaxSimilarityPartners - 1) / kMaxSimilarityPartners;
  for (std::size_t i = 0; i < m; i += std::max<std::size_t>(1, stride)) partners.push_back(g.elements[i]);
  const bool like_parts = g.type != GroupType::proximity;
  const double from = std::min(options.evidence_from, 1.0 - 1e-9);
  for (std::size_t i = 0; i < m; ++i) {
    const std::uint32_t p = g.elements[i];
    double sum = 0;
    int n = 0;
    for (std::uint32_t q : partners)
      if (q != p) sum += mesh::descriptor_similarity(descriptors[p], descriptors[q], options.weights), ++n;
    const double s = n > 0 ? sum / n : 1.0;
    double likeness = s;
    if (g.common_region) {
      // What the group stands on is size (candidates.h): box diagonals.
      double size_sum = 0;
      int k = 0;
      const double dp = mesh::norm(descriptors[p].extents);
      for (std::uint32_t q : partners) {
        if (q == p) continue;
        const double dq = mesh::norm(descriptors[q].extents);
        size_sum += dp > 0 && dq > 0 ? std::min(dp, dq) / std::max(dp, dq) : 0.0, ++k;
      }
      likeness = k > 0 ? size_sum / k : 1.0;
    }
    if (like_parts) {
      // The repetition allowance: the share of the box one like member is
      // expected to add, 1/m, paid back by the evidence of repetition.
      const double evidence = std::clamp((s - from) / (1.0 - from), 0.0, 1.0);
      cost[i] = std::max(0.0, cost[i] - options.repetition_allowance * evidence / static_cast<double>(m));
    }
    cost[i] += lambda * (1.0 - likeness) + options.type_cost[type];
  }
  return cost;
}

// eq. 3.8 as a labeling problem.
GroupingEnergy grouping_energy(const EnergyInput& in, const EnergyOptions& o) {
  const std::size_t n = in.points.size();
  if (in.descriptors.size() != n)
    throw InputError("energy",
                     std::to_string(in.descriptors.size()) + " descriptors for " + std::to_string(n) + " elements");
  if (!in.visibility_alone.empty() && in.visibility_alone.size() != n)
    throw InputError("energy", "visibility_alone has " + std::to_string(in.visibility_alone.size()) + " values for " +
                                   std::to_string(n) + " elements");
  const std::size_t c = in.candidates.size();
  if (!in.visibility_in_group.empty() && in.visibility_in_group.size() != c)
    throw InputError("energy", "visibility_in_group is not one list per candidate");
  if (!in.dominance.empty() && in.dominance.size() != c)
    throw InputError("energy", "dominance is not one value per candidate");
  for (double a : in.visibility_alone) check_unit(a, "visibility");
  for (double t : in.dominance) check_unit(t, "dominance");

  GroupingEnergy ge;
  ge.candidates = c;
  ge.element_site.assign(n, -1);
  std::vector<char> member(n, 0);
  for (const CandidateGroup& g : in.candidates)
    for (std::uint32_t e : g.elements) {
      if (e >= n) throw InputError("energy", "candidate element " + std::to_string(e) + " out of range");
      member[e] = 1;
    }
  for (std::uint32_t e = 0; e < n; ++e)
    if (member[e]) {
      ge.element_site[e] = static_cast<std::int32_t>(ge.site_element.size());
      ge.site_element.push_back(e);
    }
  const std::size_t sites = ge.site_element.size();
  LabelingProblem& pb = ge.problem;
  pb.sites = sites;
  pb.labels = c + sites;
  auto weight = [&](double a) { return o.visibility_floor + (1.0 - o.visibility_floor) * (1.0 - a); };
  auto alone = [&](std::uint32_t e) { return in.visibility_alone.empty() ? 0.0 : in.visibility_alone[e]; };

  // One row per site: the candidates that hold it (by index), then its
  // singleton C + s. Everything else is forbidden, and is not stored.
  // An element listed twice in one candidate keeps the last cost, once.
  std::vector<std::uint32_t> last_label(sites, std::numeric_limits<std::uint32_t>::max());
  pb.row_begin.assign(sites + 1, 0);
  for (std::size_t l = 0; l < c; ++l)
    for (std::uint32_t e : in.candidates[l].elements) {
      const auto s = static_cast<std::size_t>(ge.element_site[e]);
      if (last_label[s] != l) last_label[s] = static_cast<std::uint32_t>(l), ++pb.row_begin[s + 1];
    }
  for (std::size_t s = 0; s < sites; ++s) pb.row_begin[s + 1] += pb.row_begin[s] + 1;  // + the singleton
  pb.row_labels.resize(pb.row_begin[sites]);
  pb.row_costs.resize(pb.row_begin[sites]);
  std::vector<std::size_t> end(pb.row_begin.begin(), pb.row_begin.end() - 1);  // next free entry per row
  last_label.assign(sites, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t l = 0; l < c; ++l) {
    const CandidateGroup& g = in.candidates[l];
    const std::vector<double> d = member_data_costs(g, in.points, in.descriptors, o);
    const std::vector<double>* a = in.visibility_in_group.empty() ? nullptr : &in.visibility_in_group[l];
    if (a && a->size() != g.elements.size())
      throw InputError("energy", "candidate " + std::to_string(l) + ": visibility is not one value per member");
    for (std::size_t i = 0; i < g.elements.size(); ++i) {
      const std::uint32_t e = g.elements[i];
      const double vis = a ? (*a)[i] : alone(e);
      check_unit(vis, "visibility");
      const auto s = static_cast<std::size_t>(ge.element_site[e]);
      if (last_label[s] != l) last_label[s] = static_cast<std::uint32_t>(l), ++end[s];
      pb.row_labels[end[s] - 1] = static_cast<std::uint32_t>(l);
      pb.row_costs[end[s] - 1] = weight(vis) * d[i];
    }
  }
  for (std::size_t s = 0; s < sites; ++s) {
    pb.row_labels[end[s]] = static_cast<std::uint32_t>(c + s);
    pb.row_costs[end[s]] = weight(alone(ge.site_element[s])) * o.singleton_cost;
  }

  const double scale = o.smoothness_scale > 0 ? o.smoothness_scale : 1.0;
  for (const ProximityEdge& edge : in.edges) {
    if (edge.a >= n || edge.b >= n) throw InputError("energy", "proximity edge out of range");
    const std::int32_t sa = ge.element_site[edge.a], sb = ge.element_site[edge.b];
    if (sa < 0 || sb < 0 || sa == sb) continue;
    // Contrast-sensitive: cutting a wall from its windows is cheap, cutting
    // a row of like windows is not.
    const double like = edge.a < in.descriptors.size() && edge.b < in.descriptors.size()
                            ? mesh::descriptor_similarity(in.descriptors[edge.a], in.descriptors[edge.b], o.weights)
                            : 1.0;
    const double w = o.smoothness * like / (1.0 + std::max(0.0, edge.weight) / scale);
    if (std::isfinite(w) && w > 0)
      pb.edges.push_back({static_cast<std::uint32_t>(sa), static_cast<std::uint32_t>(sb), w});
  }

  pb.label_cost.assign(pb.labels, o.singleton_label_cost);
  for (std::size_t l = 0; l < c; ++l)
    pb.label_cost[l] = o.group_cost * (1.0 - (in.dominance.empty() ? 0.0 : in.dominance[l]));
  return ge;
}

std::vector<FinalGroup> final_groups(const GroupingEnergy& ge, const std::vector<std::uint32_t>& labels) {
  if (labels.size() != ge.site_element.size()) throw InputError("energy", "labeling is not one label per site");
  std::vector<FinalGroup> by_candidate(ge.candidates);
  for (std::size_t s = 0; s < labels.size(); ++s) {
    const std::int32_t g = ge.label_candidate(labels[s]);
    if (g < 0) continue;
    FinalGroup& f = by_candidate[static_cast<std::size_t>(g)];
    f.elements.push_back(ge.site_element[s]);
    f.cost += ge.problem.cost(s, labels[s]);
  }
  std::vector<FinalGroup> out;
  for (std::size_t g = 0; g < ge.candidates; ++g) {
    FinalGroup& f = by_candidate[g];
    if (f.elements.size() < 2) continue;
    f.candidate = static_cast<std::uint32_t>(g);
    f.cost += ge.problem.label_cost[g];
    std::sort(f.elements.begin(), f.elements.end());
    out.push_back(std::move(f));
  }
  return out;
}

double candidate_cost(const GroupingEnergy& ge, std::uint32_t candidate) {
  if (candidate >= ge.candidates) throw InputError("energy", "no candidate " + std::to_string(candidate));
  double cost = ge.problem.label_cost[candidate];
  for (std::size_t s = 0; s < ge.site_element.size(); ++s) {
    const double d = ge.problem.cost(s, candidate);
    if (std::isfinite(d)) cost += d;
  }
  return cost;
}

}  // namespace gf::gestalt
