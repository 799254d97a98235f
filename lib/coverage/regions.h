// Covered regions of a coverage mask as polygons with holes, in world
// coordinates through the raster's GeoReference (pixel units, y up, when it
// has none), and their GeoJSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coverage/raster.h"
#include "geo/polygon.h"
#include "io/geojson.h"

namespace gf::coverage {

struct RegionOptions {
  double simplify_px = 0.5;  // Douglas-Peucker tolerance, pixels (0 = the exact pixel edges)
  double min_area_px = 0.0;  // regions smaller than this (pixels, holes subtracted) are left out
};

struct Region {
  geo::Polygon polygon;  // world coordinates; rings along the pixel edges, simplified
  double area_px = 0.0;  // pixels, holes subtracted
  double area = 0.0;     // world units squared (= area_px without a georeference)
};

struct RegionSet {
  std::vector<Region> regions;  // sorted by their top-left pixel
  int unsimplified = 0;         // polygons kept exact because simplifying made them invalid
  int dropped = 0;              // polygons left out because even the exact rings were invalid (should stay 0)
};

// Every ring is checked with geo::polygon_problem (simple, holes inside the
// outer ring, no contact between rings).
RegionSet mask_regions(const std::vector<std::uint8_t>& mask, int width, int height, const GeoReference& georef,
                       const RegionOptions& options);

// Decimals that keep a tenth of a pixel: 3 for metre-sized pixels, more for degrees.
int coordinate_decimals(const GeoReference& georef);

// A FeatureCollection, one Polygon feature per region, properties
// {id (1-based), area_px, area}; the generator object is written as given.
std::string regions_geojson(const RegionSet& set, const GeoReference& georef, const io::Json& generator);

}  // namespace gf::coverage
