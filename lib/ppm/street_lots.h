// Street lots: the verge between a road's kerb and the property line, where
// street trees stand (thesis 5.4: zone "street", equidistant along the
// road), cut from the street blocks of OSM mode (ppm/osm.h).
//
// A block's edges are road centre lines. Along each edge of a road that
// takes street trees, the street lot is the band from the kerb (the
// carriageway's half width, from the road's tags) to kerb + verge, one lot
// per run of edges along the same road between junctions. The band reaches
// the block's property line, which lies past the widest of its verges, so
// that verges and the private lot (the block's straight-skeleton inset to
// that line, geo/offset.h) meet. Runs stop short of a junction (a vertex
// where three or more street arms meet, or the road turns by more than 45
// degrees) by the junction clearance, or by more where the corner's two
// bands would otherwise meet; where the block turns into a driveway (a
// service road) by its kerb and the driveway clearance; they join along
// gentle bends with mitred corners, and across a driveway that meets the
// verge from inside the block. Driveways and crossings (footways) are roads
// of their own: their keep-off lines clear the verge where they cross it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo/polygon.h"

namespace gf::ppm {

struct StreetLotOptions {
  bool enabled = true;
  double verge = 3.0;               // m from the kerb to the property line
  double junction_clearance = 8.0;  // m kept free of street trees along the road from a junction
  double driveway_clearance = 1.5;  // m kept free beyond a driveway's kerb (thesis 5.3)
  double min_length = 6.0;          // m: shorter runs make no street lot
};

// A road that bounds blocks, as the street lots see it.
struct StreetRoad {
  std::vector<geo::Vec2> line;
  double kerb = 4.0;      // carriageway half width, m
  bool trees = true;      // whether its verges take street trees
  bool driveway = false;  // a service road: crossing a verge, it is no junction
};

// An OSM number tag: a JSON number, or a string that starts with one ("7 m").
std::optional<double> osm_number(const nlohmann::json& value);

// The carriageway half width of an OSM highway: `width` / 2 when tagged
// (metres, "7 m" too), else `lanes` x 3 m / 2, else a default for the class
// (residential 4 m, primary 7.5 m, ...).
double carriageway_half_width(const nlohmann::json& properties);
// Whether a road's verges take street trees: not motorways or service
// roads, and not where `sidewalk` is "no" or "none".
bool takes_street_trees(const nlohmann::json& properties);

struct BlockSplit {
  std::vector<geo::Polygon> street;   // the street lots, in ring and edge order
  std::vector<geo::Polygon> remnant;  // the private part(s)
  double depth = 0.0;                 // how far in from the centre lines the private part starts
};

// Index of the roads' segments for splitting many blocks.
class StreetRoads {
 public:
  explicit StreetRoads(std::vector<StreetRoad> roads);
  // The road an edge (a, b) of a block lies on, or -1 (the extract's frame).
  int road_of(geo::Vec2 a, geo::Vec2 b) const;
  // Road arms meeting at `v` (an end of a segment counts one, a segment
  // passing through two): of streets, and of driveways.
  std::pair<int, int> arms_at(geo::Vec2 v) const;
  const StreetRoad& road(int k) const { return roads_[static_cast<std::size_t>(k)]; }

 private:
  struct Segment {
    geo::Vec2 a, b;
    int road;
  };
  template <class F>
  void near(geo::Vec2 p, F&& f) const;
  std::vector<StreetRoad> roads_;
  std::vector<Segment> segments_;
  double cell_ = 20.0;
  std::vector<std::pair<long long, std::uint32_t>> grid_;  // (cell key, segment), sorted
};

// Drops vertices within `margin` of the one before; true when the polygon is
// then valid with every two edges that share no vertex at least `margin`
// apart, so that it stays valid when its coordinates are rounded by less.
bool robust_polygon(geo::Polygon& polygon, double margin);

// Street lots and the private part(s) of a block; parts of either that are
// not robust_polygon at 5 cm are left out.
BlockSplit split_block(const geo::Polygon& block, const StreetRoads& roads, const StreetLotOptions& options);

}  // namespace gf::ppm
