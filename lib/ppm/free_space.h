// Where a plant may stand in one lot: inside the lot polygon, outside every
// building, outside the building envelope (thesis 5.4.3: clearance from walls,
// wider at doors and windows), at least envelope.lot_edge from the lot's own
// edge and from the lot's keep-off lines (roads), and inside the strategy's active area (whole lot, a band of width
// beta inside that edge clearance, or cluster circles).
//
// Queries are answered through a uniform grid over the lot: each cell knows
// whether its centre is in the lot and which lot edges and buildings come
// near it, so most queries touch no edge at all. Exact for every point
// (cells are a cache, not an approximation).
#pragma once

#include <cstdint>
#include <vector>

#include "geo/polygon.h"
#include "ppm/params.h"
#include "ppm/site.h"

namespace gf::ppm {

struct Circle {
  geo::Vec2 centre;
  double radius = 0.0;
};

struct ActiveArea {
  enum class Kind { whole, band, circles };
  Kind kind = Kind::whole;
  double band_width = 0.0;      // Kind::band: distance from the lot edge, metres
  std::vector<Circle> circles;  // Kind::circles
};

class FreeSpace {
 public:
  // `buildings` are those that may overlap the lot (others are ignored
  // anyway). `cell_hint` is the wanted cell size in metres; the grid is
  // coarsened to keep at most about four million cells.
  FreeSpace(const geo::MultiPolygon& lot, const std::vector<const Building*>& buildings, const Envelope& envelope,
            ActiveArea active, double cell_hint, const std::vector<KeepOff>& keep_off = {});

  bool is_free(geo::Vec2 p) const;

  // Grid access for samplers that seed cell by cell.
  int columns() const { return nx_; }
  int rows() const { return ny_; }
  double cell_size() const { return cell_; }
  geo::Vec2 cell_origin(int i, int j) const { return {origin_.x + i * cell_, origin_.y + j * cell_}; }
  // False when no point of the cell can be free.
  bool cell_may_be_free(int i, int j) const { return state_[index(i, j)] != blocked; }
  const geo::Box& box() const { return box_; }

 private:
  enum : std::uint8_t { blocked = 0, clear = 1, mixed = 2 };
  struct Segment {
    geo::Vec2 a, b;
  };
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }
  bool in_lot(std::size_t cell, geo::Vec2 p) const;
  bool near_building(std::size_t cell, geo::Vec2 p) const;
  bool in_active(std::size_t cell, geo::Vec2 p) const;

  const geo::MultiPolygon* lot_;
  std::vector<const Building*> buildings_;
  Envelope envelope_;
  ActiveArea active_;
  geo::Box box_;
  geo::Vec2 origin_;
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<Segment> edges_;                                 // lot edges
  std::vector<std::uint8_t> state_;                            // per cell
  std::vector<std::uint8_t> centre_in_lot_;                    // per cell
  std::vector<std::uint32_t> edge_start_, edge_list_;          // CSR: lot edges near a cell
  std::vector<std::uint32_t> building_start_, building_list_;  // CSR: buildings near a cell
  std::vector<KeepOff> keep_off_;
  std::vector<std::uint32_t> keep_start_, keep_list_;  // CSR: keep-off lines near a cell
};

}  // namespace gf::ppm
