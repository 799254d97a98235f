#include "ppm/site.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <unordered_map>

#include "core/error.h"
#include "geo/validate.h"
#include "ppm/presets.h"

namespace gf::ppm {

using Json = nlohmann::json;

namespace {

// Local metres beyond this are on no map (the Earth is 4e7 m round); such
// coordinates would overflow areas and grids.
constexpr double kMaxCoordinate = 1.0e8;

std::vector<geo::Vec2> parse_openings(const Json& v, const geo::Projection& projection, const std::string& where,
                                      const char* name) {
  std::vector<geo::Vec2> out;
  if (!v.is_array()) throw InputError(where, std::string("\"") + name + "\" must be a list of positions");
  for (const Json& p : v) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(where, std::string("\"") + name + "\" must be a list of [x, y] positions");
    out.push_back(projection.forward(p[0].get<double>(), p[1].get<double>()));
    if (!(std::fabs(out.back().x) <= kMaxCoordinate && std::fabs(out.back().y) <= kMaxCoordinate))
      throw InputError(where, std::string("\"") + name + "\": coordinates beyond 1e8 m from the origin");
  }
  return out;
}

// Positions in messages are given in the output's coordinates (the file's own unless --output-crs).
geo::PointFormat input_format(const geo::Projection& projection) {
  return [&projection](geo::Vec2 p) {
    const geo::Vec2 q = projection.reverse(p);
    char buf[96];
    std::snprintf(buf, sizeof buf, projection.output_geographic() ? "(%.7f, %.7f)" : "(%.3f, %.3f)", q.x, q.y);
    return std::string(buf);
  };
}

void check_extent(const geo::Box& box, const std::string& where) {
  if (!(std::fabs(box.min.x) <= kMaxCoordinate && std::fabs(box.min.y) <= kMaxCoordinate &&
        std::fabs(box.max.x) <= kMaxCoordinate && std::fabs(box.max.y) <= kMaxCoordinate))
    throw InputError(where, "coordinates beyond 1e8 m from the origin: not planar metres of a map");
}

void check_geometry(geo::MultiPolygon& shape, const std::string& where, const geo::Projection& projection) {
  check_extent(geo::bounds(shape), where);
  for (geo::Polygon& p : shape) geo::remove_duplicate_vertices(p);
  if (const std::string problem = geo::multipolygon_problem(shape, 1e-9, input_format(projection)); !problem.empty())
    throw InputError(where, "invalid polygon: " + problem);
}

Building make_building(const io::Feature& f, const geo::Projection& projection) {
  Building b;
  b.id = f.id;
  b.where = f.where;
  if (f.kind != io::GeometryKind::polygon && f.kind != io::GeometryKind::multipolygon)
    throw InputError(f.where, std::string("a building needs a Polygon or MultiPolygon footprint, not ") +
                                  io::geometry_kind_name(f.kind));
  b.footprint = f.polygons;
  check_geometry(b.footprint, f.where, projection);
  const Json& props = f.properties;
  if (props.contains("height") && !props["height"].is_null()) {
    if (!props["height"].is_number() || props["height"].get<double>() <= 0.0 || props["height"].get<double>() > 1000.0)
      throw InputError(f.where, "building height must be a number of metres in (0, 1000]");
    b.height = props["height"].get<double>();
  }
  if (props.contains("doors")) b.doors = parse_openings(props["doors"], projection, f.where, "doors");
  if (props.contains("windows")) b.windows = parse_openings(props["windows"], projection, f.where, "windows");
  b.box = geo::bounds(b.footprint);
  return b;
}

Lot make_lot(const io::Feature& f, const SiteOptions& options, const geo::Projection& projection) {
  Lot lot;
  lot.id = f.id;
  lot.where = f.where;
  if (!options.id_property.empty()) {
    const Json& v = f.properties.contains(options.id_property) ? f.properties[options.id_property] : Json();
    if (v.is_string())
      lot.id = v.get<std::string>();
    else if (v.is_number())
      lot.id = v.dump();
    else
      lot.id.clear();
    if (lot.id.empty()) throw InputError(f.where, "lot has no property \"" + options.id_property + "\" for its id");
  }
  if (lot.id.empty())
    throw InputError(f.where, "a lot needs an \"id\" (feature id or properties.id; or --id-property)");
  if (f.kind != io::GeometryKind::polygon && f.kind != io::GeometryKind::multipolygon)
    throw InputError(f.where, std::string("unsupported geometry for a lot: ") + io::geometry_kind_name(f.kind) +
                                  " (Polygon or MultiPolygon)");
  const Json& props = f.properties;
  if (props.contains("zone") && !props["zone"].is_null()) {
    if (!props["zone"].is_string()) throw InputError(f.where, "\"zone\" must be a string");
    lot.zone = props["zone"].get<std::string>();
  } else if (!options.default_zone.empty()) {
    lot.zone = options.default_zone;
  } else {
    throw InputError(f.where,
                     "lot has no \"zone\" (residential, commercial, industrial, street, other; or "
                     "give --default-zone)");
  }
  if (!is_zone(lot.zone))
    throw InputError(f.where, "unknown zone '" + lot.zone + "' (residential, commercial, industrial, street, other)");
  if (props.contains("strategy") && !props["strategy"].is_null()) lot.layers = parse_layers(props["strategy"], f.where);
  if (props.contains("ppm") && !props["ppm"].is_null()) lot.patch = parse_param_patch(props["ppm"], f.where);
  if (props.contains("edge_clearance") && !props["edge_clearance"].is_null()) {
    const Json& c = props["edge_clearance"];
    if (!c.is_number() || c.get<double>() < 0.0 || c.get<double>() > 100.0)
      throw InputError(f.where, "edge_clearance must be a number of metres in [0, 100]");
    lot.edge_clearance = c.get<double>();
  }
  if (props.contains("species")) {
    if (!props["species"].is_array()) throw InputError(f.where, "\"species\" must be a list of species ids");
    for (const Json& s : props["species"]) {
      if (!s.is_string()) throw InputError(f.where, "\"species\" must be a list of species ids");
      lot.species.push_back(s.get<std::string>());
    }
  }
  lot.shape = f.polygons;
  check_geometry(lot.shape, f.where, projection);
  lot.area = geo::area(lot.shape);
  if (!(lot.area > 1e-6)) throw InputError(f.where, "invalid polygon: zero area");
  lot.box = geo::bounds(lot.shape);
  lot.centre = geo::centroid(lot.shape);
  return lot;
}

}  // namespace

