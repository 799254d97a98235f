#include "ppm/plant_index.h"

#include <algorithm>
#include <cmath>

namespace gf::ppm {

PlantIndex::PlantIndex(const geo::Box& box, double cell) {
  const double w = std::max(box.width(), 1e-3), h = std::max(box.height(), 1e-3);
  cell_ = std::max(cell, 1e-3);
  // At most about four million cells.
  if ((w / cell_ + 1) * (h / cell_ + 1) > 4.0e6) cell_ = std::sqrt(w * h / 4.0e6) * 1.05;
  inv_cell_ = 1.0 / cell_;
  origin_ = box.min;
  nx_ = static_cast<int>(w * inv_cell_) + 1;
  ny_ = static_cast<int>(h * inv_cell_) + 1;
  head_.assign(static_cast<std::size_t>(nx_) * ny_, -1);
}

int PlantIndex::cell_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x) * inv_cell_)), 0, nx_ - 1);
}
int PlantIndex::cell_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y) * inv_cell_)), 0, ny_ - 1);
}

bool PlantIndex::conflicts(geo::Vec2 p, double r) const {
  const double reach = r + max_radius_;
  const int i0 = cell_x(p.x - reach), i1 = cell_x(p.x + reach);
  const int j0 = cell_y(p.y - reach), j1 = cell_y(p.y + reach);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      for (std::int32_t k = head_[static_cast<std::size_t>(j) * nx_ + i]; k >= 0; k = next_[k]) {
        const PlacedPlant& q = plants_[k];
        const double d = r + q.radius;
        if (geo::distance_squared(p, q.position) < d * d) return true;
      }
  return false;
}

void PlantIndex::insert(const PlacedPlant& plant) {
  const std::size_t c = static_cast<std::size_t>(cell_y(plant.position.y)) * nx_ + cell_x(plant.position.x);
  next_.push_back(head_[c]);
  head_[c] = static_cast<std::int32_t>(plants_.size());
  plants_.push_back(plant);
  max_radius_ = std::max(max_radius_, plant.radius);
}

void PlantIndex::assign(std::vector<PlacedPlant> plants) {
  std::fill(head_.begin(), head_.end(), -1);
  next_.clear();
  plants_.clear();
  max_radius_ = 0.0;
  for (const PlacedPlant& p : plants) insert(p);
}

}  // namespace gf::ppm
