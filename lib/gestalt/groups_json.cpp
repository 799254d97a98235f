// SPDX-License-Identifier: GPL-3.0-or-later
// The groups file of gestalt-group (gestalt/groups_json.h,
// configs/gestalt-groups.schema.json).
#include "gestalt/groups_json.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "core/output.h"
#include "io/geojson.h"
#include "io/json.h"
#include "mesh/vec3.h"

namespace gf::gestalt {

namespace {

using Json = nlohmann::json;

double r6(double v) { return io::round_to(v, 6); }
Json vec(const Vec3& v) { return Json::array({r6(v[0]), r6(v[1]), r6(v[2])}); }

// No negative zero in the steps: a path's step_v is [0, 0, 0] however it was flipped.
Json step(const Vec3& v) {
  Json out = Json::array();
  for (double x : v) out.push_back(r6(x) == 0.0 ? 0.0 : r6(x));
  return out;
}

// `elements` is the candidate's list or, for a final group, the members that kept it.
Json group_json(std::size_t id, const CandidateGroup& candidate, std::uint32_t candidate_index,
                const std::vector<std::uint32_t>& elements, double dominance, double cost) {
  const CandidateGroup c = restrict_group(candidate, elements);
  Json g = {{"id", id},
            {"candidate", candidate_index},
            {"type", group_type_name(c.type)},
            {"elements", c.elements},
            {"order", c.order},
            {"spacing", r6(c.spacing)},
            {"rows", c.rows},
            {"columns", c.columns},
            {"dominance", r6(dominance)},
            {"cost", r6(cost)}};
  if (c.common_region) g["region"] = true;
  if (c.type == GroupType::regularity) {
    g["step_u"] = step(c.step_u);
    g["step_v"] = step(c.step_v);
    Json cells = Json::array();
    for (const auto& cell : c.cells) cells.push_back({cell[0], cell[1]});
    g["cells"] = std::move(cells);
  }
  return g;
}

// ---- reading ----

// Field access that names the offending field ("groups[3].order") in errors.
struct Checker {
  const std::string& where;

  [[noreturn]] void fail(const std::string& what) const { throw InputError(where, what); }

  const Json& field(const Json& object, const char* key, const std::string& at) const {
    if (!object.is_object()) fail(at + ": expected an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(at + ": missing \"" + key + "\"");
    return *it;
  }
  static std::string sub(const std::string& at, const char* key) { return at.empty() ? key : at + "." + key; }

  long long integer(const Json& v, const std::string& at, long long lo, long long hi) const {
    if (!v.is_number_integer()) fail(at + ": expected an integer, got " + v.dump());
    const long long x = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi)
                            ? hi + 1
                            : v.get<long long>();
    if (x < lo || x > hi)
      fail(at + ": " + v.dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  }
  double number(const Json& v, const std::string& at, double lo = -INFINITY, double hi = INFINITY) const {
    if (!v.is_number()) fail(at + ": expected a number, got " + v.dump());
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi))
      fail(at + ": " + v.dump() + " is outside [" + Json(lo).dump() + ", " + Json(hi).dump() + "]");
    return x;
  }
  std::string string(const Json& v, const std::string& at) const {
    if (!v.is_string()) fail(at + ": expected a string, got " + v.dump());
    return v.get<std::string>();
  }
  bool boolean(const Json& v, const std::string& at) const {
    if (!v.is_boolean()) fail(at + ": expected true or false, got " + v.dump());
    return v.get<bool>();
  }
  const Json& array(const Json& v, const std::string& at) const {
    if (!v.is_array()) fail(at + ": expected an array");
    return v;
  }
  Vec3 vec3(const Json& v, const std::string& at) const {
    if (!v.is_array() || v.size() != 3) fail(at + ": expected an array of 3 numbers");
    return {number(v[0], at + "[0]"), number(v[1], at + "[1]"), number(v[2], at + "[2]")};
  }
  std::vector<std::uint32_t> ids(const Json& v, const std::string& at, std::size_t n) const {
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < array(v, at).size(); ++i)
      out.push_back(static_cast<std::uint32_t>(
          integer(v[i], at + "[" + std::to_string(i) + "]", 0, static_cast<long long>(n) - 1)));
    return out;
  }
};

