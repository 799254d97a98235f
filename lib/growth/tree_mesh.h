// Triangle meshes of a grown plant (growth/skeleton.h) at four levels of
// detail, for the glTF writer (io/gltf.h) and the preview renderer.
//
//   full      bark as generalised cylinders along every parent->child
//             segment, ring side count from the branch radius
//             (ceil(2 pi r / bark_edge), clamped to min_sides..max_sides);
//             rings are shared along unbranched chains of equal side count;
//             no caps. Leaves: leaves_per_node quads per leaf node, oriented
//             from the seed (the same seed gives the same mesh).
//   reduced   the same bark with at most reduced_max_sides sides and only
//             segments whose radius is at least reduced_min_radius; leaf
//             nodes merged into clusters on a grid of cluster_size metres,
//             one pair of crossed quads per cluster.
//   billboard two crossed vertical unit quads (unit_billboard), scaled per
//             plant to its crown (TreeMeshes::crown_min/max): shared by all
//             plants of a species and instanced.
//   points    one point per leaf cluster (the reduced LoD's clusters).
//
// Frame: metres, z up, relative to the skeleton's base (node 0), x east,
// y north. Triangles are counter-clockwise seen from outside; normals have
// unit length; uv is (around, along) for bark and 0..1 for quads.
// A skeleton with mismatched per-node arrays or a parent index that is not
// lower than its node throws InputError.
#pragma once

#include <cstdint>
#include <vector>

#include "geo/polygon.h"
#include "growth/skeleton.h"

namespace gf::growth {

struct Mesh {
  std::vector<float> positions;        // xyz
  std::vector<float> normals;          // xyz, unit length
  std::vector<float> uv;               // uv (empty for point meshes)
  std::vector<std::uint32_t> indices;  // triangles (empty for point meshes)

  std::size_t vertex_count() const { return positions.size() / 3; }
  bool empty() const { return positions.empty(); }
};

struct MeshOptions {
  double bark_edge = 0.05;           // target ring edge length, metres
  int min_sides = 3;                 // ring sides of the thinnest twig
  int max_sides = 12;                // ring sides of the trunk
  int leaves_per_node = 3;           // quads per leaf node (full LoD)
  double leaf_size = 0.35;           // quad side, metres
  int reduced_max_sides = 5;         // reduced LoD ring sides at most
  double reduced_min_radius = 0.02;  // reduced LoD keeps segments at least this thick, metres
  double cluster_size = 1.0;         // leaf cluster grid, metres (reduced LoD and points)
  std::uint64_t seed = 1;            // leaf orientation
};

struct TreeMeshes {
  Mesh bark, leaves;                  // full LoD
  Mesh reduced_bark, reduced_leaves;  // reduced LoD
  Mesh points;                        // one point per leaf cluster (normals up)
  Vec3 crown_min, crown_max;          // bounds of all nodes (and leaf quads), relative to the base
};

TreeMeshes mesh_tree(const Skeleton& skeleton, const MeshOptions& options);

// Two crossed vertical quads, x and y in -0.5..0.5, z in 0..1 (z up).
Mesh unit_billboard();

// A building as a prism: walls along every ring (outer and holes, flat
// normals) and a flat roof over the outer ring (ear clipping; holes are not
// cut out of the roof). Metres, z up, relative to `origin`. Rings with fewer
// than 3 vertices or a height <= 0 give nothing.
void extrude_footprint(Mesh& mesh, const geo::Polygon& footprint, double height, geo::Vec2 origin);

// Checks the skeleton's invariants (see skeleton.h); throws InputError.
void check_skeleton(const Skeleton& skeleton);

}  // namespace gf::growth
