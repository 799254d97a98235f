// SPDX-License-Identifier: GPL-3.0-or-later
// The abstraction of a grouped model (thesis 3.5, 3.7); see abstract.h.
#include "abstraction/abstract.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>

#include "abstraction/containment.h"
#include "abstraction/embrace.h"
#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "abstraction/openings.h"
#include "abstraction/outside.h"
#include "abstraction/relief.h"
#include "core/error.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::add;
using mesh::dot;
using mesh::norm;
using mesh::normalised;
using mesh::scale;
using mesh::sub;

constexpr double kPlanar = 0.1;    // sigma3 / sigma2 at most for a base shape
constexpr double kThin = 0.25;     // member width / spacing below which a regular group is thin
constexpr double kMaxScale = 3.0;  // a summary that needs more becomes base shape
constexpr double kFarApart = 2.0;  // largest spanning-tree gap / median member diagonal above which nothing is embraced
constexpr double kFrontGap = 0.005;  // metres in front of a filled host's surface

double r6(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}

std::string fixed(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

mesh::Element to_element(const TriangleMesh& m) {
  mesh::Element e;
  e.positions = m.positions;
  e.triangles = m.triangles;
  return e;
}

// The most common non-empty string (alphabetically first on ties), or "".
std::string majority(const std::vector<std::string>& values) {
  std::map<std::string, int> count;
  for (const std::string& v : values)
    if (!v.empty()) ++count[v];
  std::string best;
  int n = 0;
  for (const auto& [v, c] : count)
    if (c > n) best = v, n = c;
  return best;
}

// |hi - lo| of an element's vertices (Members::diagonal of it alone).
double box_diagonal(const mesh::Element& e) {
  if (e.positions.empty()) return 0;
  Vec3 lo = e.positions[0], hi = lo;
  for (const Vec3& p : e.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  return norm(mesh::sub(hi, lo));
}

// Mean width of the members along a direction.
double mean_width(const mesh::Model& model, const std::vector<std::uint32_t>& ids, const Vec3& dir) {
  double sum = 0;
  for (const std::uint32_t id : ids) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : model.elements.at(id).positions)
      lo = std::min(lo, dot(p, dir)), hi = std::max(hi, dot(p, dir));
    if (std::isfinite(lo)) sum += hi - lo;
  }
  return ids.empty() ? 0.0 : sum / static_cast<double>(ids.size());
}

// What one operation makes, before it is put into the model.
struct Made {
  std::vector<mesh::Element> elements;  // names set by the caller
  std::vector<std::uint32_t> kept;      // members left as they are (sorted)
  std::vector<std::uint32_t> absorbed;  // hidden parts an embracing shape buries, replaced with the members (sorted)
  std::string op;                       // "box", ..., "summary", "relief", "none"
  nlohmann::json parameters = nlohmann::json::object();
  std::string reason;
  std::vector<std::string> warnings;
};

class Abstracter {
 public:
  Abstracter(const mesh::Model& model, const AbstractOptions& options)
      : input_(model), options_(options), front_(sky_side(model)), openings_(model, front_) {
    now_.elements = model.elements;
    removed_.assign(model.elements.size(), false);
    host_.assign(model.elements.size(), false);
    inserted_.resize(model.elements.size());
  }

