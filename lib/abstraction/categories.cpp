// SPDX-License-Identifier: GPL-3.0-or-later
// Building categories and what an abstraction keeps of each (thesis ch. 4); see categories.h.
#include "abstraction/categories.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "core/error.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::norm;
using mesh::sub;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

double r6(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}

// A window's area: its vertex extent in its own plane (PCA).
double window_area(const mesh::Model& m, std::uint32_t id) {
  const Members one = gather_members(m, {id});
  return one.extents[0] * one.extents[1];
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<std::uint32_t> of_class(const mesh::Model& m, const CategoryRules& rules, const std::string& cls) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < m.elements.size(); ++i)
    if (part_class(rules, m.elements[i].label) == cls) out.push_back(i);
  return out;
}

}  // namespace

CategoryRules parse_category_rules(const nlohmann::json& doc, const std::string& where) {
  CategoryRules r;
  try {
    for (const auto& [cls, subs] : doc.at("classes").items())
      for (const auto& s : subs) r.classes[cls].push_back(lower(s.get<std::string>()));
    for (const auto& [code, c] : doc.at("categories").items()) {
      CategoryRule rule;
      rule.code = code;
      rule.name = c.value("name", code);
      if (c.contains("keep"))
        for (const auto& k : c.at("keep")) rule.keep.push_back(k.get<std::string>());
      rule.split_ground_floor = c.value("split_ground_floor", false);
      rule.windows_apart_from_doors = c.value("windows_apart_from_doors", false);
      rule.merge_two_floors = c.value("merge_two_floors", false);
      rule.ground_upper_window_ratio = c.value("ground_upper_window_ratio", 0.0);
      rule.window_to_wall_ratio = c.value("window_to_wall_ratio", 0.0);
      for (const std::string& k : rule.keep)
        if (k != "ground_floor" && !r.classes.count(k))
          throw InputError(where, "category " + code + " keeps unknown class '" + k + "'");
      r.categories[code] = rule;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where, std::string("malformed building categories: ") + e.what());
  }
  return r;
}

std::string part_class(const CategoryRules& rules, const std::string& label) {
  const std::string l = lower(label);
  if (l.empty()) return "";
  for (const char* cls : {"window", "door", "balcony", "dormer", "roof", "wall"}) {
    const auto it = rules.classes.find(cls);
    if (it == rules.classes.end()) continue;
    for (const std::string& s : it->second)
      if (l.find(s) != std::string::npos) return cls;
  }
  return "";
}

Floors floors_of(const mesh::Model& m, const CategoryRules& rules) {
  Floors f;
  struct W {
    double z, lo, hi;
  };
  std::vector<W> w;
  double zmin = INFINITY;
  for (const auto& e : m.elements)
    for (const Vec3& p : e.positions) zmin = std::min(zmin, p[2]);
  std::vector<double> heights;
  for (const std::uint32_t id : of_class(m, rules, "window")) {
    const auto& e = m.elements[id];
    if (e.positions.empty()) continue;
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : e.positions) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]);
    w.push_back({surface_centroid(e)[2], lo, hi});
    heights.push_back(hi - lo);
  }
  if (w.empty()) return f;
  std::sort(w.begin(), w.end(), [](const W& a, const W& b) { return a.z < b.z; });
  const double gap = std::max(0.8, 0.5 * median(heights));
  std::vector<std::vector<W>> bands{{w[0]}};
  for (std::size_t i = 1; i < w.size(); ++i) {
    if (w[i].z - bands.back().back().z > gap) bands.emplace_back();
    bands.back().push_back(w[i]);
  }
  for (const auto& b : bands) {
    double s = 0;
    for (const W& x : b) s += x.z;
    f.bands.push_back(s / static_cast<double>(b.size()));
  }
  double first_lo = INFINITY, first_hi = -INFINITY;
  for (const W& x : bands[0]) first_lo = std::min(first_lo, x.lo), first_hi = std::max(first_hi, x.hi);
  if (bands.size() >= 2 && first_lo - zmin <= 3.0) {
    double next_lo = INFINITY;
    for (const W& x : bands[1]) next_lo = std::min(next_lo, x.lo);
    f.has_ground = true;
    f.ground_line = 0.5 * (first_hi + std::max(next_lo, first_hi));
  }
  return f;
}

