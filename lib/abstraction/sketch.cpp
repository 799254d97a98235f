// SPDX-License-Identifier: GPL-3.0-or-later
// Strokes: which group a sketch means and what to do with it (thesis 3.5.2-3.5.3); see sketch.h.
#include "abstraction/sketch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "core/error.h"
#include "gestalt/visibility.h"
#include "mesh/vec3.h"

namespace gf::abstraction {

namespace {

using mesh::dot;
using mesh::norm;
using mesh::sub;

constexpr int kMaskSide = 320;  // longer side of the masks, pixels

std::string fixed(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double dist2(const Pixel2& a, const Pixel2& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

double polyline_length(const std::vector<Pixel2>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += dist2(p[i - 1], p[i]);
  return l;
}

double polygon_area(const std::vector<Pixel2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    a += p[i][0] * p[(i + 1) % p.size()][1] - p[(i + 1) % p.size()][0] * p[i][1];
  return 0.5 * std::abs(a);
}

// Even-odd fill of a closed polyline (a drawn loop may be concave or cross itself).
void fill_loop(Mask& m, const std::vector<Pixel2>& loop) {
  if (loop.size() < 3) return;
  double y0 = INFINITY, y1 = -INFINITY;
  for (const Pixel2& p : loop) y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
  for (int j = std::max(0, static_cast<int>(std::floor(y0)));
       j < std::min(m.height(), static_cast<int>(std::ceil(y1)) + 1); ++j) {
    const double y = j + 0.5;
    std::vector<double> xs;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Pixel2 &a = loop[i], &b = loop[(i + 1) % loop.size()];
      if ((a[1] <= y) != (b[1] <= y)) xs.push_back(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
      for (int i = std::max(0, static_cast<int>(std::ceil(xs[k] - 0.5)));
           i <= std::min(m.width() - 1, static_cast<int>(std::floor(xs[k + 1] - 0.5))); ++i)
        m.set(i, j);
  }
}

// Points along a polyline, about one per pixel.
std::vector<Pixel2> resampled(const std::vector<Pixel2>& p) {
  std::vector<Pixel2> out;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil(dist2(p[i], p[i + 1]))));
    for (int k = 0; k < n; ++k)
      out.push_back({p[i][0] + (p[i + 1][0] - p[i][0]) * k / n, p[i][1] + (p[i + 1][1] - p[i][1]) * k / n});
  }
  if (!p.empty()) out.push_back(p.back());
  return out;
}

io::Camera scaled(const io::Camera& c, double s) {
  io::Camera out = c;
  out.width = std::max(8, static_cast<int>(std::lround(c.width * s)));
  out.height = std::max(8, static_cast<int>(std::lround(c.height * s)));
  return out;
}

}  // namespace

// The camera's ID buffer: per pixel the nearest element, or among parts
// met within 1 % of the scene's radius of it the smallest (coplanar layers).
IdBuffer id_buffer(const mesh::Model& model, const io::Camera& cam) {
  IdBuffer b;
  b.w = cam.width, b.h = cam.height;
  b.id.assign(static_cast<std::size_t>(b.w) * b.h, -1);
  b.depth.assign(b.id.size(), INFINITY);
  std::vector<double> area(model.elements.size());
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    area[e] = surface_area({model.elements[e].positions, model.elements[e].triangles});
    for (const Vec3& p : model.elements[e].positions)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  const double tol = 0.01 * 0.5 * norm(sub(hi, lo));
  const gestalt::detail::ElementScene scene(model);
  const io::CameraVec3 f = cam.forward();
  std::vector<std::uint32_t> hits;
  std::vector<double> dist;
  for (int j = 0; j < b.h; ++j)
    for (int i = 0; i < b.w; ++i) {
      io::CameraVec3 o, d;
      io::pixel_ray(cam, i + 0.5, j + 0.5, o, d);
      hits.clear(), dist.clear();
      scene.all_hits({o[0], o[1], o[2]}, {d[0], d[1], d[2]}, hits, dist);
      if (hits.empty()) continue;
      const double near = *std::min_element(dist.begin(), dist.end());
      std::int64_t best = -1;
      for (std::size_t k = 0; k < hits.size(); ++k)
        if (dist[k] <= near + tol && (best < 0 || area[hits[k]] < area[static_cast<std::size_t>(best)] ||
                                      (area[hits[k]] == area[static_cast<std::size_t>(best)] && hits[k] < best)))
          best = hits[k];
      std::size_t at = static_cast<std::size_t>(j) * b.w + i;
      b.id[at] = static_cast<std::int32_t>(best);
      double t = near;
      for (std::size_t k = 0; k < hits.size(); ++k)
        if (static_cast<std::int64_t>(hits[k]) == best) t = dist[k];
      b.depth[at] =
          t * (d[0] * f[0] + d[1] * f[1] + d[2] * f[2]) +
          ((o[0] - cam.position[0]) * f[0] + (o[1] - cam.position[1]) * f[1] + (o[2] - cam.position[2]) * f[2]);
    }
  return b;
}

const char* stroke_kind_name(StrokeKind k) {
  switch (k) {
    case StrokeKind::line:
      return "line";
    case StrokeKind::closed:
      return "closed";
    case StrokeKind::zigzag:
      return "zigzag";
  }
  return "line";
}

Sketch parse_sketch(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object() || !doc.contains("camera")) throw InputError(where, "the strokes file has no camera");
  Sketch s;
  s.camera = io::parse_camera(doc.at("camera"), where);
  if (!doc.contains("strokes") || !doc.at("strokes").is_array() || doc.at("strokes").empty())
    throw InputError(where, "the strokes file has no strokes");
  double last_t = -INFINITY;
  for (std::size_t i = 0; i < doc.at("strokes").size(); ++i) {
    const auto& js = doc.at("strokes")[i];
    const std::string at = "stroke " + std::to_string(i);
    if (!js.is_object() || !js.contains("points") || !js.at("points").is_array())
      throw InputError(where, at + ": no points");
    Stroke st;
    for (const auto& p : js.at("points")) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        throw InputError(where, at + ": a point is not [x, y]");
      const double x = p[0].get<double>(), y = p[1].get<double>();
      if (!std::isfinite(x) || !std::isfinite(y)) throw InputError(where, at + ": a point is not finite");
      if (x < 0 || y < 0 || x > s.camera.width || y > s.camera.height)
        throw InputError(where, at + ": point (" + fixed(x, 1) + ", " + fixed(y, 1) + ") lies off the " +
                                    std::to_string(s.camera.width) + " x " + std::to_string(s.camera.height) +
                                    " image");
      st.points.push_back({x, y});
    }
    if (st.points.size() < 2) throw InputError(where, at + ": a stroke needs at least 2 points");
    if (!js.contains("t") || !js.at("t").is_array() || js.at("t").size() != st.points.size())
      throw InputError(where, at + ": \"t\" needs one time (seconds) per point");
    for (const auto& t : js.at("t")) {
      if (!t.is_number() || !std::isfinite(t.get<double>()))
        throw InputError(where, at + ": a time is not a finite number");
      const double v = t.get<double>();
      if (v < last_t)
        throw InputError(where, at + ": times go back (" + fixed(v) + " s after " + fixed(last_t) + " s)");
      st.t.push_back(last_t = v);
    }
    s.strokes.push_back(std::move(st));
  }
  return s;
}

