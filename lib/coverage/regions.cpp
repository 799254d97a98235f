#include "coverage/regions.h"

#include <algorithm>
#include <cmath>

#include "coverage/image_ops.h"
#include "geo/validate.h"

namespace gf::coverage {

namespace {

geo::Ring to_ring(const PixelRing& r) {
  geo::Ring ring(r.x.size());
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = {r.x[i], r.y[i]};
  return ring;
}

geo::Polygon to_polygon(const PixelPolygon& p) {
  geo::Polygon polygon{to_ring(p.outer), {}};
  for (const PixelRing& h : p.holes) polygon.holes.push_back(to_ring(h));
  return polygon;
}

geo::Polygon to_world(const geo::Polygon& p, const GeoReference& g) {
  auto ring = [&](const geo::Ring& r) {
    geo::Ring out(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) out[i] = g.to_world(r[i].x, r[i].y);
    return out;
  };
  // RFC 7946 orientation: outer ring counter-clockwise, holes clockwise.
  geo::Polygon out{ring(p.outer), {}};
  if (geo::signed_area(out.outer) < 0.0) std::reverse(out.outer.begin(), out.outer.end());
  for (const geo::Ring& h : p.holes) {
    out.holes.push_back(ring(h));
    if (geo::signed_area(out.holes.back()) > 0.0) std::reverse(out.holes.back().begin(), out.holes.back().end());
  }
  return out;
}

}  // namespace

RegionSet mask_regions(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& georef,
                       const RegionOptions& options) {
  RegionSet set;
  const auto simplified = trace_regions(mask, width, height, options.simplify_px);
  std::vector<PixelPolygon> exact;  // traced only when needed; same order as `simplified`
  for (std::size_t i = 0; i < simplified.size(); ++i) {
    geo::Polygon p = to_polygon(simplified[i]);
    if (!geo::polygon_problem(p).empty()) {
      if (exact.empty()) exact = trace_regions(mask, width, height, 0.0);
      p = to_polygon(exact[i]);
      if (!geo::polygon_problem(p).empty()) {
        ++set.dropped;
        continue;
      }
      ++set.unsimplified;
    }
    Region r;
    r.area_px = geo::area(p);
    if (r.area_px < options.min_area_px) continue;
    r.area = r.area_px * georef.pixel_area();
    r.polygon = to_world(p, georef);
    set.regions.push_back(std::move(r));
  }
  return set;
}

int coordinate_decimals(const GeoReference& georef) {
  const double step = std::sqrt(georef.pixel_area());
  if (!(step > 0.0)) return 3;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step * 0.1))), 3, 12);
}

std::string regions_geojson(const RegionSet& set, const GeoReference& georef, const io::Json& generator) {
  const int decimals = coordinate_decimals(georef);
  const geo::Projection identity;  // coordinates are written in the raster's CRS as they are
  std::vector<io::Json> features;
  features.reserve(set.regions.size());
  for (std::size_t i = 0; i < set.regions.size(); ++i) {
    const Region& r = set.regions[i];
    io::Json props = {{"id", i + 1}, {"area_px", io::round_to(r.area_px, 2)}, {"area", io::round_to(r.area, 4)}};
    features.push_back({{"type", "Feature"},
                        {"geometry", io::polygon_geometry({r.polygon}, identity, decimals)},
                        {"properties", std::move(props)}});
  }
  return io::dump_feature_collection(features, generator);
}

}  // namespace gf::coverage
