#include "ppm/osm.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "geo/street_blocks.h"
#include "geo/validate.h"
#include "ppm/street_lots.h"

namespace gf::ppm {

using Json = nlohmann::json;

bool is_block_road(const Json& props) {
  static const std::set<std::string> roads = {"motorway",     "trunk",          "primary",       "secondary",
                                              "tertiary",     "unclassified",   "residential",   "living_street",
                                              "pedestrian",   "service",        "motorway_link", "trunk_link",
                                              "primary_link", "secondary_link", "tertiary_link"};
  const Json& h = props.contains("highway") ? props["highway"] : Json();
  return h.is_string() && roads.count(h.get<std::string>());
}

std::string zone_for_osm_tags(const Json& props) {
  const std::string landuse = props.value("landuse", "");
  if (landuse == "residential") return "residential";
  if (landuse == "commercial" || landuse == "retail") return "commercial";
  if (landuse == "industrial") return "industrial";
  if (!landuse.empty() || props.contains("leisure") || props.contains("natural") || props.contains("amenity"))
    return "other";
  return "";
}

namespace {

// Half the width kept free along a road of this class (0 = not a road):
// full `road_clearance` for streets, half for service roads and lanes, 1 m
// for footways, paths and cycleways (which do not bound blocks).
// With street lots, a street keeps plants off its carriageway (the kerb)
// and a crossing footway 3 m: the verge is where street trees stand.
double road_keep_off(const Json& props, double road_clearance, bool street_lots) {
  if (!props.contains("highway") || !props["highway"].is_string()) return 0.0;
  const std::string h = props["highway"].get<std::string>();
  if (h == "service" || h == "living_street" || h == "pedestrian") return 0.5 * road_clearance;
  if (h == "footway" || h == "path" || h == "cycleway" || h == "steps" || h == "bridleway")
    return street_lots && props.value("footway", "") == "crossing" ? 3.0 : 1.0;
  return street_lots ? carriageway_half_width(props) : road_clearance;
}

std::optional<double> osm_height(const Json& props) {
  if (props.contains("height"))
    if (const auto h = osm_number(props["height"]); h && *h > 0 && *h < 1000) return h;
  if (props.contains("building:levels"))
    if (const auto l = osm_number(props["building:levels"]); l && *l > 0 && *l < 300) return 3.0 * *l;
  return std::nullopt;
}

}  // namespace

void site_from_osm(Site& site, const OsmLayers& layers, double road_clearance, const StreetLotOptions& street,
                   const std::function<void(const std::string&, const std::string&)>& warn) {
  std::vector<geo::Polyline> roads;
  std::vector<StreetRoad> street_roads;
  for (const io::Feature& f : layers.highways)
    if (is_block_road(f.properties))
      for (const auto& line : f.lines) {
        roads.push_back(line);
        street_roads.push_back({line, carriageway_half_width(f.properties), takes_street_trees(f.properties),
                                f.properties.value("highway", "") == "service"});
      }
  const StreetRoads street_index(std::move(street_roads));
  // An extract holds the whole ways that cross its box, so roads stick out
  // of it by different lengths and the blocks along the edge are open. A
  // frame road around the buildings (else the areas, else the roads) closes
  // them.
  geo::Box frame;
  for (const io::Feature& f : layers.buildings) frame.extend(geo::bounds(f.polygons));
  if (frame.empty())
    for (const io::Feature& f : layers.areas) frame.extend(geo::bounds(f.polygons));
  if (frame.empty())
    for (const auto& r : roads) frame.extend(geo::bounds(r));
  if (!roads.empty() && !frame.empty()) {
    frame = frame.inflated(10.0);
    roads.push_back({frame.min, {frame.max.x, frame.min.y}, frame.max, {frame.min.x, frame.max.y}, frame.min});
  }
  const std::vector<geo::Polygon> blocks = geo::street_blocks(roads);
  for (const io::Feature& f : layers.highways) {
    const double c = road_keep_off(f.properties, road_clearance, street.enabled);
    if (c > 0.0)
      for (const auto& line : f.lines) site.roads.push_back({line, c, f.where});
  }

  // Zone areas with their boxes, for a vote of sample points in each block.
  struct Area {
    const geo::MultiPolygon* shape;
    geo::Box box;
    std::string zone;
    double area;
  };
  std::vector<Area> areas;
  for (const io::Feature& f : layers.areas) {
    if (f.polygons.empty()) continue;
    const std::string zone = zone_for_osm_tags(f.properties);
    if (zone.empty()) continue;
    areas.push_back({&f.polygons, geo::bounds(f.polygons), zone, geo::area(f.polygons)});
  }

  int n = 0;
  for (geo::Polygon block : blocks) {
    Lot lot;
    lot.id = "block-" + std::to_string(n++);
    // A block whose boundary touches itself (a loop hanging off the road
    // network at one vertex) is not a valid polygon; such blocks are skipped.
    geo::remove_duplicate_vertices(block);
    if (const std::string problem = geo::polygon_problem(block); !problem.empty()) {
      warn("street block " + lot.id, "invalid polygon (" + problem + "); skipped");
      continue;
    }
    lot.where = "street block " + lot.id;
    if (street.enabled) {
      // The verges become street lots; the block past them is the private lot.
      BlockSplit split = split_block(block, street_index, street);
      for (std::size_t k = 0; k < split.street.size(); ++k) {
        Lot s;
        s.id = lot.id + "-street-" + std::to_string(k);
        s.where = "street lot " + s.id;
        s.zone = "street";
        s.shape = {std::move(split.street[k])};
        s.area = geo::area(s.shape);
        s.box = geo::bounds(s.shape);
        s.centre = geo::centroid(s.shape);
        site.lots.push_back(std::move(s));
      }
      if (split.remnant.empty()) continue;
      lot.shape = std::move(split.remnant);
    } else {
      lot.shape = {block};
      lot.edge_clearance = road_clearance;
    }
    lot.area = geo::area(lot.shape);
    lot.box = geo::bounds(lot.shape);
    lot.centre = geo::centroid(lot.shape);
    // Vote on a 9 x 9 grid of points inside the block; a point inside
    // several areas counts for the smallest (the most specific tag).
    std::map<std::string, int> votes;
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) {
        const geo::Vec2 p{lot.box.min.x + (i + 0.5) / 9.0 * lot.box.width(),
                          lot.box.min.y + (j + 0.5) / 9.0 * lot.box.height()};
        if (!geo::contains(lot.shape, p)) continue;
        const Area* best = nullptr;
        for (const Area& a : areas)
          if (a.box.contains(p) && geo::contains(*a.shape, p) && (!best || a.area < best->area)) best = &a;
        if (best) ++votes[best->zone];
      }
    lot.zone = "other";
    int top = 0;
    for (const auto& [zone, count] : votes)
      if (count > top) {
        top = count;
        lot.zone = zone;
      }
    site.lots.push_back(std::move(lot));
  }

  for (const io::Feature& f : layers.buildings) {
    if (f.polygons.empty()) continue;
    Building b;
    b.id = f.id;
    b.where = f.where;
    b.footprint = f.polygons;
    for (geo::Polygon& p : b.footprint) geo::remove_duplicate_vertices(p);
    if (const std::string problem = geo::multipolygon_problem(b.footprint); !problem.empty()) {
      warn(f.where, "building footprint invalid (" + problem + "); skipped");
      continue;
    }
    b.height = osm_height(f.properties);
    b.box = geo::bounds(b.footprint);
    site.buildings.push_back(std::move(b));
  }
}

}  // namespace gf::ppm
