// SPDX-License-Identifier: GPL-3.0-or-later
// Why a group won; see explain.h.
#include "gestalt/explain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "gestalt/graph_cut.h"

namespace gf::gestalt {

namespace {

double r6(double x) { return std::round(x * 1e6) / 1e6; }

// What a label stands for, in words and as JSON.
nlohmann::json label_of(const Grouping& g, std::uint32_t label, std::uint32_t element) {
  const std::int32_t c = g.energy.label_candidate(label);
  if (c < 0) return {{"kind", "singleton"}, {"element", element}};
  const CandidateGroup& cand = g.candidates[static_cast<std::size_t>(c)];
  nlohmann::json j = {
      {"kind", "candidate"}, {"candidate", c}, {"type", group_type_name(cand.type)}, {"members", cand.elements.size()}};
  for (std::size_t i = 0; i < g.groups.size(); ++i)
    if (g.groups[i].candidate == static_cast<std::uint32_t>(c)) j["final_group"] = i;
  return j;
}

std::string describe(const nlohmann::json& label) {
  if (label["kind"] == "singleton") return "alone";
  std::string s = "candidate " + std::to_string(label["candidate"].get<int>()) + " (" +
                  label["type"].get<std::string>() + ", " + std::to_string(label["members"].get<int>()) + " members";
  if (label.contains("final_group")) s += ", final group " + std::to_string(label["final_group"].get<int>());
  return s + ")";
}

}  // namespace

nlohmann::json explain_groups(const mesh::Model& model, const Grouping& g) {
  const LabelingProblem& pb = g.energy.problem;
  const std::vector<std::uint32_t>& labels = g.labeling.label;
  double data = 0, smooth = 0, label_costs = 0;
  const double total = energy(pb, labels, &data, &smooth, &label_costs);
  nlohmann::json out = {
      {"energy",
       {{"total", r6(total)}, {"data", r6(data)}, {"smoothness", r6(smooth)}, {"label_costs", r6(label_costs)}}}};
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t i = 0; i < g.groups.size(); ++i) {
    const FinalGroup& fg = g.groups[i];
    const std::uint32_t label = fg.candidate;
    std::vector<bool> in(pb.sites, false);
    for (const std::uint32_t e : fg.elements) in[static_cast<std::size_t>(g.energy.element_site[e])] = true;
    double d = 0;
    nlohmann::json members = nlohmann::json::array();
    std::vector<std::uint32_t> dissolved = labels;
    for (const std::uint32_t e : fg.elements) {
      const auto p = static_cast<std::size_t>(g.energy.element_site[e]);
      const double own = pb.cost(p, label);
      d += own;
      // Runner-up: the cheapest other label listed at p; the singleton is the one no candidate stands for.
      std::uint32_t best = label, alone = label;
      double best_cost = std::numeric_limits<double>::infinity();
      for (std::size_t k = pb.row_begin[p]; k < pb.row_begin[p + 1]; ++k) {
        const std::uint32_t l = pb.row_labels[k];
        if (l == label) continue;
        if (g.energy.label_candidate(l) < 0) alone = l;
        if (pb.row_costs[k] < best_cost) best_cost = pb.row_costs[k], best = l;
      }
      dissolved[p] = alone;
      nlohmann::json m = {{"element", e}, {"name", model.elements.at(e).name}, {"D", r6(own)}};
      if (best != label) m["runner_up"] = {{"label", label_of(g, best, e)}, {"D", r6(best_cost)}};
      members.push_back(std::move(m));
    }
    double inside = 0, border = 0;
    for (const auto& edge : pb.edges) {
      const bool a = in[edge.p], b = in[edge.q];
      if (a && b)
        inside += edge.weight;
      else if (a != b)
        border += edge.weight;
    }
    double d2 = 0, s2 = 0, h2 = 0;
    const double after = energy(pb, dissolved, &d2, &s2, &h2);
    const CandidateGroup& cand = g.candidates[label];
    groups.push_back({{"group", i},
                      {"candidate", label},
                      {"type", group_type_name(cand.type)},
                      {"region", cand.common_region},
                      {"elements", fg.elements},
                      {"dominance", r6(i < g.group_dominance.size() ? g.group_dominance[i] : 0.0)},
                      {"h", r6(pb.label_cost.empty() ? 0.0 : pb.label_cost[label])},
                      {"D", r6(d)},
                      {"V_inside", r6(inside)},
                      {"V_border", r6(border)},
                      {"dissolve",
                       {{"delta", r6(after - total)},
                        {"data", r6(d2 - data)},
                        {"smoothness", r6(s2 - smooth)},
                        {"label_costs", r6(h2 - label_costs)}}},
                      {"members", std::move(members)}});
  }
  out["groups"] = std::move(groups);
  return out;
}

std::string explain_text(const nlohmann::json& j) {
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof buf, "group %d: %s%s, %zu members (candidate %d), dominance %.3f\n", j["group"].get<int>(),
                j["type"].get<std::string>().c_str(), j["region"].get<bool>() ? " (common region)" : "",
                j["members"].size(), j["candidate"].get<int>(), j["dominance"].get<double>());
  s += buf;
  std::snprintf(buf, sizeof buf, "  h %.4f, D %.4f (members, weighted), V %.4f inside, %.4f across its border\n",
                j["h"].get<double>(), j["D"].get<double>(), j["V_inside"].get<double>(), j["V_border"].get<double>());
  s += buf;
  const nlohmann::json& x = j["dissolve"];
  std::snprintf(buf, sizeof buf,
                "  dissolved (every member alone): energy %+.4f (data %+.4f, smoothness %+.4f, label costs %+.4f)\n",
                x["delta"].get<double>(), x["data"].get<double>(), x["smoothness"].get<double>(),
                x["label_costs"].get<double>());
  s += buf;
  for (const auto& m : j["members"]) {
    std::snprintf(buf, sizeof buf, "  %6d %-40s D %.4f", m["element"].get<int>(), m["name"].get<std::string>().c_str(),
                  m["D"].get<double>());
    s += buf;
    if (m.contains("runner_up")) {
      std::snprintf(buf, sizeof buf, "   runner-up: %s at D %.4f", describe(m["runner_up"]["label"]).c_str(),
                    m["runner_up"]["D"].get<double>());
      s += buf;
    }
    s += "\n";
  }
  return s;
}

}  // namespace gf::gestalt
