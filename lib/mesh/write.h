// Writing a model (mesh/model.h) back out, bytes returned for gf::OutputSet.
//
// OBJ: one `g <name>` per element in id order, `usemtl <material>` when the
// element has one, vertices with fixed "%.6f" formatting (byte-stable),
// relative (negative) face indices, so that an element's block is the same
// bytes wherever it stands in the file (abstract and lod-chain promise that
// untouched elements stay byte-identical). Coordinates are written z up unless `up` is
// Up::y, which applies the inverse of the reader's turn. With a non-empty
// `mtllib`, a `mtllib` line is written; write_mtl gives that file: one
// grey `newmtl` per distinct material name, sorted.
// GLB: through io/gltf.h, y up as glTF requires: one node per element named
// by the element (extras {"id": id}, and "label" when the element has one;
// the glTF reader reads it back), a mesh of one triangle primitive, node
// translation = element AABB centre (double) so float vertices keep
// georeferenced precision; one material per distinct name.
// `node_extras` (empty, or one entry per element): JSON objects whose members
// are added to that element's node extras (null entries add nothing).
// Newlines in names are written as spaces.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mesh/model.h"

namespace gf::mesh {

struct ObjWriteOptions {
  Up up = Up::z;       // axis convention of the written file
  std::string mtllib;  // name of the .mtl file to reference, or empty for none
  std::string header;  // comment lines written first (without '#'), or empty
};

std::string write_obj(const Model& model, const ObjWriteOptions& options = {});
std::string write_mtl(const Model& model);
std::string write_glb(const Model& model, const std::string& generator = "gestalt-forest",
                      const std::vector<nlohmann::json>& node_extras = {});

}  // namespace gf::mesh