  void run(const Group& given, const OperationRequest* request) {
    for (const std::uint32_t id : given.elements)
      if (id >= input_.elements.size() || (request && removed_[id]))
        throw InputError("", "group " + std::to_string(given.id) + " names element " + std::to_string(id) +
                                 (id >= input_.elements.size() ? ", which the model does not have"
                                                               : ", which an earlier operation replaced"));
    // Automatic: members an earlier shape took in (hidden parts) are gone.
    Group cut;
    const Group& g = [&]() -> const Group& {
      if (std::none_of(given.elements.begin(), given.elements.end(), [&](std::uint32_t id) { return removed_[id]; }))
        return given;
      cut = given;
      cut.elements.clear();
      for (const std::uint32_t id : given.elements)
        if (!removed_[id]) cut.elements.push_back(id);
      cut.lattice = Lattice{};  // a lattice with holes is no lattice to summarize
      if (cut.type == "regularity") cut.type = "similarity";
      return cut;
    }();
    if (g.elements.size() < 2) {
      OperationRecord rec;
      rec.group = g.id;
      rec.group_name = g.display_name();
      rec.transferred_from = g.transferred_from;
      rec.group_type = g.type;
      rec.op = "none";
      rec.reason = "its members were taken in by an earlier shape";
      records_.push_back(std::move(rec));
      return;
    }
    group_ = g.elements;  // what swallowed() never counts as buried
    // Members as they are now (a host filled earlier keeps its fill).
    const mesh::Model& now = now_;
    const Members m = gather_members(now, g.elements);
    Made made = request ? requested(now, g, m, *request) : automatic(now, g, m);

    OperationRecord rec;
    rec.group = g.id;
    rec.group_name = g.display_name();
    rec.transferred_from = g.transferred_from;
    rec.group_type = g.type;
    rec.op = made.op;
    rec.parameters = made.parameters;
    rec.reason = made.reason;
    rec.warnings = made.warnings;
    rec.triangles_before = m.triangles;
    if (made.op == "none") {
      records_.push_back(std::move(rec));
      return;
    }
    // The members replaced: all but those an operation kept as they are.
    for (const std::uint32_t id : g.elements)
      if (std::binary_search(made.kept.begin(), made.kept.end(), id))
        rec.triangles_before -= current_[id].triangle_count();
      else
        rec.sources.push_back(id);
    for (const std::uint32_t id : made.absorbed) {
      rec.sources.push_back(id);
      rec.triangles_before += current_[id].triangle_count();
    }
    if (!made.absorbed.empty()) rec.parameters["absorbed"] = made.absorbed.size();
    const std::vector<std::uint32_t>& sources = rec.sources;
    auto frozen = [&](std::uint32_t id) { return id < options_.frozen.size() && options_.frozen[id]; };
    std::uint32_t outside = UINT32_MAX;
    for (const std::uint32_t id : g.elements)
      if (frozen(id)) outside = id;
    for (const std::uint32_t id : sources)
      for (const std::size_t h : openings_.holes_of(current_[id], g.elements))
        if (!openings_.filled(h) && frozen(openings_.holes()[h].host)) outside = openings_.holes()[h].host;
    if (outside != UINT32_MAX) {
      rec.reason += "; left out: element " + std::to_string(outside) + " ('" + current_[outside].name +
                    "') lies outside the region and would change";
      rec.op = "none";
      rec.sources.clear();
      records_.push_back(std::move(rec));
      return;
    }

    // Holes the members sat in: fill them, and keep what replaces the members
    // in front of those hosts' surfaces.
    // Hosts count on both sides: triangles before and after their fills.
    // With keep_triangles the fills are undone when the whole would grow.
    const OpeningIndex openings_before = options_.keep_triangles ? openings_ : OpeningIndex{};
    std::map<std::uint32_t, mesh::Element> host_copy;
    std::vector<std::size_t> holes;
    std::map<std::uint32_t, std::size_t> host_before;
    for (const std::uint32_t id : sources)
      for (const std::size_t h : openings_.holes_of(current_[id], g.elements)) {
        if (openings_.filled(h)) continue;
        const std::uint32_t host = openings_.holes()[h].host;
        if (removed_[host]) continue;
        host_before.try_emplace(host, current_[host].triangle_count());
        if (options_.keep_triangles) host_copy.try_emplace(host, current_[host]);
        openings_.fill(h, current_[host]);
        host_[host] = true;
        holes.push_back(h);
      }
    for (const auto& [host, before] : host_before) {
      rec.hosts.push_back(host);
      rec.triangles_before += before;
      rec.triangles_after += current_[host].triangle_count();
    }
    rec.holes_filled = holes.size();
    if (options_.keep_triangles) {
      std::size_t after = rec.triangles_after;
      for (const auto& e : made.elements) after += e.triangle_count();
      if (after > rec.triangles_before) {
        openings_ = openings_before;
        for (auto& [host, copy] : host_copy) current_[host] = std::move(copy);
        rec.reason +=
            "; left out: " + std::to_string(after) + " triangles would replace " + std::to_string(rec.triangles_before);
        rec.op = "none";
        rec.sources.clear(), rec.hosts.clear();
        rec.holes_filled = 0, rec.triangles_after = 0;
        records_.push_back(std::move(rec));
        return;
      }
    }
    if (!holes.empty()) keep_in_front(made.elements, holes);

    const std::size_t index = records_.size();
    const std::string base = g.display_name() + "." + made.op;
    std::vector<std::string> labels, materials;
    // Label and material by the members' majority, not the hidden parts taken in.
    for (std::size_t i = 0; i + made.absorbed.size() < sources.size(); ++i)
      labels.push_back(current_[sources[i]].label), materials.push_back(current_[sources[i]].material);
    for (std::size_t i = 0; i < made.elements.size(); ++i) {
      mesh::Element& e = made.elements[i];
      e.name = made.elements.size() > 1 || made.op == "summary" ? base + "." + std::to_string(i) : base;
      if (e.label.empty()) e.label = majority(labels);
      if (e.material.empty()) e.material = majority(materials);
      rec.triangles_after += e.triangle_count();
      rec.results.push_back(e.name);
      nlohmann::json names = nlohmann::json::array();
      for (const std::uint32_t id : sources) names.push_back(input_.elements[id].name);
      nlohmann::json extras = {{"group", g.id}, {"operation", made.op}, {"sources", names}};
      if (g.transferred_from >= 0) extras["transferred_from"] = g.transferred_from;
      if (!e.label.empty()) extras["label"] = e.label;
      inserted_[sources.front()].push_back({std::move(e), index, std::move(extras)});
    }
    for (const std::uint32_t id : sources) removed_[id] = true;
    records_.push_back(std::move(rec));
  }

