// SPDX-License-Identifier: GPL-3.0-or-later
// The headless lasso; see lasso.h.
#include "abstraction/lasso.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "abstraction/sketch.h"
#include "core/error.h"
#include "geo/polygon.h"

namespace gf::abstraction {

namespace {

std::string px(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}

}  // namespace

Lasso parse_lasso(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object() || !doc.contains("camera")) throw InputError(where, "the lasso file has no camera");
  Lasso l;
  l.camera = io::parse_camera(doc.at("camera"), where);
  if (!doc.contains("lasso") || !doc.at("lasso").is_array())
    throw InputError(where, "the lasso file has no \"lasso\": [[x, y], ...] in the camera's pixels");
  for (const auto& p : doc.at("lasso")) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(where, "lasso: a point is not [x, y]");
    const double x = p[0].get<double>(), y = p[1].get<double>();
    if (!std::isfinite(x) || !std::isfinite(y)) throw InputError(where, "lasso: a point is not finite");
    if (x < 0 || y < 0 || x > l.camera.width || y > l.camera.height)
      throw InputError(where, "lasso: point (" + px(x) + ", " + px(y) + ") lies off the " +
                                  std::to_string(l.camera.width) + " x " + std::to_string(l.camera.height) + " image");
    l.points.push_back({x, y});
  }
  if (l.points.size() < 3) throw InputError(where, "lasso: a lasso needs at least 3 points");
  double length = 0;
  for (std::size_t i = 1; i < l.points.size(); ++i)
    length += std::hypot(l.points[i][0] - l.points[i - 1][0], l.points[i][1] - l.points[i - 1][1]);
  const double gap = std::hypot(l.points.back()[0] - l.points.front()[0], l.points.back()[1] - l.points.front()[1]);
  if (gap > 0.1 * length)
    throw InputError(where, "lasso: the polyline is not closed: its ends are " + px(gap) +
                                " px apart, more than 10 % of its " + px(length) + " px length");
  return l;
}

std::vector<bool> lasso_region(const mesh::Model& model, const Lasso& lasso) {
  std::vector<bool> region(model.elements.size(), false);
  double x0 = lasso.points[0][0], x1 = x0, y0 = lasso.points[0][1], y1 = y0;
  for (const Pixel2& p : lasso.points)
    x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]), y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
  geo::Ring ring;  // even-odd, the closing edge implied
  for (const Pixel2& p : lasso.points) ring.push_back({p[0], p[1]});
  const IdBuffer ids = id_buffer(model, lasso.camera);
  for (int j = std::max(0, static_cast<int>(y0)); j < std::min(ids.h, static_cast<int>(y1) + 1); ++j)
    for (int i = std::max(0, static_cast<int>(x0)); i < std::min(ids.w, static_cast<int>(x1) + 1); ++i) {
      const std::int32_t e =
          ids.id[static_cast<std::size_t>(j) * static_cast<std::size_t>(ids.w) + static_cast<std::size_t>(i)];
      if (e >= 0 && !region[static_cast<std::size_t>(e)] && geo::contains(ring, {i + 0.5, j + 0.5}))
        region[static_cast<std::size_t>(e)] = true;
    }
  return region;
}

}  // namespace gf::abstraction
