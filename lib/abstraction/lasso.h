// The headless lasso (lod-chain --region-lasso): a camera and a closed
// polyline drawn on its image select the parts a person sees inside it.
//
// JSON: {"camera": {...} (io/camera.h), "lasso": [[x, y], ...]} in the
// camera's pixels (origin top left). The polyline is closed when its last
// point lies within 10 % of its length of its first (a closed stroke,
// sketch.h); the closing edge is implied.
//
// Selected: every element that owns at least one pixel of the camera's ID
// buffer (sketch.h id_buffer: nearest part, coplanar layers resolved to the
// smaller one) whose centre lies inside the polygon (even-odd rule), so the
// back of a building behind the lasso is not taken. Parts hidden behind
// others inside the lasso are not selected either: what the camera cannot
// see there stays as it is.
//
// Bad input throws InputError(where, ...): no camera (or a bad one), no
// "lasso" array, fewer than 3 points, a point that is not [x, y], not
// finite or off the image, a polyline that is not closed (its ends and
// length given).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abstraction/raster.h"
#include "io/camera.h"
#include "mesh/model.h"

namespace gf::abstraction {

struct Lasso {
  io::Camera camera;
  std::vector<Pixel2> points;
};

Lasso parse_lasso(const nlohmann::json& doc, const std::string& where);

// Per element of `model`: inside the lasso.
std::vector<bool> lasso_region(const mesh::Model& model, const Lasso& lasso);

}  // namespace gf::abstraction
