// How a level of detail looks against level 0 (lod-chain, issue metrics):
// geometric distances and orthographic silhouettes, computed with Embree.
//
// Geometry: symmetric Hausdorff and mean distance between two models'
// surfaces, from `samples` area-weighted random surface points of each
// (from the seed), each to its closest point on the other surface (a
// uniform grid of triangles searched ring by ring; exact closest points on
// triangles). Metres; the caller divides by level 0's box diagonal.
//
// Buffers: orthographic views framed on a bounding sphere (centre, radius)
// that every compared model shares, `resolution` pixels a side, one ray per
// pixel centre. View directions: `views` Poisson-disk (dart throwing, from
// the seed) directions whose elevation is above -10 degrees (the camera
// looks down or level), plus one along each wall plane holding at least 5 %
// of the area: walls are triangles whose normal is within 10 degrees of
// horizontal, grouped by their normal's azimuth in 10-degree bins; each bin
// with >= 5 % of the total area gives one horizontal view looking against
// its mean normal. Silhouette IoU per view = |hit in both| / |hit in
// either| (1 when neither is hit).
//
// Deterministic for the same inputs and seed, whatever the thread count.
// Empty models: distances are infinite (0 between two empty ones), IoU 1
// between two empty ones and 0 against a non-empty one.
//
// Details (lib/lod/metrics.cpp):
// - "Empty" = no triangle of positive area (zero-area triangles are neither
//   sampled nor measured against). `samples` points are drawn on each model,
//   split over its triangles by area.
// - Wall bins are centred on multiples of 10 degrees of the outward normal's
//   azimuth (triangle winding gives the normal); wall views follow the
//   `views` darts in bin order (azimuth 0, 10, ... degrees). An empty frame
//   gives centre (0, 0, 0), radius 1 and no wall views.
// - Image basis: up = world z projected on the image plane (world x when a
//   view looks within about 26 degrees of vertical), right = direction x up,
//   row 0 at the top; rays start 2 x radius back from the centre.
// - Per view, a model covering no pixel counts as empty there.
// - Bad input throws InputError: samples = 0, views < 0, resolution < 1, a
//   radius that is not positive and finite, a zero view direction, a
//   triangle index past its element's vertices, masks of different view
//   counts or sizes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mesh/model.h"

namespace gf::lod {

using Vec3 = mesh::Vec3;

struct Distances {
  double hausdorff = 0;  // max over both directions of the largest sample distance, metres
  double mean = 0;       // mean of both directions' mean sample distances, metres
};

// The image plane of a view looking along `direction` (unit or not): up =
// world z projected on it (world x when looking within about 26 degrees of
// vertical), right = direction x up; both unit. Every view here uses it.
struct ImageBasis {
  Vec3 right{1, 0, 0}, up{0, 0, 1};
};
ImageBasis image_basis(const Vec3& direction);

Distances surface_distances(const mesh::Model& a, const mesh::Model& b, std::size_t samples = 50000,
                            std::uint64_t seed = 1);

struct ViewSet {
  Vec3 centre{0, 0, 0};
  double radius = 1;  // metres
  int resolution = 256;
  std::vector<Vec3> directions;  // unit, the way each view looks
};

// Views framed on `frame`'s bounding sphere (box centre, half its diagonal).
ViewSet make_views(const mesh::Model& frame, int views = 32, int resolution = 256, std::uint64_t seed = 1);

// The coverage mask of `model` in each view, row-major, 1 = a ray hits.
std::vector<std::vector<std::uint8_t>> silhouettes(const mesh::Model& model, const ViewSet& views);

struct SilhouetteStats {
  double mean = 1, p5 = 1, min = 1;  // over views, p5 nearest-rank
  std::vector<double> per_view;
};

SilhouetteStats silhouette_iou(const std::vector<std::vector<std::uint8_t>>& a,
                               const std::vector<std::vector<std::uint8_t>>& b);

// --- Buffers: depth, normal and element per pixel ----------------------------
//
// The same rays as silhouettes (same views, framing, image basis, pixel
// order, bad-input checks), keeping per pixel what the nearest hit saw.
// Per view, row-major, resolution^2 entries in each vector:
// - hit: 1 where the ray meets the model, else 0;
// - depth: distance along the (unit) ray from its start (2 x radius back
//   from the centre) to the nearest hit, metres; +infinity on a miss;
// - normal: the unit geometric normal of the triangle hit, turned toward the
//   viewer (dot(normal, -direction) >= 0, so winding does not matter);
//   (0, 0, 0) on a miss;
// - element: the hit element's index in model.elements (its id when ids
//   are 0, 1, ... in order), -1 on a miss.
// The triangle hit: Embree (gestalt's ElementScene) gives the nearest
// element and its distance; among that element's triangles the one the ray
// crosses nearest (Moeller-Trumbore, exact bounds, in double; ties to the
// lower triangle) gives the normal; when rounding lets the ray slip between
// the element's triangles, the triangle closest to the hit point (lowest
// index on ties) does. Deterministic whatever the thread count.
struct ViewBuffers {
  std::vector<std::uint8_t> hit;
  std::vector<float> depth;
  std::vector<std::array<float, 3>> normal;
  std::vector<std::int32_t> element;
};

std::vector<ViewBuffers> view_buffers(const mesh::Model& model, const ViewSet& views);

// Buffers of `b` (a level of detail, say) against `a` (level 0), per view,
// then averaged over views. `diagonal` (metres; level 0's box diagonal)
// scales the depth thresholds. Over the pixels hit in both:
// - depth_share: share whose depths differ by more than 0.5 % of diagonal;
// - n10: share whose normals differ by more than 10 degrees;
// - normal_mean_deg: mean angle between the normals, degrees.
// These three average over the views with at least one pixel hit in both
// (0 when there is none).
// - edge_f1: an edge pixel is one whose right or lower neighbour differs
//   from it: hit against miss, or both hit with a depth jump > 1 % of
//   diagonal, normals more than 30 degrees apart, or another element.
//   Precision = share of b's edge pixels with an edge pixel of a within
//   1 px (its 8-neighbourhood or itself), recall = share of a's edge pixels
//   with one of b's within 1 px, F1 = 2PR / (P + R): 1 when neither has edge
//   pixels, 0 when only one has. Averaged over all views (1 for no views).
// Bad input throws InputError: a diagonal that is not positive and finite,
// different view counts, a view whose four vectors differ in size, or whose
// size differs between a and b or is not a square.
struct BufferStats {
  double depth_share = 0;
  double n10 = 0;
  double normal_mean_deg = 0;
  double edge_f1 = 1;
};

BufferStats compare_buffers(const std::vector<ViewBuffers>& a, const std::vector<ViewBuffers>& b, double diagonal);

}  // namespace gf::lod
