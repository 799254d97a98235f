// SPDX-License-Identifier: GPL-3.0-or-later
// Level-of-detail chains (thesis 3.7.2); see chain.h.
#include "lod/chain.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "abstraction/geometry.h"
#include "abstraction/gestalt_groups.h"
#include "abstraction/members.h"
#include "core/rng.h"
#include "gestalt/visibility.h"
#include "mesh/pca.h"
#include "mesh/vec3.h"

namespace gf::lod {

namespace {

double model_area(const mesh::Model& m) {
  double a = 0;
  for (const auto& e : m.elements) a += abstraction::surface_area({e.positions, e.triangles});
  return a;
}

// Costs to the eye: tau-bar x the group's share of the surface area.
void set_costs(const mesh::Model& m, std::vector<abstraction::Group>& groups) {
  const double total = std::max(model_area(m), 1e-12);
  for (auto& g : groups) {
    double a = 0;
    for (const std::uint32_t id : g.elements)
      a += abstraction::surface_area({m.elements.at(id).positions, m.elements.at(id).triangles});
    g.cost = g.dominance * a / total;
  }
}

// A group's members inside the region (a lattice keeps their cells, moved
// to start at row and column 0); false when fewer than two are left.
bool cut_to_region(abstraction::Group& g, const std::vector<bool>& region) {
  std::vector<std::uint32_t> kept;
  for (const std::uint32_t id : g.elements)
    if (region.at(id)) kept.push_back(id);
  if (kept.size() == g.elements.size()) return true;
  if (kept.size() < 2) return false;
  g.elements = kept;
  if (!g.lattice.order.empty()) {
    abstraction::Lattice cut = g.lattice;
    cut.order.clear(), cut.cells.clear();
    int r0 = INT32_MAX, c0 = INT32_MAX, r1 = INT32_MIN, c1 = INT32_MIN;
    for (std::size_t i = 0; i < g.lattice.order.size(); ++i)
      if (region.at(g.lattice.order[i])) {
        cut.order.push_back(g.lattice.order[i]);
        cut.cells.push_back(g.lattice.cells[i]);
        r0 = std::min(r0, g.lattice.cells[i][0]), r1 = std::max(r1, g.lattice.cells[i][0]);
        c0 = std::min(c0, g.lattice.cells[i][1]), c1 = std::max(c1, g.lattice.cells[i][1]);
      }
    for (auto& c : cut.cells) c = {c[0] - r0, c[1] - c0};
    cut.rows = r1 - r0 + 1, cut.columns = c1 - c0 + 1;
    g.lattice = std::move(cut);
  }
  return true;
}

// A group that alone would remove more than twice what the level should
// (`needed` elements) is cut into runs of needed + 1 neighbours along the
// main axis of its members' centres, so a level embraces no more than it
// must: a row of 15 houses goes a few at a time, level after level, instead
// of into one hull at once. Regularity groups (summaries keep their count)
// and common-region groups (one outline per opening) stay whole. `made`:
// the indices of the runs in the result.
std::vector<abstraction::Group> in_runs(const mesh::Model& m, std::vector<abstraction::Group> groups,
                                        std::size_t needed, std::vector<std::size_t>& made) {
  std::vector<abstraction::Group> out;
  made.clear();
  const std::size_t run = needed + 1;
  for (auto& g : groups) {
    if (g.type == "regularity" || g.region || g.elements.size() - 1 <= 2 * needed) {
      out.push_back(std::move(g));
      continue;
    }
    std::vector<mesh::Vec3> centres;
    for (const std::uint32_t id : g.elements) centres.push_back(abstraction::surface_centroid(m.elements.at(id)));
    const mesh::PointPca pca = mesh::point_pca(centres);
    std::vector<std::size_t> order(g.elements.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto along = [&](std::size_t i) { return mesh::dot(mesh::sub(centres[i], pca.mean), pca.axes[0]); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return along(a) < along(b); });
    std::size_t runs = order.size() / run;
    if (order.size() % run == 1)
      runs = std::max<std::size_t>(runs, 1);  // a lone last member joins the run before
    else if (order.size() % run > 1)
      ++runs;
    for (std::size_t j = 0; j < runs; ++j) {
      abstraction::Group part = g;
      part.name = g.display_name() + ".run" + std::to_string(j);
      part.elements.clear();
      const std::size_t from = j * run, to = j + 1 == runs ? order.size() : std::min(order.size(), from + run);
      for (std::size_t i = from; i < to; ++i) part.elements.push_back(g.elements[order[i]]);
      std::sort(part.elements.begin(), part.elements.end());
      made.push_back(out.size());
      out.push_back(std::move(part));
    }
  }
  return out;
}

mesh::Model renumbered(mesh::Model m) {
  for (std::uint32_t i = 0; i < m.elements.size(); ++i) m.elements[i].id = i;
  return m;
}

// The t_p group_model uses on `m`: proximity_threshold reads only the
// elements' boxes, so no grouping is needed for it.
double grouping_threshold(const mesh::Model& m, const gestalt::CandidateOptions& options) {
  std::vector<mesh::Descriptor> boxes(m.elements.size());
  for (std::size_t i = 0; i < m.elements.size(); ++i) {
    const auto& ps = m.elements[i].positions;
    if (ps.empty()) continue;
    boxes[i].aabb_min = boxes[i].aabb_max = ps[0];
    for (const mesh::Vec3& p : ps)
      for (int k = 0; k < 3; ++k)
        boxes[i].aabb_min[k] = std::min(boxes[i].aabb_min[k], p[k]),
        boxes[i].aabb_max[k] = std::max(boxes[i].aabb_max[k], p[k]);
  }
  return gestalt::proximity_threshold(boxes, options);
}

// One attempt at a level: `groups` found on `current` (n elements) cut to
// the region, split into runs, ordered by their cost to the eye and
// abstracted until at most ao.stop_at_elements are left.
struct Attempt {
  abstraction::AbstractResult result;
  std::size_t groups = 0;
  std::vector<std::string> notes;
};

Attempt attempt_step(const mesh::Model& current, std::vector<abstraction::Group> groups,
                     abstraction::AbstractOptions ao, const std::vector<bool>& region, int k, const ChainOptions& o,
                     const abstraction::Features& reference, Progress& progress) {
  const std::size_t n = current.elements.size();
  if (!region.empty()) {
    // Groups cut to their members inside the region; what lies outside is frozen.
    std::vector<abstraction::Group> inside;
    for (auto& g : groups)
      if (cut_to_region(g, region)) inside.push_back(std::move(g));
    groups = std::move(inside);
    ao.frozen.resize(region.size());
    for (std::size_t i = 0; i < region.size(); ++i) ao.frozen[i] = !region[i];
  }
  std::vector<std::size_t> runs;
  groups = in_runs(current, std::move(groups), std::max<std::size_t>(1, n - ao.stop_at_elements), runs);
  if (!runs.empty() && o.grouping.visibility) {
    // Each run is seen as itself (the camera's view where there is one):
    // its own dominance, so the runs a viewer sees least go first.
    std::vector<std::vector<std::uint32_t>> lists;
    for (const std::size_t i : runs) lists.push_back(groups[i].elements);
    gestalt::VisibilityOptions vo = o.grouping.settings.visibility;
    vo.seed = derive_seed(o.grouping.seed, "visibility");
    const std::vector<double> d = gestalt::group_dominance(current, lists, vo, progress);
    for (std::size_t j = 0; j < runs.size(); ++j) groups[runs[j]].dominance = d[j];
  }
  set_costs(current, groups);
  ao.strength = o.strength;
  if (!o.directions.empty()) ao.summary_direction = o.directions[std::min<std::size_t>(k, o.directions.size() - 1)];
  ao.keep_triangles = true;
  ao.summary_above = o.summary_above;
  Attempt a;
  if (o.category && o.rules) {
    groups = abstraction::constrain_groups(current, groups, *o.rules, *o.category, a.notes);
    a.result = abstraction::abstract_in_category(current, groups, ao, *o.rules, *o.category, a.notes, &reference);
  } else {
    a.result = abstraction::abstract_model(current, groups, ao);
  }
  a.groups = groups.size();
  return a;
}

// `second` made from renumbered(first.model), as one result from the model
// `first` was made from: operations in turn, made_by, extras and the ids of
// untouched parts (the first model's indices) followed back through both.
abstraction::AbstractResult then(abstraction::AbstractResult first, abstraction::AbstractResult second) {
  abstraction::AbstractResult out;
  const auto offset = static_cast<std::int32_t>(first.operations.size());
  out.operations = std::move(first.operations);
  for (auto& op : second.operations) out.operations.push_back(std::move(op));
  out.model = std::move(second.model);
  for (std::size_t j = 0; j < out.model.elements.size(); ++j) {
    const std::int32_t made = second.made_by[j];
    if (made >= 0) {
      out.made_by.push_back(made + offset);
      out.extras.push_back(std::move(second.extras[j]));
      continue;
    }
    const std::uint32_t i = out.model.elements[j].id;  // index into first.model
    const std::int32_t before = first.made_by.at(i);
    out.made_by.push_back(before >= 0 ? before : std::min(made, before));  // -2 where either filled it
    out.extras.push_back(std::move(first.extras[i]));
    out.model.elements[j].id = first.model.elements[i].id;
  }
  return out;
}

}  // namespace

std::size_t triangle_count(const mesh::Model& model) {
  std::size_t t = 0;
  for (const auto& e : model.elements) t += e.triangle_count();
  return t;
}

Chain build_chain(const mesh::Model& level0, const std::vector<abstraction::Group>& first_groups, bool first_grouped,
                  const ChainOptions& o, Progress& progress) {
  Chain chain;
  Level zero;
  zero.model = renumbered(level0);
  zero.extras.assign(zero.model.elements.size(), nullptr);
  chain.levels.push_back(std::move(zero));
  const int bound = o.levels > 0 ? o.levels : o.max_levels;
  std::vector<bool> region = o.region;  // of the current level's elements
  const abstraction::Features reference =
      o.category && o.rules ? abstraction::features(chain.levels.front().model, *o.rules) : abstraction::Features{};
  for (int k = 0;; ++k) {
    const mesh::Model& current = chain.levels.back().model;
    const std::size_t n = current.elements.size();
    if (o.target_elements > 0 && n <= o.target_elements) return chain.stop = "target_elements", chain;
    if (o.target_triangles > 0 && triangle_count(current) <= o.target_triangles)
      return chain.stop = "target_triangles", chain;
    if (k >= bound) return chain.stop = o.levels > 0 ? "levels" : "max_levels", chain;
    if (n < 2) return chain.stop = "no_progress", chain;

    abstraction::AbstractOptions ao;
    ao.stop_at_elements = static_cast<std::size_t>(std::floor((1.0 - o.step) * static_cast<double>(n)));
    Attempt best;
    if (k == 0 && first_grouped) {
      ao.hidden = o.first_hidden;
      best = attempt_step(current, first_groups, ao, region, k, o, reference, progress);
    } else {
      const gestalt::Grouping grouping = gestalt::group_model(current, o.grouping, progress);
      ao.hidden = abstraction::hidden_of(grouping);
      best = attempt_step(current, abstraction::groups_of(grouping), ao, region, k, o, reference, progress);
    }
    // Forced steps: where the level's groups cannot make the step, what is
    // left is grouped again at twice, four, ... times the proximity
    // threshold and abstracted further (chain.h).
    double scale = 1.0;
    const double t_p = o.coarsen > 0 ? grouping_threshold(current, o.grouping.settings.candidates) : 0.0;
    for (int c = 1; c <= o.coarsen && best.result.model.elements.size() > ao.stop_at_elements; ++c) {
      const bool moved = best.result.model.elements.size() < n;
      const mesh::Model left = moved ? renumbered(best.result.model) : current;
      std::vector<bool> left_region;
      if (!region.empty()) {
        left_region.assign(left.elements.size(), true);
        for (std::size_t j = 0; j < left.elements.size(); ++j)
          if (!moved || best.result.made_by[j] < 0)
            left_region[j] = region.at(moved ? best.result.model.elements[j].id : static_cast<std::uint32_t>(j));
      }
      gestalt::GroupingOptions coarse = o.grouping;
      coarse.settings.candidates.t_p = std::ldexp(t_p, c);
      const gestalt::Grouping grouping = gestalt::group_model(left, coarse, progress);
      abstraction::AbstractOptions more = ao;
      more.hidden = abstraction::hidden_of(grouping);
      Attempt a = attempt_step(left, abstraction::groups_of(grouping), more, left_region, k, o, reference, progress);
      if (a.result.model.elements.size() >= left.elements.size()) continue;
      scale = std::ldexp(1.0, c);
      if (moved) {
        a.result = then(std::move(best.result), std::move(a.result));
        a.groups += best.groups;
        best.notes.insert(best.notes.end(), a.notes.begin(), a.notes.end());
        a.notes = std::move(best.notes);
      }
      best = std::move(a);
    }
    abstraction::AbstractResult& r = best.result;
    if (r.model.elements.size() >= n) return chain.stop = "no_progress", chain;
    if (!region.empty()) {
      // Untouched elements keep their ids (the level before's indices); new parts come from the region.
      std::vector<bool> next_region(r.model.elements.size(), true);
      for (std::size_t j = 0; j < r.model.elements.size(); ++j)
        if (r.made_by[j] < 0) next_region[j] = region.at(r.model.elements[j].id);
      region = std::move(next_region);
    }
    Level next;
    next.groups = best.groups;
    next.proximity_scale = scale;
    next.category_notes = std::move(best.notes);
    next.model = renumbered(std::move(r.model));
    next.operations = std::move(r.operations);
    next.extras = std::move(r.extras);
    // Per part: what made it, not every source's name (the level file would outgrow the one before).
    for (auto& x : next.extras)
      if (x.is_object()) {
        x["level"] = k + 1;
        if (x.contains("sources")) x["source_count"] = x["sources"].size(), x.erase("sources");
      }
    chain.levels.push_back(std::move(next));
  }
}

}  // namespace gf::lod
