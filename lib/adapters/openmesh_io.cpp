// SPDX-License-Identifier: GPL-3.0-or-later
// PLY and OFF reading for mesh/read.h through OpenMesh: the only file that
// includes OpenMesh. Faces OpenMesh cannot add to its halfedge structure
// (complex edges of a non-manifold soup) are re-added by its importer with
// duplicated vertices; mesh/read.cpp welds them back when it splits.
//
// The whole file is checked first (mesh/ply_off_check.h), so that OpenMesh
// only sees files it reads as they are; its messages on stderr are silenced
// while it reads, and what it made is compared with what the check counted.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/output.h"
#include "mesh/formats.h"
#include "mesh/ply_off_check.h"

namespace gf::mesh::detail {

namespace {
struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

// Disables OpenMesh's log and error streams for its lifetime.
class QuietOpenMesh {
 public:
  QuietOpenMesh() : err_(omerr().is_enabled()), log_(omlog().is_enabled()), out_(omout().is_enabled()) {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~QuietOpenMesh() {
    if (err_) omerr().enable();
    if (log_) omlog().enable();
    if (out_) omout().enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

 private:
  bool err_, log_, out_;
};
}  // namespace

Model read_openmesh(const std::string& path, Up up, const ReadOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  MeshFileCounts counts;
  {
    const std::string bytes = read_file(path);
    counts = ext == ".off" ? check_off(bytes, path, options) : check_ply(bytes, path, options);
  }
  PolyMesh mesh;
  OpenMesh::IO::Options opt;
  bool ok = false;
  {
    const QuietOpenMesh quiet;
    ok = OpenMesh::IO::read_mesh(mesh, path, opt);
  }
  if (!ok) throw InputError(path, "cannot read PLY/OFF (OpenMesh failed to parse it)");
  // OpenMesh adds vertices (copies for non-manifold faces), never faces.
  if (mesh.n_vertices() < counts.vertices || mesh.n_faces() != counts.faces - counts.dropped)
    throw InputError(path, "OpenMesh read " + std::to_string(mesh.n_vertices()) + " vertices and " +
                               std::to_string(mesh.n_faces()) + " faces where the file has " +
                               std::to_string(counts.vertices) + " and " +
                               std::to_string(counts.faces - counts.dropped) + " (the file changed while read?)");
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
    for (std::size_t i = 1; i + 1 < poly.size(); ++i)
      e.triangles.insert(e.triangles.end(), {poly[0], poly[i], poly[i + 1]});
  }
  Model m;
  m.up = up;
  m.dropped_degenerate = counts.dropped;
  m.elements.push_back(std::move(e));
  return m;
}

}  // namespace gf::mesh::detail