  // Elements the model has now.
  std::size_t element_count() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < current_.size(); ++i) n += (removed_[i] ? 0 : 1) + inserted_[i].size();
    return n;
  }

  AbstractResult finish() {
    AbstractResult out;
    out.model.source = input_.source;
    out.model.up = input_.up;
    std::uint32_t next_id = static_cast<std::uint32_t>(input_.elements.size());
    for (std::size_t i = 0; i < current_.size(); ++i) {
      if (!removed_[i]) {
        out.model.elements.push_back(current_[i]);
        out.made_by.push_back(host_[i] ? -2 : -1);
        out.extras.emplace_back(nullptr);
      }
      for (auto& ins : inserted_[i]) {
        ins.element.id = next_id++;
        out.model.elements.push_back(std::move(ins.element));
        out.made_by.push_back(static_cast<std::int32_t>(ins.record));
        out.extras.push_back(std::move(ins.extras));
      }
    }
    out.operations = std::move(records_);
    return out;
  }

 private:
  struct Inserted {
    mesh::Element element;
    std::size_t record;
    nlohmann::json extras;
  };

  // Thin members on planes facing different ways (windows of two facades):
  // the clusters of members whose plane normals agree within 20 degrees
  // (unsigned: parallel frames of a bridge, or a front and a back facade,
  // stay together), or one cluster when any member is not thin (depth above
  // 0.35 x its second extent: a column, a box) or all agree. LoD3 windows
  // are flat quads or frames 10-20 cm deep; either way their thinnest axis is
  // their facade's normal.
  std::vector<std::vector<std::uint32_t>> facets(const mesh::Model& now, const Members& m) const {
    std::vector<Vec3> normals;
    std::vector<std::vector<std::uint32_t>> out;
    const double cos_limit = std::cos(20.0 * M_PI / 180.0);
    for (const std::uint32_t id : m.ids) {
      const Members one = gather_members(now, {id});
      if (one.soup.positions.size() < 3 || one.extents[2] > 0.35 * one.extents[1]) return {m.ids};
      const Vec3& n = one.pca.axes[2];
      std::size_t c = 0;
      while (c < normals.size() && std::abs(dot(normals[c], n)) < cos_limit) ++c;
      if (c == normals.size()) normals.push_back(n), out.emplace_back();
      out[c].push_back(id);
    }
    return out;
  }

  // Embracing, one shape per facet (see facets) when the members lie on several planes.
  Made embraced_by_facet(const mesh::Model& now, const Group& g, const Members& m, const std::string& why) {
    const auto parts = facets(now, m);
    if (parts.size() < 2) {
      const EmbraceChoice c = choose_embrace_shape(now, m, g.dominance);
      return embraced(now, m, c.shape, why + c.reason, true);
    }
    Made made;
    made.reason = why + "its thin members lie on " + std::to_string(parts.size()) +
                  " planes facing different ways (normals over 20 degrees apart): one shape per plane";
    std::set<std::string> ops;
    for (const auto& ids : parts) {
      if (ids.size() < 2) {  // one part on its own plane: no group to embrace there
        made.reason += "; " + now.elements[ids[0]].name + " kept (alone facing its way)";
        made.kept.push_back(ids[0]);
        continue;
      }
      const Members part = gather_members(now, ids);
      const EmbraceChoice c = choose_embrace_shape(now, part, g.dominance);
      Made one = embraced(now, part, c.shape, "", true);
      if (one.op == "none") {  // this plane's members stay as they are
        made.reason +=
            "; " + std::to_string(ids.size()) + " kept (" + one.reason.substr(one.reason.rfind(';') + 2) + ")";
        made.kept.insert(made.kept.end(), ids.begin(), ids.end());
        continue;
      }
      ops.insert(one.op);
      for (auto& e : one.elements) made.elements.push_back(std::move(e));
      made.absorbed.insert(made.absorbed.end(), one.absorbed.begin(), one.absorbed.end());
    }
    std::sort(made.kept.begin(), made.kept.end());
    std::sort(made.absorbed.begin(), made.absorbed.end());
    made.absorbed.erase(std::unique(made.absorbed.begin(), made.absorbed.end()), made.absorbed.end());
    made.op = made.elements.empty() ? "none" : (ops.size() == 1 ? *ops.begin() : "embrace");
    made.parameters["planes"] = parts.size();
    return made;
  }

  Made embraced(const mesh::Model& now, const Members& m, EmbraceShape shape, const std::string& why, bool fall_back) {
    Made made;
    // The largest gap on the members' spanning tree: the far-apart test and the wrap's alpha.
    const double gap = fall_back ? wrap_alpha(now, m) : 0.0;
    if (fall_back && m.ids.size() >= 2) {
      // Parts far apart for their size (like buildings across a district) are
      // no cluster a person would draw one shape around: any shape of them
      // is mostly empty space.
      std::vector<double> sizes;
      for (const std::uint32_t id : m.ids) sizes.push_back(box_diagonal(now.elements.at(id)));
      std::nth_element(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2), sizes.end());
      const double median = sizes[sizes.size() / 2];
      if (gap > kFarApart * median) {
        made.op = "none";
        made.reason = why + "; its members lie too far apart to embrace (largest gap on their spanning tree " +
                      fixed(gap) + " m > " + fixed(kFarApart, 0) + " x the median member's " + fixed(median) +
                      " m): left as it is";
        return made;
      }
    }
    // wrap -> hull -> box: the first that has fewer triangles than the members.
    std::vector<EmbraceShape> chain{shape};
    if (fall_back) {
      if (shape == EmbraceShape::wrap) chain.push_back(EmbraceShape::hull);
      if (shape == EmbraceShape::wrap || shape == EmbraceShape::hull) chain.push_back(EmbraceShape::box);
    }
    std::string note;
    for (const EmbraceShape s : chain) {
      if (fall_back && s == EmbraceShape::wrap) {
        // A wrap's facets are about alpha across: skip one that cannot beat the members.
        const double alpha = gap;
        double area = 0;
        try {
          area = surface_area(convex_hull(m.soup.positions));
        } catch (const InputError&) {
          area = 0;
        }
        const double estimate = area / (0.43 * alpha * alpha);
        if (estimate > 2.0 * static_cast<double>(m.triangles)) {
          note += "a wrap at alpha " + fixed(alpha) + " m needs about " + std::to_string(std::lround(estimate)) +
                  " triangles, more than the members' " + std::to_string(m.triangles) + "; ";
          continue;
        }
      }
      Embraced e;
      try {
        e = embrace(now, m, s, front_);
      } catch (const InputError& err) {
        if (!fall_back) throw;
        note += std::string(embrace_shape_name(s)) + " failed (" + err.what() + "); ";
        continue;
      }
      std::vector<std::uint32_t> hidden;
      const std::vector<std::string> buried = swallowed(e.mesh, e.flat, hidden);
      std::size_t absorbed_triangles = 0;
      for (const std::uint32_t id : hidden) absorbed_triangles += current_[id].triangle_count();
      if (!buried.empty()) {
        const std::string what = std::string(embrace_shape_name(s)) + " would bury " + std::to_string(buried.size()) +
                                 " other part" + (buried.size() > 1 ? "s" : "") + " (" + buried[0] +
                                 (buried.size() > 1 ? ", ..." : "") + ")";
        if (fall_back) {
          note += what + "; ";
          continue;
        }
        made.warnings.push_back(what);
      }
      if (fall_back && e.mesh.triangle_count() > m.triangles + absorbed_triangles) {
        note += std::string(embrace_shape_name(s)) + " has " + std::to_string(e.mesh.triangle_count()) +
                " triangles, more than the members' " + std::to_string(m.triangles) + "; ";
        continue;
      }
      made.op = embrace_shape_name(s);
      made.absorbed = std::move(hidden);
      made.parameters["flat"] = e.flat;
      if (s == EmbraceShape::wrap) made.parameters["alpha"] = r6(e.alpha), made.parameters["offset"] = r6(e.offset);
      made.reason = why + (note.empty() ? "" : "; " + note + "so " + made.op);
      made.elements.push_back(to_element(e.mesh));
      return made;
    }
    made.op = "none";
    made.reason = why + "; " + note + "no embracing shape has fewer triangles than the members: left as it is";
    return made;
  }

  // Elements that are not members (nor replaced) that `shape` would hide: an
  // embracing shape must not swallow parts it does not stand for, nor cover
  // the windows of a wall it wraps. Solid shapes: the element's centroid lies
  // inside (deeper than 1 mm). Flat plates: it lies up to 0.5 m behind the
  // plate within its outline, and is smaller than the plate (the wall the
  // plate lies on is not hidden by it).
  // The parts a new shape would bury, by name; those an embracing shape may
  // take in instead (input elements not yet replaced that no viewer sees,
  // AbstractOptions::hidden) go to `hidden` and are not named.
  std::vector<std::string> swallowed(const TriangleMesh& shape, bool flat, std::vector<std::uint32_t>& hidden) const {
    constexpr double tol = 0.001, behind = 0.5;
    const double plate_size = [&] {
      Vec3 lo = shape.positions.empty() ? Vec3{0, 0, 0} : shape.positions[0], hi = lo;
      for (const Vec3& p : shape.positions)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
      return norm(sub(hi, lo));
    }();
    auto hides = [&](const mesh::Element& e) {
      if (e.positions.empty()) return false;
      const Vec3 c = surface_centroid(e);
      if (!flat) return depth_inside(shape, c) > tol;
      Vec3 lo = e.positions[0], hi = lo;
      for (const Vec3& p : e.positions)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
      return norm(sub(hi, lo)) < plate_size && behind_plate(shape, c, behind);
    };
    std::vector<std::string> out;
    for (std::uint32_t i = 0; i < current_.size(); ++i) {
      if (!removed_[i] && !std::binary_search(group_.begin(), group_.end(), i) && hides(current_[i])) {
        if (i < options_.hidden.size() && options_.hidden[i] && !(i < options_.frozen.size() && options_.frozen[i]))
          hidden.push_back(i);
        else
          out.push_back(current_[i].name);
      }
      for (const Inserted& ins : inserted_[i])  // what earlier operations made
        if (hides(ins.element)) out.push_back(ins.element.name);
    }
    return out;
  }

  Made summarized(const mesh::Model& now, const SummaryResult& s, const std::string& why) {
    Made made;
    made.op = "summary";
    made.reason = why;
    made.parameters = {{"direction", summary_direction_name(s.direction)},
                       {"n", s.n},
                       {"k", s.k},
                       {"spacing", r6(s.spacing)},
                       {"length", r6(s.length)},
                       {"extent", r6(s.extent)},
                       {"new_spacing", r6(s.new_spacing)},
                       {"new_length", r6(s.new_length)},
                       {"scale", r6(s.scale)},
                       {"axis_angle_deg", r6(s.max_axis_angle_deg)}};
    if (s.max_axis_angle_deg > 15.0)
      made.warnings.push_back("the scaled principal axis is " + fixed(s.max_axis_angle_deg, 1) +
                              " degrees from the lattice direction (more than 15): exemplars are sheared (3.7.4)");
    if (s.scale > kMaxScale)
      made.warnings.push_back("exemplars are scaled by " + fixed(s.scale, 2) + ", more than " + fixed(kMaxScale, 0));
    for (const Exemplar& ex : s.exemplars) {
      mesh::Element e = ex.element;
      e.label = now.elements[ex.source].label;
      made.elements.push_back(std::move(e));
    }
    return made;
  }

  Made relief(const mesh::Model& now, const Members& m, double depth, const std::string& why, bool plate = true,
              const Vec3& normal = {0, 0, 0}) {
    Made made;
    ReliefOptions ro;
    ro.depth = depth;
    ro.plate = plate;
    ro.normal = normal;
    ro.min_thickness = options_.min_thickness;
    const Relief r = base_shape(now, m, front_, ro);
    made.op = "relief";
    made.reason = why;
    made.parameters = {{"thickness", r6(r.thickness)},
                       {"depth", r6(r.depth)},
                       {"diameter", r6(r.diameter)},
                       {"planarity", r6(r.planarity)},
                       {"raised", r.raised},
                       {"engraved", r.engraved},
                       {"plate", plate}};
    made.elements.push_back(to_element(r.mesh));
    return made;
  }

  // A common-region group: base shape with its surface as the plate. Asked
  // for, a group off its surface throws and the triangles are not checked.
  Made region_relief(const mesh::Model& now, const Group& g, const Members& m, const std::string& why, bool asked) {
    // Openings spread over one wall: any embracing shape of them is a
    // plate over the wall between them, which no artist would draw. The
    // wall is their plate: each opening becomes its outline, raised.
    // The wall's normal from the members' faces: a single row of deep
    // frames is no plane to PCA, yet lies on its wall.
    const Vec3 n = mean_outward_normal(m, front_);
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& q : m.soup.positions) lo = std::min(lo, dot(q, n)), hi = std::max(hi, dot(q, n));
    if (hi - lo > kPlanar * m.diagonal) {
      if (asked)
        throw InputError("", "group " + std::to_string(g.id) + " is not on one surface: " + fixed(hi - lo) +
                                 " m deep, more than " + fixed(kPlanar, 1) + " x its diagonal " + fixed(m.diagonal) +
                                 " m");
      Made none;
      none.op = "none";
      none.reason = why + " " + fixed(hi - lo) + " m deep, more than " + fixed(kPlanar, 1) + " x its diagonal " +
                    fixed(m.diagonal) + " m: not on one surface; left as it is";
      return none;
    }
    Made r =
        relief(now, m, 0, why + ": each opening becomes its outline on the surface (base shape, the surface as plate)",
               false, n);
    if (asked || r.elements.front().triangle_count() <= m.triangles) return r;
    Made none;
    none.op = "none";
    none.reason = why + ": its outlines have " + std::to_string(r.elements.front().triangle_count()) +
                  " triangles, more than the members' " + std::to_string(m.triangles) + "; left as it is";
    return none;
  }

  Made requested(const mesh::Model& now, const Group& g, const Members& m, const OperationRequest& q) {
    const std::string asked = "asked for (--op " + std::to_string(g.id) + ":" + operator_name(q.op) + ")";
    switch (q.op) {
      case Operator::embrace:
        return embraced_by_facet(now, g, m, asked + ": ");
      case Operator::box:
        return embraced(now, m, EmbraceShape::box, asked, false);
      case Operator::aabb:
        return embraced(now, m, EmbraceShape::aabb, asked, false);
      case Operator::obb:
        return embraced(now, m, EmbraceShape::obb, asked, false);
      case Operator::hull:
        return embraced(now, m, EmbraceShape::hull, asked, false);
      case Operator::wrap:
        return embraced(now, m, EmbraceShape::wrap, asked, false);
      case Operator::summary: {
        if (g.type != "regularity")
          throw InputError("", "group " + std::to_string(g.id) + " is a " + g.type +
                                   " group: only regularity groups can be summarized");
        const LatticeAxis axis = lattice_axis(g.lattice, q.direction);
        const int k = q.k > 0 ? q.k : summary_count(axis.cells, options_.strength, g.dominance);
        return summarized(now, summarize(now, g.lattice, axis.direction, k), asked);
      }
      case Operator::relief: {
        if (g.region) return region_relief(now, g, m, asked + ": common-region group", true);
        const double p = planarity(m);
        if (p > kPlanar)
          throw InputError("", "group " + std::to_string(g.id) + " is not on a plane: sigma3/sigma2 = " + fixed(p) +
                                   " (a base shape needs at most " + fixed(kPlanar, 1) + ")");
        return relief(now, m, q.depth, asked);
      }
    }
    return {};
  }

  // The direction options_.summary_direction asks of this lattice.
  SummaryDirection preferred_direction(const Lattice& l) const {
    using D = AbstractOptions::Direction;
    switch (options_.summary_direction) {
      case D::automatic:
        return SummaryDirection::automatic;
      case D::rows:
        return SummaryDirection::rows;
      case D::columns:
        return SummaryDirection::columns;
      case D::horizontal:
      case D::vertical: {
        // Columns go along step_u, rows along step_v: the share of each step that rises.
        auto rise = [](const Vec3& s) {
          const double n = norm(s);
          return n > 0 ? std::abs(s[2]) / n : 1.0;
        };
        if (norm(l.step_v) == 0) return SummaryDirection::automatic;
        const bool columns_flatter = rise(l.step_u) <= rise(l.step_v);
        const bool horizontal = options_.summary_direction == D::horizontal;
        return columns_flatter == horizontal ? SummaryDirection::columns : SummaryDirection::rows;
      }
    }
    return SummaryDirection::automatic;
  }

  Made automatic(const mesh::Model& now, const Group& g, const Members& m) {
    if (g.region) return region_relief(now, g, m, "common-region group (the openings of one surface)", false);
    if (g.type == "regularity" && !g.lattice.cells.empty()) {
      const LatticeAxis axis = lattice_axis(g.lattice, preferred_direction(g.lattice));
      const SummaryDirection dir = axis.direction;
      const double spacing = norm(axis.step);
      const double width = spacing > 0 ? mean_width(now, g.elements, normalised(axis.step, Vec3{1, 0, 0})) : 0.0;
      const double p = planarity(m);
      const bool planar = p <= kPlanar;
      if (planar && spacing > 0 && width < kThin * spacing) {
        const std::string why = "regular group of thin members (width " + fixed(width) + " m < " + fixed(kThin, 2) +
                                " x spacing " + fixed(spacing) + " m) on a plane (sigma3/sigma2 " + fixed(p) +
                                "): base shape (3.5.2)";
        Made r = relief(now, m, 0, why);
        if (r.elements.front().triangle_count() <= m.triangles) return r;
        return embraced_by_facet(now, g, m,
                                 why + ", but the relief has " + std::to_string(r.elements.front().triangle_count()) +
                                     " triangles, more than the members' " + std::to_string(m.triangles) + ": ");
      }
      if (static_cast<int>(g.elements.size()) > options_.summary_above && spacing > 0) {
        const int n = axis.cells;
        const int k = summary_count(n, options_.strength, g.dominance);
        const std::string why = "regular group of " + std::to_string(g.elements.size()) + " > " +
                                std::to_string(options_.summary_above) + ", dominance " + fixed(g.dominance) + ": " +
                                std::to_string(n) + " cells along its " + summary_direction_name(dir) + " become " +
                                std::to_string(k);
        if (k < n) {
          const SummaryResult summary = summarize(now, g.lattice, dir, k);
          const double s_new = summary.scale;
          if (s_new <= kMaxScale) return summarized(now, summary, why);
          if (planar) {
            Made r =
                relief(now, m, 0, why + ", but that needs a scale of " + fixed(s_new, 2) + " > 3: base shape instead");
            if (r.elements.front().triangle_count() <= m.triangles) return r;
          }
          const EmbraceChoice c = choose_embrace_shape(now, m, g.dominance);
          return embraced(now, m, c.shape, why + ", but that needs a scale of " + fixed(s_new, 2) + " > 3: " + c.reason,
                          true);
        }
      }
    }
    return embraced_by_facet(now, g, m, g.type + " group: ");
  }

  // Moves each new element so its front-most point lies kFrontGap in front
  // of the surfaces of the filled holes near it (centroids within 0.5 m of
  // its box), along their mean outward normal.
  void keep_in_front(std::vector<mesh::Element>& made, const std::vector<std::size_t>& holes) const {
    for (mesh::Element& e : made) {
      if (e.positions.empty()) continue;
      Vec3 lo = e.positions[0], hi = lo;
      for (const Vec3& p : e.positions)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
      std::vector<std::size_t> near;
      for (const std::size_t h : holes) {
        const Vec3& c = openings_.holes()[h].centroid;
        bool inside = true;
        for (int k = 0; k < 3; ++k) inside = inside && c[k] >= lo[k] - 0.5 && c[k] <= hi[k] + 0.5;
        if (inside) near.push_back(h);
      }
      if (near.empty()) continue;
      Vec3 n{0, 0, 0};
      for (const std::size_t h : near) n = add(n, openings_.holes()[h].normal);
      if (norm(n) < 0.5 * static_cast<double>(near.size())) continue;  // hosts facing many ways: leave as made
      n = normalised(n, Vec3{0, 0, 1});
      double level = -INFINITY, front = -INFINITY;
      for (const std::size_t h : near) level = std::max(level, dot(openings_.holes()[h].centroid, n));
      for (const Vec3& p : e.positions) front = std::max(front, dot(p, n));
      if (front >= level + kFrontGap) continue;
      const Vec3 shift = scale(n, level + kFrontGap - front);
      for (Vec3& p : e.positions) p = add(p, shift);
    }
  }

  const mesh::Model& input_;
  const AbstractOptions& options_;
  FrontOf front_;
  std::vector<std::uint32_t> group_;  // the group being abstracted, sorted
  OpeningIndex openings_;
  mesh::Model now_;                                      // the model as operations have left it so far
  std::vector<mesh::Element>& current_ = now_.elements;  // its elements, by input id (replaced ones stay until finish)
  std::vector<bool> removed_, host_;
  std::vector<std::vector<Inserted>> inserted_;
  std::vector<OperationRecord> records_;
};

}  // namespace

