// A fixed-length description of a lot's coverage raster (lot_raster.h), the
// input of the learned parameter model (param_model.h, thesis 5.5, stage 2).
//
// Every feature is computed from the inside and covered masks alone (plus the
// lot's medial axis), so that generated plants, a stencilled coverage map and
// disks rendered at surveyed tree positions give the same kind of vector.
// Units: metres, square metres, or dimensionless shares as listed. A feature
// that is undefined for a raster (e.g. nearest neighbours with fewer than two
// disks) is 0.
//
// Building blocks (all in lot_features.cpp, plain C++):
//   E(p)  distance of an inside pixel to the lot edge (exact Euclidean
//         distance transform to the nearest outside pixel, minus half a pixel)
//   D(p)  distance of a covered pixel to the nearest uncovered inside pixel
//         (outside pixels are neither: a disk clipped by the lot edge keeps
//         its radius as its peak value)
//   disks local maxima of D, at least one pixel deep, greedily suppressed in
//         decreasing D (a peak within the radius of a stronger one is
//         dropped): estimated plant centres with their radii
//   components  4-connected covered components
//   dilations   inside pixels within s metres of a covered pixel, s = 2, 4, 8
//   axis        distance of a pixel to the lot's medial axis (polylines
//               rasterised at half-pixel steps, then distance transform)
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "coverage/lot_raster.h"
#include "geo/medial_axis.h"
#include "ppm/site.h"

namespace gf::coverage {

inline constexpr std::size_t lot_feature_count = 58;

// Feature names in vector order (documented in lot_features.cpp).
const std::array<const char*, lot_feature_count>& lot_feature_names();

// Features of `raster`; `axis` is the medial axis of the lot it was made from
// (ppm::lot_medial_axis), in the same metres.
std::vector<double> lot_features(const LotRaster& raster, const std::vector<geo::MedialBranch>& axis);

// The same, computing the lot's medial axis (throws what geo::medial_axis throws).
std::vector<double> lot_features(const ppm::Lot& lot, const LotRaster& raster);

}  // namespace gf::coverage