GroupType parse_type(const Checker& c, const Json& v, const std::string& at) {
  const std::string s = c.string(v, at);
  for (GroupType t : {GroupType::proximity, GroupType::similarity, GroupType::regularity})
    if (s == group_type_name(t)) return t;
  c.fail(at + ": \"" + s + "\" is not proximity, similarity or regularity");
}

GroupsEntry parse_entry(const Checker& c, const Json& j, const std::string& at, std::size_t index, std::size_t n) {
  GroupsEntry g;
  g.id = static_cast<std::uint32_t>(c.integer(c.field(j, "id", at), at + ".id", 0, (1LL << 32) - 1));
  if (g.id != index) c.fail(at + ".id: " + std::to_string(g.id) + ", expected its index " + std::to_string(index));
  g.candidate =
      static_cast<std::uint32_t>(c.integer(c.field(j, "candidate", at), at + ".candidate", 0, (1LL << 32) - 1));
  g.type = parse_type(c, c.field(j, "type", at), at + ".type");
  g.elements = c.ids(c.field(j, "elements", at), at + ".elements", n);
  if (g.elements.size() < 2)
    c.fail(at + ": a group needs at least 2 elements, has " + std::to_string(g.elements.size()));
  for (std::size_t i = 1; i < g.elements.size(); ++i)
    if (g.elements[i] <= g.elements[i - 1])
      c.fail(at + ".elements: not sorted without repeats at " + std::to_string(g.elements[i]));
  g.order = c.ids(c.field(j, "order", at), at + ".order", n);
  if (g.type == GroupType::regularity || !g.order.empty()) {
    std::vector<std::uint32_t> sorted = g.order;
    std::sort(sorted.begin(), sorted.end());
    if (sorted != g.elements) c.fail(at + ".order: not a permutation of the group's elements");
  }
  g.spacing = c.number(c.field(j, "spacing", at), at + ".spacing", 0);
  g.rows = static_cast<int>(c.integer(c.field(j, "rows", at), at + ".rows", 0, 1 << 30));
  g.columns = static_cast<int>(c.integer(c.field(j, "columns", at), at + ".columns", 0, 1 << 30));
  g.dominance = c.number(c.field(j, "dominance", at), at + ".dominance", 0, 1);
  g.cost = c.number(c.field(j, "cost", at), at + ".cost", 0);
  if (j.contains("region")) {
    const Json& r = j.at("region");
    if (!r.is_boolean()) c.fail(at + ".region: expected true or false");
    g.region = r.get<bool>();
    if (g.region && g.type != GroupType::similarity) c.fail(at + ".region: only similarity groups have a region");
  }
  const bool any = j.contains("step_u") || j.contains("step_v") || j.contains("cells");
  if (any) {
    if (g.type != GroupType::regularity) c.fail(at + ": step_u, step_v and cells belong to regularity groups only");
    g.has_lattice = true;
    g.step_u = c.vec3(c.field(j, "step_u", at), at + ".step_u");
    g.step_v = c.vec3(c.field(j, "step_v", at), at + ".step_v");
    const Json& cells = c.array(c.field(j, "cells", at), at + ".cells");
    if (cells.size() != g.order.size())
      c.fail(at + ".cells: " + std::to_string(cells.size()) + " cells for " + std::to_string(g.order.size()) +
             " members");
    std::set<std::array<int, 2>> seen;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string ai = at + ".cells[" + std::to_string(i) + "]";
      if (!cells[i].is_array() || cells[i].size() != 2) c.fail(ai + ": expected [row, column]");
      const std::array<int, 2> cell{static_cast<int>(c.integer(cells[i][0], ai + "[0]", 0, g.rows - 1)),
                                    static_cast<int>(c.integer(cells[i][1], ai + "[1]", 0, g.columns - 1))};
      if (!seen.insert(cell).second) c.fail(ai + ": two members in one cell");
      g.cells.push_back(cell);
    }
  }
  return g;
}

std::vector<GroupsEntry> parse_entries(const Checker& c, const Json& doc, const char* key, std::size_t n) {
  std::vector<GroupsEntry> out;
  const Json& list = c.array(c.field(doc, key, ""), key);
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(parse_entry(c, list[i], std::string(key) + "[" + std::to_string(i) + "]", i, n));
  return out;
}

