// SPDX-License-Identifier: GPL-3.0-or-later
// lod/baseline.h through OpenMesh's Decimater: quadric error priority with
// normal flipping forbidden, on the welded elements as one TriMesh.
// Collapses are halfedge collapses, so every vertex left is an input vertex.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cstdint>
#include <vector>

#include "lod/baseline_detail.h"

namespace gf::lod::detail {

namespace {
struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;
}  // namespace

BaselineResult decimate_openmesh(const mesh::Model& model, std::size_t target_triangles) {
  const Concatenation c = concatenate(model);
  TriMesh tm;
  OpenMesh::VPropHandleT<std::uint32_t> global;  // the concatenation's vertex, hence its element
  tm.add_property(global);
  std::vector<TriMesh::VertexHandle> handle;
  handle.reserve(c.centred.size());
  for (std::uint32_t g = 0; g < c.centred.size(); ++g) {
    const auto& p = c.centred[g];
    handle.push_back(tm.add_vertex(TriMesh::Point(p[0], p[1], p[2])));
    tm.property(global, handle.back()) = g;
  }
  // add_face reports each complex edge on omerr; they are counted instead.
  const bool errors_shown = ::omerr().is_enabled();
  ::omerr().disable();
  std::size_t rejected = 0;
  for (std::size_t t = 0; t + 2 < c.indices.size(); t += 3)
    if (!tm.add_face(handle[c.indices[t]], handle[c.indices[t + 1]], handle[c.indices[t + 2]]).is_valid()) ++rejected;
  if (errors_shown) ::omerr().enable();

  tm.request_face_normals();  // before ModNormalFlipping, which would say so on omerr
  tm.update_face_normals();
  // The Decimater releases the status it requested when it goes: without
  // our own request, garbage_collection would find no deleted flags.
  tm.request_vertex_status();
  tm.request_edge_status();
  tm.request_face_status();
  {
    OpenMesh::Decimater::DecimaterT<TriMesh> decimater(tm);
    OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle normal_flipping;
    decimater.add(quadric);
    decimater.add(normal_flipping);
    decimater.initialize();
    decimater.decimate_to_faces(0, target_triangles);
  }
  tm.garbage_collection();

  std::vector<std::uint32_t> indices;
  indices.reserve(3 * tm.n_faces());
  for (const auto f : tm.faces())
    for (const auto v : tm.fv_range(f)) indices.push_back(tm.property(global, v));
  return split_elements(model, c, indices, "openmesh_decimater", rejected);
}

}  // namespace gf::lod::detail
