// Format readers behind mesh/read.h; each lives in lib/adapters/ with the
// library it wraps. Not for direct use: read_model checks paths, applies the
// ElementMode and drops degenerate faces afterwards.
#pragma once

#include <string>
#include <string_view>

#include "mesh/model.h"
#include "mesh/read.h"

namespace gf::mesh::detail {

// Wavefront OBJ text (mesh/read.cpp). One element per o/g name; `where` names
// the file in errors. Refuses more o/g names, vertices or triangles than the
// limits say.
Model parse_obj(std::string_view text, const std::string& where, Up up, const ReadOptions& limits = {});

// glTF 2.0 / GLB (adapters/tinygltf_reader.cpp). One element per primitive of
// each node's mesh, world transforms applied, y up converted to z up. Checks
// the file, its URIs, accessors and node hierarchy as read.h documents.
Model read_gltf(const std::string& path, const ReadOptions& options);

// PLY / OFF (adapters/openmesh_io.cpp): the whole mesh as one element, named
// after the file's stem, after mesh/ply_off_check.h has checked the file.
Model read_openmesh(const std::string& path, Up up, const ReadOptions& options);

// Throws InputError unless every coordinate is finite and at most
// `max_coordinate` in magnitude and every index is in range; drops faces with
// a repeated vertex or zero area, returns how many.
std::size_t check_and_clean(Element& e, const std::string& where, double max_coordinate = ReadOptions{}.max_coordinate);

}  // namespace gf::mesh::detail