// mesh::describe's centroid without its sampling: area-weighted triangle
// centroids relative to the box centre (the same sums in the same order),
// the vertex mean for an element without area.
Vec3 surface_centroid(const mesh::Element& e) {
  if (e.positions.empty()) return {0, 0, 0};
  Vec3 lo = e.positions[0], hi = lo;
  for (const Vec3& p : e.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const Vec3 o{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  Vec3 first{0, 0, 0};
  double area = 0;
  for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
    const Vec3 a = mesh::sub(e.positions[e.triangles[t]], o), b = mesh::sub(e.positions[e.triangles[t + 1]], o),
               c = mesh::sub(e.positions[e.triangles[t + 2]], o);
    const double s = 0.5 * mesh::norm(mesh::cross(mesh::sub(b, a), mesh::sub(c, a)));
    area += s;
    for (int i = 0; i < 3; ++i) first[i] += s * (a[i] + b[i] + c[i]) / 3.0;
  }
  if (!(area > 0)) {
    Vec3 mean{0, 0, 0};
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) mean[k] += p[k] / static_cast<double>(e.positions.size());
    return mean;
  }
  return {first[0] / area + o[0], first[1] / area + o[1], first[2] / area + o[2]};
}

}  // namespace

Json groups_document(const mesh::Model& model, const Grouping& grouping, const GroupsDocumentInfo& info) {
  const std::size_t n = model.elements.size();
  if (grouping.descriptors.size() != n || grouping.group_of.size() != n || grouping.element_visibility.size() != n)
    throw InputError("groups_document", "the grouping has " + std::to_string(grouping.descriptors.size()) +
                                            " elements, the model " + std::to_string(n));
  Json elements = Json::array();
  for (std::size_t e = 0; e < n; ++e) {
    const auto& d = grouping.descriptors[e];
    elements.push_back({{"id", model.elements[e].id},
                        {"name", model.elements[e].name},
                        {"group", grouping.group_of[e]},
                        {"centroid", vec(d.centroid)},
                        {"bbox", Json::array({vec(d.aabb_min), vec(d.aabb_max)})},
                        {"axes", Json::array({vec(d.axes[0]), vec(d.axes[1]), vec(d.axes[2])})},
                        {"visibility", r6(grouping.element_visibility[e])}});
  }
  const auto& candidates = grouping.candidates;
  Json groups = Json::array(), cands = Json::array();
  for (std::size_t g = 0; g < grouping.groups.size(); ++g) {
    const FinalGroup& f = grouping.groups[g];
    groups.push_back(
        group_json(g, candidates[f.candidate], f.candidate, f.elements, grouping.group_dominance[g], f.cost));
  }
  for (std::size_t c = 0; c < candidates.size(); ++c)
    cands.push_back(group_json(c, candidates[c], static_cast<std::uint32_t>(c), candidates[c].elements,
                               grouping.candidate_dominance.empty() ? 0.0 : grouping.candidate_dominance[c],
                               candidate_cost(grouping.energy, static_cast<std::uint32_t>(c))));
  const ProximityOptions& po = grouping.settings.proximity;
  const CandidateOptions& co = grouping.settings.candidates;
  const EnergyOptions& eo = grouping.settings.energy;
  const VisibilityOptions& vo = grouping.settings.visibility;
  Json parameters = {{"elements", info.elements},
                     {"up", info.up},
                     {"k", po.k},
                     {"proximity_samples", po.samples},
                     {"t_p", r6(grouping.t_p)},
                     {"t_s", r6(co.t_s)},
                     {"t_l", r6(co.t_l)},
                     {"t_angle", r6(co.t_angle)},
                     {"visibility", grouping.visibility},
                     {"views", vo.views},
                     {"rays", vo.rays_per_element},
                     {"energy",
                      {{"singleton_cost", r6(eo.singleton_cost)},
                       {"visibility_floor", r6(eo.visibility_floor)},
                       {"proximity_dissimilarity", r6(eo.proximity_dissimilarity)},
                       {"type_cost", {r6(eo.type_cost[0]), r6(eo.type_cost[1]), r6(eo.type_cost[2])}},
                       {"smoothness", r6(eo.smoothness)},
                       {"smoothness_scale", r6(eo.smoothness_scale)},
                       {"group_cost", r6(eo.group_cost)},
                       {"singleton_label_cost", r6(eo.singleton_label_cost)},
                       {"repetition_allowance", r6(eo.repetition_allowance)},
                       {"total", r6(grouping.labeling.energy)},
                       {"sweeps", grouping.labeling.sweeps}}}};
  if (vo.has_camera)
    parameters["camera"] = {r6(vo.camera_direction[0]), r6(vo.camera_direction[1]), r6(vo.camera_direction[2])};
  return {{"elements", elements},
          {"groups", groups},
          {"candidates", cands},
          {"parameters", parameters},
          {"generator", {{"tool", info.tool}, {"version", info.version}, {"args", info.args}, {"seed", info.seed}}}};
}

