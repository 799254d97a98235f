// Per-element geometry: centroid, box, principal axes, area, volume, and a
// rotation-invariant shape descriptor with a similarity in [0, 1].
//
// All moments are of the surface (area-weighted over the triangles), not of
// the vertices, so they do not depend on how finely a part is tessellated.
// Shape descriptor: the D2 shape distribution of Osada, Funkhouser, Chazelle
// and Dobkin, "Shape distributions", ACM TOG 21(4), 2002: the histogram of
// distances between random pairs of surface points, distances divided by
// their mean (scale-free). It needs no pose normalisation (invariant to
// rotation, translation and mirroring by construction), copes with open,
// non-manifold and multi-component "soup" parts that are the norm in
// CityGML/IFC exports (no watertightness or consistent normals needed), and
// is cheap. D2 alone confuses flat parts of different proportions, so the
// sorted PCA extent ratios (also rotation-invariant) go with it, and the
// largest extent gives an optional size term (repeated windows share a size;
// a wall does not).
//
// Bad input: an element without triangles of positive area gives area 0,
// centroid = vertex mean (or 0), identity axes, zero extents, an all-zero
// histogram, closed = false; surface_samples returns an empty vector.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "core/rng.h"
#include "mesh/model.h"

namespace gf::mesh {

struct DescriptorOptions {
  std::size_t d2_pairs = 4096;   // random point pairs for the D2 histogram (error about 1.5 % per bin of 32)
  int d2_bins = 32;              // histogram bins over [0, d2_range) x mean distance
  double d2_range = 3.0;         // distances beyond are counted in the last bin
  double weld_tolerance = 1e-6;  // metres, for the closedness test
};

struct Descriptor {
  Vec3 centroid{0, 0, 0};  // area-weighted surface centroid, metres
  Vec3 aabb_min{0, 0, 0}, aabb_max{0, 0, 0};
  std::array<Vec3, 3> axes{};                 // principal axes, unit, right-handed, by decreasing spread
  Vec3 sigma{0, 0, 0};                        // surface standard deviation along each axis, metres
  Vec3 extents{0, 0, 0};                      // vertex extent (max - min) along each axis, metres
  double area = 0;                            // m^2
  bool closed = false;                        // every welded edge in exactly two triangles
  double volume = 0;                          // m^3, divergence theorem; 0 unless closed and consistently oriented
  std::array<double, 2> extent_ratios{0, 0};  // extents[1]/extents[0], extents[2]/extents[0]
  std::vector<double> d2;                     // D2 histogram, sums to 1 (all zero for an empty element)
};

Descriptor describe(const Element& e, Rng& rng, const DescriptorOptions& options = {});

// describe() for every element of `model`, in parallel: element i draws from
// Rng(derive_seed(s, i)) with s = rng.bits() (one draw), so the result does
// not depend on the thread count. `done` (may be empty) is called once per
// element, from worker threads.
std::vector<Descriptor> describe_all(const Model& model, Rng& rng, const DescriptorOptions& options = {},
                                     const std::function<void()>& done = {});

// `n` points uniformly distributed over the surface (area-weighted triangle
// choice, uniform barycentric coordinates); empty if the area is 0.
std::vector<Vec3> surface_samples(const Element& e, std::size_t n, Rng& rng);

struct SimilarityWeights {
  double d2 = 0.5;      // 1 - L1/2 between the D2 histograms
  double ratios = 0.3;  // 1 - mean |difference| of the two extent ratios
  double size = 0.2;    // min/max of the largest extents; 0 = pure shape
};

// Weighted mean of the terms above, in [0, 1]; 1 for identical descriptors.
double descriptor_similarity(const Descriptor& a, const Descriptor& b, const SimilarityWeights& w = {});

}  // namespace gf::mesh