void add_features(Site& site, const std::vector<io::Feature>& features, const io::GeoJsonDocument&,
                  const geo::Projection& projection, const SiteOptions& options,
                  const std::function<void(const std::string&, const std::string&)>& warn) {
  for (const io::Feature& f : features) {
    std::string kind = "lot";
    if (f.properties.contains("kind")) {
      if (!f.properties["kind"].is_string()) throw InputError(f.where, "\"kind\" must be a string");
      kind = f.properties["kind"].get<std::string>();
    }
    try {
      if (kind == "building")
        site.buildings.push_back(make_building(f, projection));
      else if (kind == "road") {
        if (f.kind != io::GeometryKind::linestring && f.kind != io::GeometryKind::multilinestring)
          throw InputError(f.where, "a road needs a LineString or MultiLineString centre line");
        double clearance = 3.0;
        if (f.properties.contains("clearance")) {
          const Json& c = f.properties["clearance"];
          if (!c.is_number() || c.get<double>() < 0.0 || c.get<double>() > 100.0)
            throw InputError(f.where, "road clearance must be a number of metres in [0, 100]");
          clearance = c.get<double>();
        }
        for (const auto& line : f.lines) {
          geo::Box box;
          for (geo::Vec2 p : line) box.extend(p);
          check_extent(box, f.where);
          site.roads.push_back({line, clearance, f.where});
        }
      } else if (kind == "lot")
        site.lots.push_back(make_lot(f, options, projection));
      else
        throw InputError(f.where, "unknown kind '" + kind + "' (lot, building or road)");
    } catch (const InputError& e) {
      if (!options.skip_invalid) throw;
      warn(e.where(), std::string(e.what()) + "; skipped");
    }
  }
}