bool parse_operator(const std::string& s, Operator& op) {
  static const std::map<std::string, Operator> names = {
      {"embrace", Operator::embrace}, {"box", Operator::box},           {"aabb", Operator::aabb},
      {"obb", Operator::obb},         {"hull", Operator::hull},         {"wrap", Operator::wrap},
      {"summary", Operator::summary}, {"summarize", Operator::summary}, {"relief", Operator::relief},
      {"base", Operator::relief}};
  const auto it = names.find(s);
  if (it == names.end()) return false;
  op = it->second;
  return true;
}

const char* operator_name(Operator op) {
  switch (op) {
    case Operator::embrace:
      return "embrace";
    case Operator::box:
      return "box";
    case Operator::aabb:
      return "aabb";
    case Operator::obb:
      return "obb";
    case Operator::hull:
      return "hull";
    case Operator::wrap:
      return "wrap";
    case Operator::summary:
      return "summary";
    case Operator::relief:
      return "relief";
  }
  return "embrace";
}

bool parse_summary_preference(const std::string& s, AbstractOptions::Direction& d) {
  using D = AbstractOptions::Direction;
  if (s == "auto") return d = D::automatic, true;
  if (s == "rows") return d = D::rows, true;
  if (s == "columns") return d = D::columns, true;
  if (s == "horizontal") return d = D::horizontal, true;
  if (s == "vertical") return d = D::vertical, true;
  return false;
}

