#include "io/geojson.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/output.h"
#include "io/json.h"

namespace gf::io {

namespace {

std::string feature_where(const std::string& path, std::size_t index, const Json& feature) {
  std::string w = path + ": feature " + std::to_string(index);
  const Json* id = nullptr;
  if (feature.contains("id"))
    id = &feature["id"];
  else if (feature.contains("properties") && feature["properties"].is_object() && feature["properties"].contains("id"))
    id = &feature["properties"]["id"];
  if (id && id->is_string())
    w += " (id '" + id->get<std::string>() + "')";
  else if (id && id->is_number())
    w += " (id " + id->dump() + ")";
  return w;
}

// Calls f(position) for every position array in a geometry's coordinates.
template <class F>
void for_each_position(const Json& coords, int depth, F&& f) {
  if (!coords.is_array()) return;
  if (depth == 0) {
    f(coords);
    return;
  }
  for (const Json& c : coords) for_each_position(c, depth - 1, f);
}

int position_depth(const std::string& type) {
  if (type == "Point") return 0;
  if (type == "MultiPoint" || type == "LineString") return 1;
  if (type == "MultiLineString" || type == "Polygon") return 2;
  if (type == "MultiPolygon") return 3;
  return -1;
}

const Json& features_of(const Json& root) { return root["features"]; }

template <class F>
void for_each_geometry(const GeoJsonDocument& doc, F&& f) {
  for (const Json& feature : features_of(doc.root)) {
    if (!feature.contains("geometry") || !feature["geometry"].is_object()) continue;
    const Json& g = feature["geometry"];
    if (!g.contains("type") || !g["type"].is_string() || !g.contains("coordinates")) continue;
    const int depth = position_depth(g["type"].get<std::string>());
    if (depth >= 0) f(g["coordinates"], depth);
  }
}

}  // namespace

GeoJsonDocument parse_geojson(const std::string& text, const std::string& path) {
  GeoJsonDocument doc;
  doc.path = path;
  doc.root = parse_json(text, path);
  if (!doc.root.is_object() || !doc.root.contains("type") || !doc.root["type"].is_string())
    throw InputError(path, "not GeoJSON: the top level must be an object with a \"type\"");
  const std::string type = doc.root["type"];
  if (type == "Feature") {
    Json fc = {{"type", "FeatureCollection"}, {"features", Json::array({doc.root})}};
    doc.root = std::move(fc);
  } else if (type != "FeatureCollection") {
    throw InputError(path, "unsupported GeoJSON type '" + type + "' at the top level (FeatureCollection or Feature)");
  }
  if (!doc.root.contains("features") || !doc.root["features"].is_array())
    throw InputError(path, "FeatureCollection without a \"features\" array");
  if (doc.root.contains("crs") && !doc.root["crs"].is_null()) {
    // The 2008 GeoJSON "crs" member, which GDAL still writes for data not in
    // WGS 84: {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::2249"}},
    // or the older {"type": "EPSG", "properties": {"code": 2249}}.
    const Json& c = doc.root["crs"];
    const Json none;
    const Json& props =
        c.is_object() && c.contains("properties") && c["properties"].is_object() ? c["properties"] : none;
    const std::string type = c.is_object() ? c.value("type", "") : "";
    if (type == "name" && props.contains("name") && props["name"].is_string())
      doc.crs = props["name"].get<std::string>();
    else if (type == "EPSG" && props.contains("code") && props["code"].is_number_integer())
      doc.crs = "EPSG:" + std::to_string(props["code"].get<long long>());
    else if (type == "link")
      throw InputError(path,
                       "the \"crs\" member links to a file, which is not read: name the CRS with --crs and drop "
                       "the member");
    else
      throw InputError(path, "the \"crs\" member must be {\"type\": \"name\", \"properties\": {\"name\": CRS}}");
  }
  return doc;
}

Json read_json_file(const std::string& path) { return parse_json(read_file(path), path); }

GeoJsonDocument load_geojson(const std::string& path) { return parse_geojson(read_file(path), path); }

geo::Box coordinate_bounds(const GeoJsonDocument& doc) {
  geo::Box box;
  for_each_geometry(doc, [&](const Json& coords, int depth) {
    for_each_position(coords, depth, [&](const Json& p) {
      if (p.size() >= 2 && p[0].is_number() && p[1].is_number())
        box.extend(geo::Vec2{p[0].get<double>(), p[1].get<double>()});
    });
  });
  return box;
}

int coordinate_decimals(const GeoJsonDocument& doc) {
  std::map<int, std::size_t> histogram;
  for_each_geometry(doc, [&](const Json& coords, int depth) {
    for_each_position(coords, depth, [&](const Json& p) {
      for (std::size_t k = 0; k < std::min<std::size_t>(p.size(), 2); ++k) {
        if (!p[k].is_number()) continue;
        std::array<char, 64> buf{};
        const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), p[k].get<double>());
        const std::string s(buf.data(), r.ptr);
        const auto dot = s.find('.');
        const int decimals =
            (dot == std::string::npos || s.find('e') != std::string::npos) ? 0 : static_cast<int>(s.size() - dot - 1);
        ++histogram[decimals];
      }
    });
  });
  int best = 0;
  std::size_t count = 0;
  for (const auto& [d, n] : histogram)
    if (n > count) {
      best = d;
      count = n;
    }
  return best;
}

