// Checks of a whole PLY or OFF file before OpenMesh reads it
// (adapters/openmesh_io.cpp).
//
// OpenMesh's readers trust the header: they reserve the declared counts (a
// header claiming 10^9 vertices is an allocation of gigabytes), loop over
// them without stopping at the end of the file, look for end_header without
// a bound, drop faces whose indices are out of range with a line on stderr,
// and misread layouts they do not know (list properties they skip as
// scalars, integer coordinates in binary files, values a std::istream
// cannot parse). These checks walk the file the way OpenMesh will read it,
// token by token or byte by byte, and refuse with InputError, naming the
// header line, vertex or face, whatever it would misread; mesh/read.h lists
// the cases. Nothing is allocated per declared count: the counts are first
// compared with the file's size, then the data is walked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "mesh/read.h"

namespace gf::mesh::detail {

// end_header must lie in this prefix of a PLY file.
constexpr std::size_t max_ply_header_bytes = 64 * 1024;

struct MeshFileCounts {
  std::uint64_t vertices = 0;   // as declared, and present
  std::uint64_t faces = 0;      // as declared, and present
  std::uint64_t dropped = 0;    // faces OpenMesh leaves out: fewer than 3 vertices, or a vertex repeated
  std::uint64_t triangles = 0;  // of the other faces, fan-triangulated
};

// `bytes` is the whole file, `where` names it in errors. Limits:
// max_vertices, and max_triangles for the faces' triangles (and the face
// count).
MeshFileCounts check_ply(std::string_view bytes, const std::string& where, const ReadOptions& limits);
MeshFileCounts check_off(std::string_view bytes, const std::string& where, const ReadOptions& limits);

}  // namespace gf::mesh::detail