StrokeKind classify_stroke(const Stroke& st, double diagonal) {
  std::vector<Pixel2> p{st.points.front()};
  for (const Pixel2& q : st.points)
    if (dist2(q, p.back()) >= 0.005 * diagonal) p.push_back(q);
  if (p.size() == 1 || dist2(st.points.back(), p.back()) > 0) p.push_back(st.points.back());
  const double length = polyline_length(st.points);
  if (length > 0 && dist2(st.points.front(), st.points.back()) <= 0.1 * length && p.size() >= 3)
    return StrokeKind::closed;
  int turns = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const double ax = p[i][0] - p[i - 1][0], ay = p[i][1] - p[i - 1][1], bx = p[i + 1][0] - p[i][0],
                 by = p[i + 1][1] - p[i][1];
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    if (la > 0 && lb > 0 && (ax * bx + ay * by) / (la * lb) < std::cos(120.0 * M_PI / 180.0)) ++turns;
  }
  return turns >= 3 ? StrokeKind::zigzag : StrokeKind::line;
}

std::vector<StrokeSet> stroke_sets(const Sketch& s) {
  const double diagonal = std::hypot(s.camera.width, s.camera.height);
  std::vector<StrokeSet> sets;
  for (std::size_t i = 0; i < s.strokes.size(); ++i) {
    bool join = false;
    if (!sets.empty()) {
      const Stroke& prev = s.strokes[sets.back().strokes.back()];
      if (s.strokes[i].t.front() - prev.t.back() <= 1.0)
        for (const std::size_t k : sets.back().strokes)
          for (const Pixel2& q : s.strokes[k].points)
            join = join || dist2(q, s.strokes[i].points.front()) <= 0.03 * diagonal;
    }
    if (!join) sets.emplace_back();
    sets.back().strokes.push_back(i);
  }
  for (StrokeSet& set : sets) {
    bool all_closed = true, any_zigzag = false;
    std::vector<Pixel2> pts;
    for (const std::size_t k : set.strokes) {
      const StrokeKind kind = classify_stroke(s.strokes[k], diagonal);
      all_closed = all_closed && kind == StrokeKind::closed;
      any_zigzag = any_zigzag || kind == StrokeKind::zigzag;
      pts.insert(pts.end(), s.strokes[k].points.begin(), s.strokes[k].points.end());
    }
    set.kind = any_zigzag ? StrokeKind::zigzag : (all_closed ? StrokeKind::closed : StrokeKind::line);
    for (const Pixel2& p : pts)
      set.centre[0] += p[0] / static_cast<double>(pts.size()), set.centre[1] += p[1] / static_cast<double>(pts.size());
    set.area = polygon_area(convex_hull_2d(pts));
  }
  return sets;
}

