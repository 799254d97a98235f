// The plants placed so far in one lot, in a uniform grid of linked cells, for
// the spacing rule of variable-radii Poisson-disk sampling (thesis 5.4.3):
// a new plant y with radius r(y) is allowed only if |y - x| >= r(x) + r(y)
// for every plant x already placed, of any layer.
#pragma once

#include <cstdint>
#include <vector>

#include "geo/polygon.h"

namespace gf::ppm {

struct PlacedPlant {
  geo::Vec2 position;
  double radius = 0.0;  // sampling radius r, metres
  int layer = 0;
};

class PlantIndex {
 public:
  // `box` bounds the positions (others are clamped into edge cells);
  // `cell` is the cell size in metres (about the typical radius).
  PlantIndex(const geo::Box& box, double cell);

  // True when a plant at p with radius r would break the spacing rule.
  bool conflicts(geo::Vec2 p, double r) const;
  void insert(const PlacedPlant& plant);
  // Replaces the content (used after tau deactivates samples).
  void assign(std::vector<PlacedPlant> plants);

  const std::vector<PlacedPlant>& plants() const { return plants_; }
  double max_radius() const { return max_radius_; }

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;

  geo::Vec2 origin_;
  double cell_ = 1.0, inv_cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  double max_radius_ = 0.0;
  std::vector<std::int32_t> head_;  // first plant of each cell, -1 if none
  std::vector<std::int32_t> next_;  // next plant in the same cell
  std::vector<PlacedPlant> plants_;
};

}  // namespace gf::ppm
