// Lots from OpenStreetMap layers exported as GeoJSON (osmium export):
// the street blocks polygonised from the highway centre lines (CGAL, see
// geo/street_blocks.h) become lots, zoned by the landuse/leisure areas that
// cover most of each block; OSM buildings become buildings (height from
// "height", else 3 m per "building:levels").
//
// Highway classes used as block edges: motorway, trunk, primary, secondary,
// tertiary, unclassified, residential, living_street, pedestrian, service
// and their _link roads; footways, paths, cycleways and steps are ignored.
// Zones: landuse=residential -> residential; commercial, retail ->
// commercial; industrial -> industrial; everything else (parks, grass,
// no area) -> other. A frame road 10 m outside the box of the buildings
// (else of the areas, else of the roads) closes the blocks that the
// extract's edge leaves open. Block ids are "block-N" in a deterministic order.
#pragma once

#include <vector>

#include "io/geojson.h"
#include "ppm/site.h"
#include "ppm/street_lots.h"

namespace gf::ppm {

struct OsmLayers {
  std::vector<io::Feature> buildings;
  std::vector<io::Feature> areas;
  std::vector<io::Feature> highways;
};

// Fills `site` with the blocks and buildings; skips (and reports through
// warn) buildings with invalid footprints.
// With street lots (ppm/street_lots.h) each block's verges become lots of
// zone "street" ("block-N-street-K") and the rest of the block, past the
// widest verge, its private lot ("block-N"); every street keeps plants off
// its carriageway, a crossing footway 3 m. Without, the block is one lot
// whose edges keep `road_clearance` (m) from the road centre lines. Either
// way every road inside or along a block is a keep-off line (half of
// `road_clearance` for service roads, 1 m for footways).
void site_from_osm(Site& site, const OsmLayers& layers, double road_clearance, const StreetLotOptions& street,
                   const std::function<void(const std::string&, const std::string&)>& warn);

// Whether an OSM highway bounds blocks (the classes listed above).
bool is_block_road(const nlohmann::json& properties);

// The zone for a feature's OSM tags, or "" when its tags name no zone.
std::string zone_for_osm_tags(const nlohmann::json& properties);

}  // namespace gf::ppm