nlohmann::json Features::to_json() const {
  return {{"footprint_m2", r6(footprint)},
          {"height_m", r6(height)},
          {"floors", floors},
          {"floor_height_m", r6(floor_height)},
          {"windows", windows},
          {"windows_per_facade", windows_per_facade},
          {"mean_window_area_m2", r6(mean_window_area)},
          {"window_to_wall_ratio", r6(window_to_wall)},
          {"entrances", entrances},
          {"balconies", balconies},
          {"ground_upper_window_ratio", r6(ground_upper_ratio)},
          {"ground_floor_different", ground_floor_different},
          {"roof", roof}};
}

Features features(const mesh::Model& m, const CategoryRules& rules) {
  Features f;
  std::vector<Vec2> xy;
  double zmin = INFINITY, zmax = -INFINITY;
  for (const auto& e : m.elements)
    for (const Vec3& p : e.positions)
      xy.push_back({p[0], p[1]}), zmin = std::min(zmin, p[2]), zmax = std::max(zmax, p[2]);
  if (xy.empty()) return f;
  const std::vector<Vec2> hull = convex_hull_2d(xy);
  for (std::size_t i = 0; i < hull.size(); ++i)
    f.footprint += 0.5 * (hull[i][0] * hull[(i + 1) % hull.size()][1] - hull[(i + 1) % hull.size()][0] * hull[i][1]);
  f.footprint = std::abs(f.footprint);
  f.height = zmax - zmin;

  const Floors fl = floors_of(m, rules);
  f.floors = static_cast<int>(fl.bands.size());
  std::vector<double> steps;
  for (std::size_t i = 1; i < fl.bands.size(); ++i) steps.push_back(fl.bands[i] - fl.bands[i - 1]);
  f.floor_height = median(steps);

  const auto windows = of_class(m, rules, "window");
  f.windows = static_cast<int>(windows.size());
  double window_total = 0, ground_sum = 0, upper_sum = 0;
  int ground_n = 0, upper_n = 0;
  std::vector<std::pair<Vec3, int>> facades;  // unsigned normal, count
  for (const std::uint32_t id : windows) {
    const double a = window_area(m, id);
    window_total += a;
    const bool ground = fl.has_ground && surface_centroid(m.elements[id])[2] < fl.ground_line;
    (ground ? ground_sum : upper_sum) += a;
    ++(ground ? ground_n : upper_n);
    const Vec3 n = gather_members(m, {id}).pca.axes[2];
    std::size_t c = 0;
    while (c < facades.size() && std::abs(mesh::dot(facades[c].first, n)) < std::cos(20.0 * M_PI / 180.0)) ++c;
    if (c == facades.size()) facades.push_back({n, 0});
    ++facades[c].second;
  }
  for (const auto& [n, count] : facades) f.windows_per_facade.push_back(count);
  std::sort(f.windows_per_facade.rbegin(), f.windows_per_facade.rend());
  f.mean_window_area = windows.empty() ? 0.0 : window_total / static_cast<double>(windows.size());
  double wall = 0;
  for (const std::uint32_t id : of_class(m, rules, "wall"))
    wall += surface_area({m.elements[id].positions, m.elements[id].triangles});
  f.window_to_wall = window_total + wall > 0 ? window_total / (window_total + wall) : 0.0;
  f.entrances = static_cast<int>(of_class(m, rules, "door").size());
  f.balconies = static_cast<int>(of_class(m, rules, "balcony").size());
  if (ground_n > 0 && upper_n > 0) f.ground_upper_ratio = (ground_sum / ground_n) / (upper_sum / upper_n);
  f.ground_floor_different = f.ground_upper_ratio > 0 && (f.ground_upper_ratio < 0.8 || f.ground_upper_ratio > 1.25);
  const auto roofs = of_class(m, rules, "roof");
  f.roof = roofs.empty() ? "none" : "flat";
  for (const std::uint32_t id : roofs) {
    const Members one = gather_members(m, {id});
    if (one.soup.positions.size() >= 3 && std::abs(one.pca.axes[2][2]) < std::cos(10.0 * M_PI / 180.0))
      f.roof = "pitched";
  }
  return f;
}

