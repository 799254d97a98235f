#include "coverage/lot_raster.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace gf::coverage {

namespace {

constexpr int kMargin = 2;  // pixels of outside around the lot's box
constexpr double kMaxPixels = 64.0e6;

std::string where_of(const ppm::Lot& lot) {
  if (!lot.where.empty()) return lot.where;
  return lot.id.empty() ? std::string("lot") : "lot " + lot.id;
}

// Covers the inside pixels whose centres are strictly within `radius` of `c`.
void cover_disk(LotRaster& r, geo::Vec2 c, double radius) {
  if (!(radius > 0.0)) return;
  const int i0 = std::max(0, static_cast<int>(std::floor((c.x - radius - r.origin.x) / r.pixel)));
  const int i1 = std::min(r.w - 1, static_cast<int>(std::floor((c.x + radius - r.origin.x) / r.pixel)));
  const int j0 = std::max(0, static_cast<int>(std::floor((c.y - radius - r.origin.y) / r.pixel)));
  const int j1 = std::min(r.h - 1, static_cast<int>(std::floor((c.y + radius - r.origin.y) / r.pixel)));
  const double r2 = radius * radius;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const std::size_t k = r.index(i, j);
      if (r.inside[k] && geo::distance_squared(r.centre(i, j), c) < r2) r.covered[k] = 1;
    }
}

}  // namespace

LotRaster lot_grid(const ppm::Lot& lot, double pixel) {
  const std::string where = where_of(lot);
  if (!(pixel > 0.0) || !std::isfinite(pixel)) throw InputError(where, "raster pixel size must be > 0 metres");
  const geo::Box box = geo::bounds(lot.shape);
  if (box.empty() || !(geo::area(lot.shape) > 0.0)) throw InputError(where, "lot has no area");
  const double cols = std::ceil(box.width() / pixel) + 2 * kMargin,
               rows = std::ceil(box.height() / pixel) + 2 * kMargin;
  if (!std::isfinite(cols * rows) || cols * rows > kMaxPixels)
    throw InputError(where, "lot raster too large (more than 64 million pixels at " + std::to_string(pixel) + " m)");
  LotRaster r;
  r.pixel = pixel;
  r.origin = {box.min.x - kMargin * pixel, box.min.y - kMargin * pixel};
  r.w = static_cast<int>(cols);
  r.h = static_cast<int>(rows);
  r.inside.assign(static_cast<std::size_t>(r.w) * r.h, 0);
  r.covered.assign(r.inside.size(), 0);
  // Even-odd scanline fill at pixel-centre rows: exact for the centres and
  // linear in the number of edges per row.
  std::vector<double> xs;
  for (int j = 0; j < r.h; ++j) {
    const double y = r.origin.y + (j + 0.5) * pixel;
    xs.clear();
    geo::for_each_edge(lot.shape, [&](geo::Vec2 a, geo::Vec2 b) {
      if ((a.y > y) != (b.y > y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
    });
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Pixel centres x = origin + (i + 0.5) pixel in [xs[k], xs[k+1]).
      const int i0 = std::max(0, static_cast<int>(std::ceil((xs[k] - r.origin.x) / pixel - 0.5)));
      const int i1 = std::min(r.w - 1, static_cast<int>(std::ceil((xs[k + 1] - r.origin.x) / pixel - 0.5)) - 1);
      for (int i = i0; i <= i1; ++i) r.inside[r.index(i, j)] = 1;
    }
  }
  return r;
}

LotRaster render_plants(const ppm::Lot& lot, const std::vector<ppm::Plant>& plants, double pixel, bool use_crowns) {
  LotRaster r = lot_grid(lot, pixel);
  for (const ppm::Plant& p : plants) cover_disk(r, p.position, use_crowns ? p.crown_radius : p.radius);
  return r;
}

LotRaster render_points(const ppm::Lot& lot, const std::vector<geo::Vec2>& points, double disk_radius, double pixel) {
  if (!(disk_radius > 0.0) || !std::isfinite(disk_radius))
    throw InputError(where_of(lot), "tree disk radius must be > 0 metres");
  LotRaster r = lot_grid(lot, pixel);
  for (const geo::Vec2& p : points) cover_disk(r, p, disk_radius);
  return r;
}

LotRaster stencil(const ppm::Lot& lot, const std::function<bool(geo::Vec2)>& covered_at, double pixel) {
  LotRaster r = lot_grid(lot, pixel);
  for (int j = 0; j < r.h; ++j)
    for (int i = 0; i < r.w; ++i) {
      const std::size_t k = r.index(i, j);
      if (r.inside[k] && covered_at(r.centre(i, j))) r.covered[k] = 1;
    }
  return r;
}

}  // namespace gf::coverage
