// Reading a model file into elements (mesh/model.h).
//
// read_model dispatches on the extension (case-insensitive):
//   .obj        own parser: v; f with v, v/vt, v//vn, v/vt/vn; negative
//               (relative) indices; polygons fan-triangulated; one element
//               per o/g name (the whole rest of the line; a name seen again
//               continues its element); faces before any o/g go to "default";
//               the first usemtl inside an element is its material; vt, vn,
//               mtllib, s, l, p, comments (incl. offset headers) are ignored.
//               Vertices must precede the faces that use them.
//   .gltf/.glb  tinygltf (adapters/tinygltf_reader.cpp): default scene (or
//               every root node), matrix or TRS transforms multiplied down
//               the hierarchy, one element per primitive of a node's mesh,
//               named by the node (fallback: mesh name, then "node-N"), with
//               ".pK" appended when a mesh has several primitives; a node's
//               extras.label (a string) becomes the label of its elements. TRIANGLES,
//               TRIANGLE_STRIP and TRIANGLE_FAN are read; points and lines
//               are skipped and counted (Model::skipped_primitives). glTF is
//               always y up by its specification: `up` is ignored (also
//               UpChoice::automatic).
//   .ply/.off   OpenMesh (adapters/openmesh_io.cpp): connected components
//               are the elements, named "<stem>#K". OpenMesh rebuilds
//               non-manifold faces with duplicated vertices (its documented
//               fallback); welding here joins them again.
// ElementMode: automatic/nodes/groups keep the file's own parts (for PLY/OFF
// automatic = components, nodes/groups = one element). components splits
// every part into connected components after welding vertices closer than
// `weld_tolerance` metres; parts that split are named "<name>#K", K from 0,
// and keep the part's label.
// Element ids are 0..n-1 in file order after the split.
//
// Up: an OBJ/PLY/OFF file is read in its own coordinates when z up, turned
// (x, y, z) -> (x, -z, y) when y up; UpChoice::automatic takes the axis
// from mesh::guess_up (mesh/up.h) on the file's elements after degenerate
// faces are dropped and before components are split, so that the model is
// the same as read with that axis given. Model::up says which was used.
//
// Errors: InputError naming the file (and line for OBJ) for an unreadable or
// unknown file, a NaN/infinite coordinate, an index out of range or zero, a
// malformed number, and a model without any triangle. Faces with a repeated
// vertex or zero area are dropped and counted (Model::dropped_degenerate);
// elements left without faces are dropped. One element is a valid model here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mesh/model.h"
#include "mesh/up.h"

namespace gf::mesh {

constexpr double default_weld_tolerance = 1e-6;  // metres, as in the data's own conversion

// The axis to read a file with: y, z, or decided from the model.
enum class UpChoice { y, z, automatic };

Model read_model(const std::string& path, ElementMode mode = ElementMode::automatic, Up up = Up::z,
                 double weld_tolerance = default_weld_tolerance);
// `guess`, when given, receives guess_up's answer where it was asked
// (automatic, a file other than glTF) and is reset otherwise.
Model read_model(const std::string& path, ElementMode mode, UpChoice up, double weld_tolerance = default_weld_tolerance,
                 std::optional<UpGuess>* guess = nullptr);

// Merges vertices closer than `tolerance` (metres, >= 0) and removes unused
// ones; triangles that become degenerate are dropped.
Element weld(const Element& e, double tolerance = default_weld_tolerance);

// Connected components (sharing a welded vertex) in order of their first
// triangle. One component returns the welded element with its name kept.
std::vector<Element> split_components(const Element& e, double tolerance = default_weld_tolerance);

// "nodes", "groups", "components", "automatic" / "y", "z" / "auto", "y",
// "z"; throw UsageError naming --elements or --up.
ElementMode parse_element_mode(const std::string& s);
Up parse_up(const std::string& s);
UpChoice parse_up_choice(const std::string& s);
const char* up_name(Up up);  // "y" or "z"

}  // namespace gf::mesh
