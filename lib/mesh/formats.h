// Format readers behind mesh/read.h; each lives in lib/adapters/ with the
// library it wraps. Not for direct use: read_model checks paths, applies the
// ElementMode and drops degenerate faces afterwards.
#pragma once

#include <string>
#include <string_view>

#include "mesh/model.h"

namespace gf::mesh::detail {

// Wavefront OBJ text (mesh/read.cpp). One element per o/g name; `where` names
// the file in errors.
Model parse_obj(std::string_view text, const std::string& where, Up up);

// glTF 2.0 / GLB (adapters/tinygltf_reader.cpp). One element per primitive of
// each node's mesh, world transforms applied, y up converted to z up.
Model read_gltf(const std::string& path);

// PLY / OFF (adapters/openmesh_io.cpp): the whole mesh as one element, named
// after the file's stem.
Model read_openmesh(const std::string& path, Up up);

// Throws InputError unless every coordinate is finite and every index is in
// range; drops faces with a repeated vertex or zero area, returns how many.
std::size_t check_and_clean(Element& e, const std::string& where);

}  // namespace gf::mesh::detail