const char* geometry_kind_name(GeometryKind kind) {
  switch (kind) {
    case GeometryKind::none:
      return "none";
    case GeometryKind::point:
      return "Point";
    case GeometryKind::multipoint:
      return "MultiPoint";
    case GeometryKind::linestring:
      return "LineString";
    case GeometryKind::multilinestring:
      return "MultiLineString";
    case GeometryKind::polygon:
      return "Polygon";
    case GeometryKind::multipolygon:
      return "MultiPolygon";
  }
  return "none";
}

namespace {

struct Converter {
  const geo::Projection& projection;
  const std::string& where;

  geo::Vec2 position(const Json& p) const {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(where, "a position must be an array of at least two numbers");
    const double x = p[0].get<double>(), y = p[1].get<double>();
    if (!std::isfinite(x) || !std::isfinite(y)) throw InputError(where, "non-finite coordinate");
    try {
      return projection.forward(x, y);
    } catch (const InputError& e) {
      throw InputError(where, e.what());
    }
  }

  std::vector<geo::Vec2> positions(const Json& a) const {
    if (!a.is_array()) throw InputError(where, "coordinates must be an array of positions");
    std::vector<geo::Vec2> out;
    out.reserve(a.size());
    for (const Json& p : a) out.push_back(position(p));
    return out;
  }