SketchIntent interpret_sketch(const mesh::Model& model, const std::vector<Group>& groups, const Sketch& sketch,
                              std::size_t alternatives) {
  SketchIntent out;
  out.sets = stroke_sets(sketch);
  const double scale =
      std::min(1.0, static_cast<double>(kMaskSide) / std::max(sketch.camera.width, sketch.camera.height));
  const io::Camera cam = scaled(sketch.camera, scale);
  const double diagonal = std::hypot(cam.width, cam.height);

  // A: the strokes' alpha shape, their loops filled, the strokes drawn.
  Mask a(cam.width, cam.height);
  std::vector<Pixel2> all;
  // The masks' own scale per axis (their sides are rounded to whole pixels).
  const double sx = static_cast<double>(cam.width) / sketch.camera.width,
               sy = static_cast<double>(cam.height) / sketch.camera.height;
  for (const Stroke& st : sketch.strokes) {
    std::vector<Pixel2> p;
    for (const Pixel2& q : st.points) p.push_back({q[0] * sx, q[1] * sy});
    a.stroke(p, 0.005 * diagonal);
    if (classify_stroke(st, std::hypot(sketch.camera.width, sketch.camera.height)) == StrokeKind::closed)
      fill_loop(a, p);
    const auto r = resampled(p);
    all.insert(all.end(), r.begin(), r.end());
  }
  for (const auto& t : alpha_shape_triangles(all, 0.03 * diagonal)) a.fill_triangle(t[0], t[1], t[2]);
  const double a_pixels = static_cast<double>(a.count());

  const IdBuffer ids = id_buffer(model, cam);
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const auto& e : model.elements)
    for (const Vec3& p : e.positions)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double in_front = std::max(0.5, 0.01 * norm(sub(hi, lo)));
  const io::CameraVec3 f = cam.forward();
  std::vector<double> member_area_px;  // per group: median projected member area

  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<Pixel2> pts;
    double nearest = INFINITY, largest = 0;
    std::vector<double> areas;
    for (const std::uint32_t id : groups[g].elements) {
      std::vector<Pixel2> mp;
      for (const Vec3& p : model.elements.at(id).positions) {
        double x, y, depth;
        if (!io::project(cam, {p[0], p[1], p[2]}, x, y, depth)) continue;
        mp.push_back({x, y});
        nearest = std::min(nearest, (p[0] - cam.position[0]) * f[0] + (p[1] - cam.position[1]) * f[1] +
                                        (p[2] - cam.position[2]) * f[2]);
      }
      if (mp.empty()) continue;
      double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
      for (const Pixel2& q : mp)
        x0 = std::min(x0, q[0]), y0 = std::min(y0, q[1]), x1 = std::max(x1, q[0]), y1 = std::max(y1, q[1]);
      largest = std::max(largest, std::hypot(x1 - x0, y1 - y0));
      areas.push_back(polygon_area(convex_hull_2d(mp)));
      pts.insert(pts.end(), mp.begin(), mp.end());
    }
    std::sort(areas.begin(), areas.end());
    member_area_px.push_back(areas.empty() ? 0.0 : areas[areas.size() / 2]);
    if (pts.size() < 3) continue;
    Mask b(cam.width, cam.height);
    if (groups[g].type == "regularity")
      for (const auto& t : alpha_shape_triangles(pts, std::max(1.5 * largest, 1.0))) b.fill_triangle(t[0], t[1], t[2]);
    else
      b.fill_convex(convex_hull_2d(pts));
    // Less what hides the group: a non-member well in front of it.
    for (int j = 0; j < cam.height; ++j)
      for (int i = 0; i < cam.width; ++i) {
        if (!b.at(i, j)) continue;
        const std::size_t at = static_cast<std::size_t>(j) * cam.width + i;
        const std::int32_t e = ids.id[at];
        if (e >= 0 &&
            !std::binary_search(groups[g].elements.begin(), groups[g].elements.end(), static_cast<std::uint32_t>(e)) &&
            ids.depth[at] < nearest - in_front)
          b.set(i, j, false);
      }
    const double b_pixels = static_cast<double>(b.count()), both = static_cast<double>(a.count_and(b));
    if (!(b_pixels > 0) || !(a_pixels > 0) || !(both > 0)) continue;
    GroupMatch m;
    m.group = g;
    m.precision = both / b_pixels;
    m.recall = both / a_pixels;
    m.f1 = 2 * m.precision * m.recall / (m.precision + m.recall);
    out.ranking.push_back(m);
  }
  std::stable_sort(out.ranking.begin(), out.ranking.end(),
                   [](const GroupMatch& x, const GroupMatch& y) { return x.f1 > y.f1; });
  if (out.ranking.empty()) throw InputError("", "the strokes meet no group");
  // The operation the sets ask of one group.
  auto choose = [&](const GroupMatch& best) {
    SketchChoice choice;
    const Group& g = groups[best.group];
    choice.group = best.group;
    choice.request.group = static_cast<std::uint32_t>(best.group);
    const std::string which = g.display_name() + " (F1 " + fixed(best.f1) + ", P " + fixed(best.precision) + ", R " +
                              fixed(best.recall) + ")";
    int zigzags = 0, lines = 0, elementish = 0;
    const double element_px = member_area_px[best.group] / (sx * sy);  // back in the image's pixels
    for (const StrokeSet& s : out.sets) {
      zigzags += s.kind == StrokeKind::zigzag;
      lines += s.kind == StrokeKind::line;
      elementish += s.kind == StrokeKind::closed && element_px > 0 && s.area < 2 * element_px;
    }
    // A summary's direction: the lattice step whose image lies along the sets' spread.
    auto summary = [&](int k, const std::string& why) {
      const Lattice& l = g.lattice;
      SummaryDirection dir = SummaryDirection::automatic;
      if (norm(l.step_v) > 0 && out.sets.size() >= 2) {
        const Pixel2 c0 = out.sets.front().centre, c1 = out.sets.back().centre;
        const double sx = c1[0] - c0[0], sy = c1[1] - c0[1];
        const Vec3 c = surface_centroid(model.elements.at(g.elements.front()));
        auto image_of = [&](const Vec3& step) {
          double x0 = 0, y0 = 0, x1 = 0, y1 = 0, d = 0;
          if (!io::project(sketch.camera, {c[0], c[1], c[2]}, x0, y0, d) ||
              !io::project(sketch.camera, {c[0] + step[0], c[1] + step[1], c[2] + step[2]}, x1, y1, d))
            return 0.0;
          const double l2 = std::hypot(x1 - x0, y1 - y0), ls = std::hypot(sx, sy);
          return l2 > 0 && ls > 0 ? std::abs((x1 - x0) * sx + (y1 - y0) * sy) / (l2 * ls) : 0.0;
        };
        dir = image_of(l.step_u) >= image_of(l.step_v) ? SummaryDirection::columns : SummaryDirection::rows;
      }
      const LatticeAxis axis = lattice_axis(l, dir);
      if (k >= axis.cells) return false;
      choice.request.op = Operator::summary;
      choice.request.k = k;
      choice.request.direction = axis.direction;
      choice.reason = which + ": " + why + ": summary, k = " + std::to_string(k) + " along its " +
                      summary_direction_name(axis.direction);
      return true;
    };
    const bool regular = g.type == "regularity" && !g.lattice.cells.empty();
    if (zigzags > 0 && lines > 0) {
      choice.request.op = Operator::relief;
      choice.reason = which + ": zig-zag and line sets together: base shape";
    } else if (regular && elementish >= 2 && summary(elementish, std::to_string(elementish) + " element-shaped sets")) {
    } else if (regular && lines >= 2 && best.recall >= 0.9 &&
               summary(lines, std::to_string(lines) + " line sets over the group")) {
    } else {
      choice.request.op = Operator::embrace;
      choice.reason = which + ": " + (zigzags ? "zig-zag" : "closed or line") + " strokes: embracing";
    }
    return choice;
  };
  const SketchChoice first = choose(out.ranking.front());
  out.group = first.group;
  out.request = first.request;
  out.reason = first.reason;
  for (std::size_t i = 1; i < out.ranking.size() && i <= alternatives; ++i)
    out.alternatives.push_back(choose(out.ranking[i]));
  return out;
}

}  // namespace gf::abstraction
