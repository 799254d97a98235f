// SPDX-License-Identifier: GPL-3.0-or-later
// PLY and OFF reading for mesh/read.h through OpenMesh: the only file that
// includes OpenMesh. Faces OpenMesh cannot add to its halfedge structure
// (complex edges of a non-manifold soup) are re-added by its importer with
// duplicated vertices; mesh/read.cpp welds them back when it splits.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <filesystem>

#include "core/error.h"
#include "mesh/formats.h"

namespace gf::mesh::detail {

namespace {
struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;
}  // namespace

Model read_openmesh(const std::string& path, Up up) {
  PolyMesh mesh;
  OpenMesh::IO::Options opt;
  if (!OpenMesh::IO::read_mesh(mesh, path, opt)) throw InputError(path, "cannot read PLY/OFF (OpenMesh failed to parse it)");
  Element e;
  e.name = std::filesystem::path(path).stem().string();
  e.positions.reserve(mesh.n_vertices());
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    e.positions.push_back(up == Up::y ? Vec3{p[0], p[2] == 0.0 ? 0.0 : -p[2], p[1]} : Vec3{p[0], p[1], p[2]});
  }
  for (const auto f : mesh.faces()) {
    std::vector<std::uint32_t> poly;
    for (const auto v : mesh.fv_range(f)) poly.push_back(static_cast<std::uint32_t>(v.idx()));
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) e.triangles.insert(e.triangles.end(), {poly[0], poly[i], poly[i + 1]});
  }
  Model m;
  m.up = up;
  m.elements.push_back(std::move(e));
  return m;
}

}  // namespace gf::mesh::detail