  geo::Ring ring(const Json& a) const {
    geo::Ring r = positions(a);
    if (r.size() >= 2 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
    if (r.size() < 3) throw InputError(where, "a polygon ring needs at least 3 distinct positions");
    return r;
  }

  geo::Polygon polygon(const Json& a) const {
    if (!a.is_array() || a.empty()) throw InputError(where, "a Polygon needs at least one ring");
    geo::Polygon poly;
    poly.outer = ring(a[0]);
    for (std::size_t i = 1; i < a.size(); ++i) poly.holes.push_back(ring(a[i]));
    return poly;
  }
};

}  // namespace

std::vector<Feature> read_features(const GeoJsonDocument& doc, const geo::Projection& projection) {
  std::vector<Feature> out;
  const Json& features = features_of(doc.root);
  out.reserve(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    const Json& f = features[i];
    Feature feature;
    feature.index = i;
    feature.where = feature_where(doc.path, i, f);
    if (f.contains("properties") && f["properties"].is_object()) feature.properties = f["properties"];
    const Json* id =
        f.contains("id") ? &f["id"] : (feature.properties.contains("id") ? &feature.properties["id"] : nullptr);
    if (id && id->is_string())
      feature.id = id->get<std::string>();
    else if (id && id->is_number_integer())
      feature.id = std::to_string(id->get<long long>());
    else if (id && id->is_number())
      feature.id = id->dump();

    if (!f.contains("geometry") || f["geometry"].is_null()) {
      out.push_back(std::move(feature));
      continue;
    }
    const Json& g = f["geometry"];
    if (!g.is_object() || !g.contains("type") || !g["type"].is_string())
      throw InputError(feature.where, "geometry must be an object with a \"type\"");
    const std::string type = g["type"];
    if (!g.contains("coordinates")) throw InputError(feature.where, type + " without \"coordinates\"");
    const Json& c = g["coordinates"];
    const Converter conv{projection, feature.where};
    if (type == "Point") {
      feature.kind = GeometryKind::point;
      feature.points.push_back(conv.position(c));
    } else if (type == "MultiPoint") {
      feature.kind = GeometryKind::multipoint;
      feature.points = conv.positions(c);
    } else if (type == "LineString") {
      feature.kind = GeometryKind::linestring;
      feature.lines.push_back(conv.positions(c));
    } else if (type == "MultiLineString") {
      feature.kind = GeometryKind::multilinestring;
      if (!c.is_array()) throw InputError(feature.where, "MultiLineString coordinates must be an array");
      for (const Json& l : c) feature.lines.push_back(conv.positions(l));
    } else if (type == "Polygon") {
      feature.kind = GeometryKind::polygon;
      feature.polygons.push_back(conv.polygon(c));
    } else if (type == "MultiPolygon") {
      feature.kind = GeometryKind::multipolygon;
      if (!c.is_array() || c.empty()) throw InputError(feature.where, "MultiPolygon needs at least one polygon");
      for (const Json& p : c) feature.polygons.push_back(conv.polygon(p));
    } else {
      throw InputError(feature.where, "unsupported geometry type '" + type + "'");
    }
    out.push_back(std::move(feature));
  }
  return out;
}

namespace {

// Each document's CRS, as choose_projections says.
std::vector<geo::Crs> source_crss(const std::vector<const GeoJsonDocument*>& docs, const CrsOptions& options) {
  std::optional<geo::Crs> flag;
  if (!options.crs.empty()) flag = geo::Crs::parse(options.crs, "--crs");
  std::vector<std::optional<geo::Crs>> stated;
  std::optional<geo::Crs> first_stated;
  for (const GeoJsonDocument* d : docs) {
    std::optional<geo::Crs> c;
    if (!d->crs.empty())
      c = geo::Crs::parse(d->crs, d->path);
    else if (d->unstated_is_wgs84 && !flag)
      c = geo::Crs::wgs84_lonlat();
    if (c && flag && !c->equivalent(*flag) && !(c->is_wgs84_lonlat() && flag->is_wgs84_lonlat()))
      throw InputError(d->path, "the file's CRS (" + c->name() + ") disagrees with --crs (" + flag->name() + ")");
    if (c && !first_stated && !d->crs.empty()) first_stated = c;
    stated.push_back(c);
  }
  const geo::Crs fallback = flag ? *flag : first_stated ? *first_stated : geo::Crs::wgs84_lonlat();
  std::vector<geo::Crs> out;
  for (const auto& c : stated) out.push_back(c ? *c : fallback);
  return out;
}

// The middle longitude of lon/lat documents: the middle of the shortest arc
// that holds every longitude, across the antimeridian when that arc is the
// shorter (a town in Fiji spans 179.99 E to 179.99 W, not the globe), in
// [-180, 180); the middle of the bounds (`box`) when they span at most 180
// degrees or no arc of 180 degrees holds the data.
double centre_longitude(const std::vector<const GeoJsonDocument*>& docs, const geo::Box& box) {
  const double plain = 0.5 * (box.min.x + box.max.x);
  if (box.max.x - box.min.x <= 180.0) return plain;
  // Occupied tenths of a degree, then the longest empty run around the circle.
  constexpr int kBins = 3600;
  std::vector<char> used(kBins, 0);
  auto bin = [](double lon) { return std::clamp(static_cast<int>(std::floor((lon + 180.0) * 10.0)), 0, kBins - 1); };
  auto each_lon = [&](auto&& f) {
    for (const GeoJsonDocument* d : docs)
      for_each_geometry(*d, [&](const Json& coords, int depth) {
        for_each_position(coords, depth, [&](const Json& p) {
          if (p.size() >= 2 && p[0].is_number()) f(p[0].get<double>());
        });
      });
  };
  each_lon([&](double lon) { used[static_cast<std::size_t>(bin(lon))] = 1; });
  int best = 0, best_end = -1;  // the longest empty run, and the bin after it
  for (int start = 0; start < kBins; ++start) {
    if (used[static_cast<std::size_t>(start)] || !used[static_cast<std::size_t>((start + kBins - 1) % kBins)])
      continue;  // runs start just after a used bin
    int length = 0;
    while (length < kBins && !used[static_cast<std::size_t>((start + length) % kBins)]) ++length;
    if (length > best) best = length, best_end = (start + length) % kBins;
  }
  if (best_end < 0) return plain;  // every tenth of a degree is used: the data go around the globe
  const double arc_start = -180.0 + best_end / 10.0;
  double lo = 1e300, hi = -1e300;
  each_lon([&](double lon) {
    const double shifted = lon < arc_start ? lon + 360.0 : lon;
    lo = std::min(lo, shifted);
    hi = std::max(hi, shifted);
  });
  if (hi - lo > 180.0) return plain;  // no hemisphere holds them: nothing to gain
  double centre = 0.5 * (lo + hi);
  if (centre >= 180.0) centre -= 360.0;
  return centre;
}

}  // namespace

std::vector<geo::Projection> choose_projections(const std::vector<const GeoJsonDocument*>& docs, geo::Units units,
                                                const CrsOptions& options) {
  if (units == geo::Units::metres) {
    if (!options.work_crs.empty() || !options.output_crs.empty())
      throw UsageError("--units", "planar metres are not projected: --work-crs and --output-crs need a CRS");
    // Taken as they are; a CRS the first file states labels the output.
    const geo::Projection p = !docs.empty() && !docs.front()->crs.empty()
                                  ? geo::Projection::planar(geo::Crs::parse(docs.front()->crs, docs.front()->path))
                                  : geo::Projection();
    return std::vector<geo::Projection>(docs.size(), p);
  }
  const std::vector<geo::Crs> sources = source_crss(docs, options);
  const bool plain =
      std::all_of(sources.begin(), sources.end(), [](const geo::Crs& c) { return c.is_wgs84_lonlat(); }) &&
      options.work_crs.empty() && options.output_crs.empty();
  if (plain) {
    geo::Box box;
    for (const GeoJsonDocument* d : docs) box.extend(coordinate_bounds(*d));
    if (box.empty()) return std::vector<geo::Projection>(docs.size(), geo::Projection::for_lonlat(0.0, 0.0));
    if (box.min.x < -180.0 || box.max.x > 180.0 || box.min.y < -90.0 || box.max.y > 90.0)
      throw InputError(docs.front()->path,
                       "coordinates are outside lon/lat range; for data in another CRS name it with --crs, for data "
                       "in metres use --units metres");
    return std::vector<geo::Projection>(
        docs.size(), geo::Projection::for_lonlat(centre_longitude(docs, box), 0.5 * (box.min.y + box.max.y)));
  }
  // The common centre in lon/lat: every document's bounds, corner by corner.
  geo::Box lonlat;
  for (std::size_t k = 0; k < docs.size(); ++k) {
    const geo::Box b = coordinate_bounds(*docs[k]);
    if (b.empty()) continue;
    const geo::Vec2 corners[4] = {b.min, {b.max.x, b.min.y}, b.max, {b.min.x, b.max.y}};
    try {
      if (sources[k].is_wgs84_lonlat()) {
        for (geo::Vec2 c : corners) lonlat.extend(c);
      } else {
        const geo::CrsTransform to_lonlat(sources[k], geo::Crs::wgs84_lonlat());
        for (geo::Vec2 c : corners) lonlat.extend(to_lonlat.forward(c));
      }
    } catch (const InputError& e) {
      throw InputError(docs[k]->path, std::string("the data are not in ") + sources[k].name() + ": " + e.what());
    }
  }
  geo::Vec2 centre{0.0, 0.0};
  if (!lonlat.empty()) centre = {0.5 * (lonlat.min.x + lonlat.max.x), 0.5 * (lonlat.min.y + lonlat.max.y)};
  if (!(centre.y >= -90.0 && centre.y <= 90.0 && centre.x >= -180.0 && centre.x <= 180.0))
    throw InputError(docs.front()->path, "the data's centre is outside lon/lat range: the coordinates are not in " +
                                             sources.front().name());
  const geo::Crs out =
      options.output_crs.empty() ? sources.front() : geo::Crs::parse(options.output_crs, "--output-crs");
  std::optional<geo::Crs> work;
  if (!options.work_crs.empty()) work = geo::Crs::parse(options.work_crs, "--work-crs");
  std::vector<geo::Projection> projections;
  for (const geo::Crs& source : sources)
    projections.push_back(geo::Projection::for_crs(source, out, work, centre.x, centre.y));
  return projections;
}

geo::Projection choose_projection(const std::vector<const GeoJsonDocument*>& docs, geo::Units units,
                                  const CrsOptions& crs) {
  if (docs.empty()) return units == geo::Units::metres ? geo::Projection() : geo::Projection::for_lonlat(0.0, 0.0);
  return choose_projections(docs, units, crs).front();
}

int output_decimals(const GeoJsonDocument& first, const geo::Projection& projection) {
  const bool degrees = projection.units() == geo::Units::lonlat && projection.output_geographic();
  const int floor = degrees ? 7 : 3;
  if (!projection.output_as_input()) return floor + 1;
  return std::clamp(coordinate_decimals(first), floor, 12);
}

Json crs_member(const geo::Projection& projection) {
  const std::optional<geo::Crs>& crs = projection.output_crs();
  if (!crs || crs->is_wgs84_lonlat()) return nullptr;
  std::string name = crs->wkt();
  if (const std::optional<std::string> id = crs->identifier()) {
    // The short name only where it means the same (not for a CRS with its
    // own datum shift attached, which the registry's entry lacks).
    const auto colon = id->find(':');
    const std::string urn = "urn:ogc:def:crs:" + id->substr(0, colon) + "::" + id->substr(colon + 1);
    if (geo::Crs::parse(urn, "crs").wkt() == geo::Crs::parse(crs->wkt(), "crs").wkt()) name = urn;
  }
  return {{"type", "name"}, {"properties", {{"name", name}}}};
}

double round_to(double v, int decimals) {
  // Powers of ten up to 1e22 are exact doubles, the values pow() returns.
  static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const double scale = decimals >= 0 && decimals <= 22 ? kPowers[decimals] : std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

namespace {
Json position_json(geo::Vec2 p, const geo::Projection& projection, int decimals) {
  const geo::Vec2 q = projection.reverse(p);
  return Json::array({round_to(q.x, decimals), round_to(q.y, decimals)});
}
Json ring_json(const geo::Ring& ring, const geo::Projection& projection, int decimals) {
  Json r = Json::array();
  for (geo::Vec2 p : ring) r.push_back(position_json(p, projection, decimals));
  if (!ring.empty()) r.push_back(position_json(ring.front(), projection, decimals));
  return r;
}
}  // namespace

Json point_geometry(geo::Vec2 p, const geo::Projection& projection, int decimals) {
  return {{"type", "Point"}, {"coordinates", position_json(p, projection, decimals)}};
}

Json polygon_geometry(const geo::MultiPolygon& polygons, const geo::Projection& projection, int decimals) {
  Json all = Json::array();
  for (const geo::Polygon& poly : polygons) {
    Json rings = Json::array({ring_json(poly.outer, projection, decimals)});
    for (const geo::Ring& h : poly.holes) rings.push_back(ring_json(h, projection, decimals));
    all.push_back(std::move(rings));
  }
  if (all.size() == 1) return {{"type", "Polygon"}, {"coordinates", all[0]}};
  return {{"type", "MultiPolygon"}, {"coordinates", all}};
}

std::string feature_collection_head(const Json& generator, const Json& crs) {
  std::string head = "{\"type\":\"FeatureCollection\",\n\"generator\":" + generator.dump() + ",\n";
  if (!crs.is_null()) head += "\"crs\":" + crs.dump() + ",\n";
  head += "\"features\":[\n";
  return head;
}

std::string feature_collection_tail(bool any) { return any ? "\n]}\n" : "]}\n"; }

std::string dump_feature_collection(const FeatureText& features, const Json& generator, const Json& crs) {
  const std::string head = feature_collection_head(generator, crs);
  std::string out;
  out.reserve(head.size() + features.body().size() + 4);
  out += head;
  out += features.body();
  out += feature_collection_tail(features.size() > 0);
  return out;
}

FeatureCollectionText split_feature_collection(std::string text, const std::string& path) {
  FeatureCollectionText out;
  out.text = std::move(text);
  const std::string_view all(out.text);
  std::size_t at = 0;
  std::size_t line_no = 0;
  auto next_line = [&](std::string_view& line) {
    if (at >= all.size()) return false;
    std::size_t end = all.find('\n', at);
    if (end == std::string_view::npos) end = all.size();
    line = all.substr(at, end - at);
    at = end + 1;
    ++line_no;
    return true;
  };
  auto fail = [&](const std::string& what) -> void {
    throw InputError(path + ": line " + std::to_string(line_no),
                     what + " (not a FeatureCollection as this toolchain writes it: one feature a line)");
  };
  auto member = [&](std::string_view line, std::string_view name) {
    const std::string head = "\"" + std::string(name) + "\":";
    if (line.rfind(head, 0) != 0 || line.size() < head.size() + 1 || line.back() != ',') return Json();
    try {
      return Json::parse(line.substr(head.size(), line.size() - head.size() - 1));
    } catch (const Json::exception&) {
      fail("the " + std::string(name) + " is not valid JSON");
    }
    return Json();
  };
  std::string_view line;
  if (!next_line(line) || line != "{\"type\":\"FeatureCollection\",") fail("expected {\"type\":\"FeatureCollection\",");
  if (!next_line(line) || (out.generator = member(line, "generator")).is_null()) fail("expected the generator");
  if (!next_line(line)) fail("the file ends early");
  if (line.rfind("\"crs\":", 0) == 0) {
    if ((out.crs = member(line, "crs")).is_null()) fail("the crs is not valid JSON");
    if (!next_line(line)) fail("the file ends early");
  }
  if (line != "\"features\":[") fail("expected \"features\":[");
  bool closed = false;
  while (next_line(line)) {
    if (line == "]}") {
      closed = true;
      break;
    }
    if (line.size() < 2 || line.front() != '{') fail("expected a feature");
    if (line.back() == ',') line.remove_suffix(1);
    if (line.back() != '}') fail("expected a feature");
    out.features.push_back(line);
  }
  if (!closed) fail("the file ends before the closing ]}");
  for (std::size_t i = 0; i + 1 < out.features.size(); ++i)
    if (out.features[i].data()[out.features[i].size()] != ',') fail("a feature without the comma after it");
  if (!out.features.empty() && out.features.back().data()[out.features.back().size()] == ',')
    fail("a comma after the last feature");
  if (at != all.size()) fail("text after the closing ]}");
  return out;
}

std::string dump_feature_collection(const std::vector<Json>& features, const Json& generator, const Json& crs) {
  FeatureText text;
  for (const Json& f : features) text.add(f.dump());
  return dump_feature_collection(text, generator, crs);
}

}  // namespace gf::io