void attach_roads(Site& site) {
  if (site.roads.empty()) return;
  // Road segments bucketed in 100 m cells, piece by piece (pieces of at most
  // a cell, each with its clearance-inflated box), so that a long segment
  // costs its length, not the area of its box.
  const double cell = 100.0;
  auto key = [](long i, long j) { return (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint32_t>(j); };
  auto cell_of = [&](double v) { return static_cast<long>(std::floor(v / cell)); };
  std::vector<std::pair<KeepOff, geo::Box>> segments;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  double pieces_total = 0.0;
  for (const Road& road : site.roads)
    for (std::size_t i = 0; i + 1 < road.line.size(); ++i) {
      const geo::Vec2 a = road.line[i], b = road.line[i + 1];
      const double pieces = std::max(1.0, std::ceil(geo::distance(a, b) / cell));
      pieces_total += pieces;
      if (!(pieces_total <= kMaxRoadPieces) || !std::isfinite(road.clearance) || road.clearance > 1000.0)
        throw InputError(road.where.empty() ? std::string("roads") : road.where,
                         "the roads are too long (more than " + std::to_string(static_cast<long>(kMaxRoadPieces / 10)) +
                             " km in all) or not finite");
      geo::Box whole;
      whole.extend(a);
      whole.extend(b);
      const auto index = static_cast<std::uint32_t>(segments.size());
      segments.push_back({KeepOff{a, b, road.clearance}, whole.inflated(road.clearance)});
      const auto n = static_cast<std::size_t>(pieces);
      for (std::size_t k = 0; k < n; ++k) {
        geo::Box piece;
        piece.extend(a + (b - a) * (static_cast<double>(k) / static_cast<double>(n)));
        piece.extend(a + (b - a) * (static_cast<double>(k + 1) / static_cast<double>(n)));
        piece = piece.inflated(road.clearance);
        for (long y = cell_of(piece.min.y); y <= cell_of(piece.max.y); ++y)
          for (long x = cell_of(piece.min.x); x <= cell_of(piece.max.x); ++x) {
            std::vector<std::uint32_t>& list = grid[key(x, y)];
            if (list.empty() || list.back() != index) list.push_back(index);
          }
      }
    }
  for (Lot& lot : site.lots) {
    std::vector<std::uint32_t> near;
    const geo::Box& b = lot.box;
    const double cells = (std::floor(b.max.x / cell) - std::floor(b.min.x / cell) + 1.0) *
                         (std::floor(b.max.y / cell) - std::floor(b.min.y / cell) + 1.0);
    if (!(cells <= static_cast<double>(grid.size()))) {
      // A lot wider than the roads' grid: every segment is tested once.
      for (std::uint32_t s = 0; s < segments.size(); ++s)
        if (segments[s].second.overlaps(b)) near.push_back(s);
    } else {
      for (long y = cell_of(b.min.y); y <= cell_of(b.max.y); ++y)
        for (long x = cell_of(b.min.x); x <= cell_of(b.max.x); ++x) {
          const auto it = grid.find(key(x, y));
          if (it == grid.end()) continue;
          for (std::uint32_t s : it->second)
            if (segments[s].second.overlaps(b)) near.push_back(s);
        }
    }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    lot.keep_off.clear();
    for (std::uint32_t s : near) lot.keep_off.push_back(segments[s].first);
  }
}

void check_unique_lot_ids(const Site& site) {
  std::set<std::string> seen;
  for (const Lot& lot : site.lots)
    if (!seen.insert(lot.id).second) throw InputError(lot.where, "duplicate lot id '" + lot.id + "'");
}

}  // namespace gf::ppm