std::vector<Group> constrain_groups(const mesh::Model& m, const std::vector<Group>& groups, const CategoryRules& rules,
                                    const CategoryRule& rule, std::vector<std::string>& notes) {
  const Floors fl = floors_of(m, rules);
  const std::set<std::string> keep(rule.keep.begin(), rule.keep.end());
  auto ground = [&](std::uint32_t id) { return fl.has_ground && surface_centroid(m.elements[id])[2] < fl.ground_line; };
  auto restricted = [](const Group& g, const std::vector<std::uint32_t>& ids, const std::string& suffix) {
    Group out = g;
    out.elements = ids;
    if (!suffix.empty()) out.name = g.display_name() + suffix;
    out.lattice.order.clear(), out.lattice.cells.clear();
    for (std::size_t i = 0; i < g.lattice.order.size(); ++i)
      if (std::binary_search(ids.begin(), ids.end(), g.lattice.order[i]))
        out.lattice.order.push_back(g.lattice.order[i]), out.lattice.cells.push_back(g.lattice.cells[i]);
    return out;
  };
  std::vector<Group> out;
  for (const Group& g : groups) {
    std::vector<std::uint32_t> ids;
    std::size_t kept = 0;
    for (const std::uint32_t id : g.elements) {
      const std::string cls = part_class(rules, m.elements.at(id).label);
      if (keep.count(cls) || (keep.count("ground_floor") && ground(id))) {
        ++kept;
        continue;
      }
      ids.push_back(id);
    }
    if (rule.windows_apart_from_doors) {
      const bool ground_windows = std::any_of(ids.begin(), ids.end(), [&](std::uint32_t id) {
        return part_class(rules, m.elements[id].label) == "window" && ground(id);
      });
      if (ground_windows) {
        const auto before = ids.size();
        ids.erase(std::remove_if(ids.begin(), ids.end(),
                                 [&](std::uint32_t id) { return part_class(rules, m.elements[id].label) == "door"; }),
                  ids.end());
        if (ids.size() != before)
          notes.push_back(g.display_name() + ": " + std::to_string(before - ids.size()) +
                          " doors left apart from its ground-floor windows");
      }
    }
    if (kept) notes.push_back(g.display_name() + ": " + std::to_string(kept) + " parts kept as the category asks");
    if (rule.split_ground_floor && fl.has_ground) {
      std::vector<std::uint32_t> low, high;
      for (const std::uint32_t id : ids) (ground(id) ? low : high).push_back(id);
      if (!low.empty() && !high.empty()) {
        notes.push_back(g.display_name() + ": cut at the ground-floor line (" + std::to_string(low.size()) +
                        " below, " + std::to_string(high.size()) + " above)");
        if (low.size() >= 2) out.push_back(restricted(g, low, ".ground"));
        if (high.size() >= 2) out.push_back(restricted(g, high, ".upper"));
        continue;
      }
    }
    if (ids.size() >= 2) out.push_back(ids.size() == g.elements.size() ? g : restricted(g, ids, ""));
  }
  return out;
}

AbstractResult abstract_in_category(const mesh::Model& m, std::vector<Group> groups, const AbstractOptions& options,
                                    const CategoryRules& rules, const CategoryRule& rule,
                                    std::vector<std::string>& notes, const Features* reference) {
  const Features before = reference ? *reference : features(m, rules);
  AbstractOptions o = options;
  const bool asked = !options.requests.empty();
  for (;;) {
    if (asked && o.requests.empty()) o.strength = 0;  // every asked operation undone: the model as it is
    AbstractResult r = abstract_model(m, groups, o);
    const Features after = features(r.model, rules);
    std::string broken;
    auto outside = [](double b, double a, double tol) { return tol > 0 && b > 0 && std::abs(a / b - 1.0) > tol; };
    if (outside(before.ground_upper_ratio, after.ground_upper_ratio, rule.ground_upper_window_ratio))
      broken = "ground/upper window-area ratio " + std::to_string(after.ground_upper_ratio) + " (was " +
               std::to_string(before.ground_upper_ratio) + ")";
    else if (outside(before.window_to_wall, after.window_to_wall, rule.window_to_wall_ratio))
      broken = "window-to-wall ratio " + std::to_string(after.window_to_wall) + " (was " +
               std::to_string(before.window_to_wall) + ")";
    if (broken.empty()) return r;
    // Undo the last operation that changed windows.
    const OperationRecord* last = nullptr;
    for (const auto& op : r.operations)
      if (op.op != "none" && std::any_of(op.sources.begin(), op.sources.end(), [&](std::uint32_t id) {
            return part_class(rules, m.elements[id].label) == "window";
          }))
        last = &op;
    if (!last) return r;  // nothing left to undo
    notes.push_back(broken + " out of bounds: " + last->group_name + " (" + last->op + ") undone");
    const std::string name = last->group_name;
    if (o.requests.empty()) {
      groups.erase(
          std::remove_if(groups.begin(), groups.end(), [&](const Group& g) { return g.display_name() == name; }),
          groups.end());
    } else {
      o.requests.erase(
          std::remove_if(o.requests.begin(), o.requests.end(),
                         [&](const OperationRequest& q) { return groups.at(q.group).display_name() == name; }),
          o.requests.end());
    }
  }
}

}  // namespace gf::abstraction
