// A lot-aligned binary raster: which pixels are inside a lot and which of
// them are covered by vegetation. The common input of lot_features.h, made
// from generated plants (training pairs), from surveyed tree positions
// (inventories) or by stencilling a georeferenced coverage map.
//
// Geometry: pixels are squares of `pixel` metres on an axis-aligned grid in
// the lot's local metres; pixel (i, j) spans [origin.x + i * pixel, +pixel) x
// [origin.y + j * pixel, +pixel), rows go up in y. The grid covers the lot's
// bounding box plus a margin of two pixels, so every edge of the lot has
// outside pixels next to it. A pixel is inside when its centre is inside the
// lot polygon (even-odd rule, holes excluded); covered pixels are always
// inside (coverage is clipped to the lot).
//
// Bad input (gf::InputError naming the lot): pixel <= 0 or not finite, a lot
// with no area, a grid of more than 64 million pixels.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "geo/polygon.h"
#include "ppm/place.h"
#include "ppm/site.h"

namespace gf::coverage {

struct LotRaster {
  double pixel = 0.5;  // metres
  geo::Vec2 origin;    // lower-left corner of pixel (0, 0), metres
  int w = 0, h = 0;
  std::vector<std::uint8_t> inside;   // w * h, row by row from the bottom: 1 = pixel centre in the lot
  std::vector<std::uint8_t> covered;  // w * h: 1 = vegetation (only where inside)

  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + i; }
  geo::Vec2 centre(int i, int j) const { return {origin.x + (i + 0.5) * pixel, origin.y + (j + 0.5) * pixel}; }
};

// The grid of a lot with its inside mask and nothing covered.
LotRaster lot_grid(const ppm::Lot& lot, double pixel);

// Disks of each plant's sampling radius (Plant::radius), or of its crown
// radius with `use_crowns`, clipped to the lot. A pixel is covered when its
// centre lies strictly within a disk.
LotRaster render_plants(const ppm::Lot& lot, const std::vector<ppm::Plant>& plants, double pixel, bool use_crowns);

// Disks of `disk_radius` metres at surveyed tree positions (a tree
// inventory), clipped to the lot; points outside the lot still cover the
// part of their disk that reaches in. disk_radius must be > 0.
LotRaster render_points(const ppm::Lot& lot, const std::vector<geo::Vec2>& points, double disk_radius, double pixel);

// Stencil of a coverage map by a lot: `covered_at` is asked at the centre of
// every inside pixel (lot metres) and says whether the map shows vegetation
// there (the caller resamples its georeferenced mask, e.g. nearest pixel).
LotRaster stencil(const ppm::Lot& lot, const std::function<bool(geo::Vec2)>& covered_at, double pixel);

}  // namespace gf::coverage
