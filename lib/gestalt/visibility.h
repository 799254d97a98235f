// Visibility terms of the grouping energy (thesis 3.4, eq. 3.4-3.7), by ray
// casting with Embree.
//
//   element visibility A(p)   eq. 3.7: the share of rays from points on
//                             element p's surface, over the sphere of
//                             directions, that leave the scene without
//                             hitting another element (elements of p's own
//                             group do not block, nor does a larger part
//                             within the layer depth, see layer_depth).
//   group dominance tau(g)    eq. 3.4-3.6, averaged over view directions D
//                             (Poisson-disk on the sphere): per direction an
//                             orthographic ID buffer; rho = projected area of
//                             the group / sum of its elements' projected
//                             areas (self-occlusion), sigma = visible
//                             projected area of the group with the rest of
//                             the scene present / its area alone (occlusion
//                             by others), tau = rho * sigma. A pixel is
//                             seen on the highest layer met within the
//                             layer depth of its nearest hit.
// Deterministic: directions and sample points come from the seed; results do
// not depend on the thread count. Metres, z up.
//
// Bad input: a group_of of the wrong size, or a group naming an element that
// does not exist, throws InputError. An element without triangles blocks
// nothing and has A = 1; an empty group, or one that covers no pixel from
// any direction, has tau-bar = 0. No elements: empty results.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/progress.h"
#include "mesh/model.h"

namespace gf::gestalt {

struct VisibilityOptions {
  int views = 64;              // view directions for group dominance (Poisson-disk on the sphere, see
                               // view_directions)
  int resolution = 256;        // ID-buffer side, pixels
  int rays_per_element = 256;  // rays for element visibility
  std::uint64_t seed = 1;
  // A camera for view-dependent values (3.7.3): when set, only this
  // direction (from the camera towards the model) is used.
  bool has_camera = false;
  double camera_direction[3] = {0.0, 0.0, -1.0};
  // Coplanar layers: LoD3 windows and doors lie in, or a few centimetres
  // behind, the plane of their wall, which would hide them from every view.
  // Where a ray meets a smaller part (a higher layer, element_layers) within
  // this depth of a larger one, the smaller part is the one seen: it wins the
  // pixel in group dominance, and the larger part does not block its rays in
  // element visibility. Metres; <= 0: min(0.01 x the bounding sphere's
  // radius, 0.3 m), the depth of a window reveal.
  double layer_depth = 0.0;
  // Where a part is seen from (the facing of element_visibility) is where an
  // eye can be, above the ground: the model's lowest point. A ray that goes
  // down from height h above it meets the ground after h / |d_z|; where that
  // is less than this reach, the ray ends in the ground beside the part, where
  // no eye is, and is left out of the facing (not of A(p), eq. 3.7). So a
  // step, a plinth or a slab on the ground is seen from the front and from
  // above, not from underneath through itself, while a window 2 m up keeps
  // the street below it. Metres, a person's eye height; 0: every open ray
  // counts.
  double eye_height = 1.6;
};

// One layer per factor 4 of surface area below the largest element (0 for
// the largest, 31 for an element without area), so that a window is a layer
// above its wall and a wall's parts of similar size share one.
std::vector<int> element_layers(const std::vector<double>& areas);

// The layer depth used for `model` (resolves the default of layer_depth).
double layer_depth(const mesh::Model& model, const VisibilityOptions& options);

// A(p) for every element; `group_of[p]` names p's group (elements of one
// group do not occlude each other); -1 = p is alone. With `facing`, also per
// element the mean of the unit directions of its rays that leave the scene
// and can meet an eye (eye_height): where the element is seen from. Its
// length is (1 + cos b) / 2 for a part seen from a cap of directions of
// half-angle b: 1/2 for a flat part seen from one half-space (a window in a
// wall), near 0 for one seen evenly from all around (a free-standing
// column). It is the zero vector for a part seen from nowhere, and for one
// whose few rays could point one way by chance: k such rays count as a side
// only where Rayleigh's test rejects uniform directions at 1 % (3 k R^2 >
// 11.34, R the mean's length), so a part glimpsed through 5 of 64 rays
// constrains nothing.
std::vector<double> element_visibility(const mesh::Model& model, const std::vector<std::int32_t>& group_of,
                                       const VisibilityOptions& options, Progress& progress,
                                       std::vector<mesh::Vec3>* facing = nullptr);

// tau-bar(g) for every group (lists of element ids).
std::vector<double> group_dominance(const mesh::Model& model, const std::vector<std::vector<std::uint32_t>>& groups,
                                    const VisibilityOptions& options, Progress& progress);

// The view directions group_dominance uses (unit vectors, rays travel along
// them): with has_camera the normalised camera direction alone; otherwise
// `views` points by dart throwing on the sphere with minimum geodesic
// distance sqrt(4 pi / views) / 1.5 (shrunk by 10% whenever 200 darts in a
// row fail), from the seed.
std::vector<mesh::Vec3> view_directions(const VisibilityOptions& options);

namespace detail {

// The model's elements in one Embree scene, geometry id = element id
// (lib/adapters/embree_visibility.cpp, the only file that includes Embree
// for this). Thread safe after construction.
class ElementScene {
 public:
  explicit ElementScene(const mesh::Model& model);
  ~ElementScene();
  ElementScene(const ElementScene&) = delete;
  ElementScene& operator=(const ElementScene&) = delete;

  // The coplanar-layer rule for `blocked`: per element its layer
  // (element_layers), and the depth in metres within which a larger part
  // (a lower layer) does not block: measured from the ray's origin to the
  // plane of the triangle hit, so that grazing rays pass as well.
  struct Layers {
    std::vector<int> layer;
    double depth = 0.0;
  };

  // True when the ray origin + t direction, t > 0, meets an element that is
  // not `self` and not in `self`'s group (group_of[self] >= 0); with
  // `layers`, hits on a lower layer than self's whose triangle's plane is
  // within layers->depth of `origin` do not count either. `direction` must
  // be a unit vector.
  bool blocked(const mesh::Vec3& origin, const mesh::Vec3& direction, std::uint32_t self,
               const std::vector<std::int32_t>& group_of, const Layers* layers = nullptr) const;

  // Every element the ray meets (each once, unordered) into `hits`; returns
  // the nearest one, or -1 when it meets none.
  std::int64_t all_hits(const mesh::Vec3& origin, const mesh::Vec3& direction, std::vector<std::uint32_t>& hits) const;
  // The same, with the distance along the ray of the first hit on each
  // element in `distances` (parallel to `hits`).
  std::int64_t all_hits(const mesh::Vec3& origin, const mesh::Vec3& direction, std::vector<std::uint32_t>& hits,
                        std::vector<double>& distances) const;

 private:
  std::int64_t collect(const mesh::Vec3& origin, const mesh::Vec3& direction, std::vector<std::uint32_t>& hits,
                       std::vector<double>* distances) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace detail

}  // namespace gf::gestalt