AbstractResult abstract_model(const mesh::Model& model, const std::vector<Group>& groups,
                              const AbstractOptions& options) {
  Abstracter a(model, options);
  // Rising dominance, ties by id: hidden groups first (3.2, 3.6.3).
  auto key = [&](std::uint32_t g) { return groups[g].cost >= 0 ? groups[g].cost : groups[g].dominance; };
  auto by_dominance = [&](std::uint32_t x, std::uint32_t y) {
    return key(x) < key(y) || (key(x) == key(y) && groups[x].id < groups[y].id);
  };
  if (options.requests.empty()) {
    if (options.strength <= 0) return a.finish();
    std::vector<std::uint32_t> order(groups.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), by_dominance);
    for (const std::uint32_t g : order) {
      if (options.stop_at_elements > 0 && a.element_count() <= options.stop_at_elements) break;
      a.run(groups[g], nullptr);
    }
  } else {
    std::vector<std::size_t> order(options.requests.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (const auto& q : options.requests)
      if (q.group >= groups.size()) throw InputError("", "there is no group " + std::to_string(q.group));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return by_dominance(options.requests[x].group, options.requests[y].group);
    });
    for (const std::size_t i : order) a.run(groups[options.requests[i].group], &options.requests[i]);
  }
  return a.finish();
}

}  // namespace gf::abstraction