// Sorted keys, one array item per line, the generator alone on its line.
std::string dump_groups(const Json& doc) {
  std::string out = "{\n";
  bool first = true;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += Json(it.key()).dump() + ":";
    if (it->is_array()) {
      out += "[";
      for (std::size_t i = 0; i < it->size(); ++i) out += (i ? ",\n" : "\n") + (*it)[i].dump();
      out += it->empty() ? "]" : "\n]";
    } else {
      out += it->dump();
    }
  }
  return out + "\n}\n";
}

GroupsFile parse_groups(std::string_view text, const std::string& where) {
  GroupsFile file;
  file.raw = io::parse_json(text, where);
  const Checker c{where};
  const Json& doc = file.raw;
  if (!doc.is_object()) c.fail("expected a JSON object with elements, groups, candidates, parameters, generator");
  if (!c.field(doc, "generator", "").is_object()) c.fail("generator: expected an object");

  const Json& elements = c.array(c.field(doc, "elements", ""), "elements");
  const std::size_t n = elements.size();
  file.groups = parse_entries(c, doc, "groups", n);
  file.candidates = parse_entries(c, doc, "candidates", n);
  for (std::size_t i = 0; i < file.candidates.size(); ++i)
    if (file.candidates[i].candidate != i)
      c.fail("candidates[" + std::to_string(i) + "].candidate: " + std::to_string(file.candidates[i].candidate) +
             ", expected its own index");
  for (std::size_t g = 0; g < file.groups.size(); ++g) {
    const GroupsEntry& f = file.groups[g];
    const std::string at = "groups[" + std::to_string(g) + "]";
    if (f.candidate >= file.candidates.size())
      c.fail(at + ".candidate: " + std::to_string(f.candidate) + " is not a candidate (there are " +
             std::to_string(file.candidates.size()) + ")");
    const GroupsEntry& cand = file.candidates[f.candidate];
    if (f.type != cand.type) c.fail(at + ".type: differs from its candidate's");
    for (std::uint32_t e : f.elements)
      if (!std::binary_search(cand.elements.begin(), cand.elements.end(), e))
        c.fail(at + ": element " + std::to_string(e) + " is not in its candidate " + std::to_string(f.candidate));
  }

  // Final groups are disjoint; each element names the one it is in.
  std::vector<std::int32_t> member_of(n, -1);
  for (std::size_t g = 0; g < file.groups.size(); ++g)
    for (std::uint32_t e : file.groups[g].elements) {
      if (member_of[e] >= 0)
        c.fail("element " + std::to_string(e) + " is in two final groups: groups[" + std::to_string(member_of[e]) +
               "] and groups[" + std::to_string(g) + "]");
      member_of[e] = static_cast<std::int32_t>(g);
    }
  for (std::size_t i = 0; i < n; ++i) {
    const Json& j = elements[i];
    const std::string at = "elements[" + std::to_string(i) + "]";
    GroupsElement e;
    e.id = static_cast<std::uint32_t>(c.integer(c.field(j, "id", at), at + ".id", 0, (1LL << 32) - 1));
    if (e.id != i)
      c.fail(at + ".id: " + std::to_string(e.id) + ", expected " + std::to_string(i) + " (ids are 0..n-1 in order)");
    e.name = c.string(c.field(j, "name", at), at + ".name");
    e.group = static_cast<std::int32_t>(
        c.integer(c.field(j, "group", at), at + ".group", -1, static_cast<long long>(file.groups.size()) - 1));
    if (e.group != member_of[i])
      c.fail(at + ".group: " + std::to_string(e.group) + ", but " +
             (member_of[i] < 0 ? std::string("no final group lists it")
                               : "groups[" + std::to_string(member_of[i]) + "] lists it"));
    e.centroid = c.vec3(c.field(j, "centroid", at), at + ".centroid");
    const Json& bbox = c.field(j, "bbox", at);
    if (!bbox.is_array() || bbox.size() != 2) c.fail(at + ".bbox: expected [min, max]");
    for (int k = 0; k < 2; ++k) e.bbox[k] = c.vec3(bbox[k], at + ".bbox[" + std::to_string(k) + "]");
    const Json& axes = c.field(j, "axes", at);
    if (!axes.is_array() || axes.size() != 3) c.fail(at + ".axes: expected 3 axes");
    for (int k = 0; k < 3; ++k) e.axes[k] = c.vec3(axes[k], at + ".axes[" + std::to_string(k) + "]");
    e.visibility = c.number(c.field(j, "visibility", at), at + ".visibility", 0, 1);
    file.elements.push_back(std::move(e));
  }

  const Json& p = c.field(doc, "parameters", "");
  if (!p.is_object()) c.fail("parameters: expected an object");
  GroupsParameters& q = file.parameters;
  q.elements = c.string(c.field(p, "elements", "parameters"), "parameters.elements");
  q.up = c.string(c.field(p, "up", "parameters"), "parameters.up");
  if (q.up != "y" && q.up != "z")
    c.fail("parameters.up: expected \"y\" or \"z\" (the axis the model was read with), got \"" + q.up + "\"");
  q.k = static_cast<int>(c.integer(c.field(p, "k", "parameters"), "parameters.k", 1, 1 << 30));
  q.t_p = c.number(c.field(p, "t_p", "parameters"), "parameters.t_p", 0);
  q.t_s = c.number(c.field(p, "t_s", "parameters"), "parameters.t_s", 0, 1);
  q.t_l = c.number(c.field(p, "t_l", "parameters"), "parameters.t_l", 0);
  q.t_angle = c.number(c.field(p, "t_angle", "parameters"), "parameters.t_angle", 0);
  q.visibility = c.boolean(c.field(p, "visibility", "parameters"), "parameters.visibility");
  q.views = static_cast<int>(c.integer(c.field(p, "views", "parameters"), "parameters.views", 1, 1 << 30));
  q.rays = static_cast<int>(c.integer(c.field(p, "rays", "parameters"), "parameters.rays", 1, 1 << 30));
  if (p.contains("camera")) {
    q.has_camera = true;
    q.camera = c.vec3(p["camera"], "parameters.camera");
  }
  return file;
}

GroupsFile read_groups(const std::string& path) { return parse_groups(read_file(path), path); }

void check_groups_match_model(const GroupsFile& file, const mesh::Model& model, const std::string& where) {
  const std::string of = model.source.empty() ? "the model" : model.source;
  if (file.elements.size() != model.elements.size())
    throw InputError(where, "has " + std::to_string(file.elements.size()) + " elements, " + of + " " +
                                std::to_string(model.elements.size()) +
                                ": not made from this model (or not with the same element mode)");
  for (std::size_t i = 0; i < file.elements.size(); ++i) {
    const GroupsElement& f = file.elements[i];
    const mesh::Element& m = model.elements[i];
    if (f.name != m.name)
      throw InputError(where, "element " + std::to_string(i) + " is '" + f.name + "' here, '" + m.name + "' in " + of);
    const double moved = mesh::norm(mesh::sub(surface_centroid(m), f.centroid));
    if (!(moved <= 1e-4))  // the file's 6 decimals are far inside this
      throw InputError(where, "element " + std::to_string(i) + " ('" + f.name + "'): its centroid is " +
                                  Json(r6(moved)).dump() + " m from where " + of + " has it");
  }
}

}  // namespace gf::gestalt
