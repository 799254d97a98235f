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
//               UpChoice::automatic). A node listed as the child of several
//               nodes (a DAG, not allowed by glTF but read) is instanced
//               once per path.
//   .ply/.off   OpenMesh (adapters/openmesh_io.cpp), after the whole file is
//               checked here (mesh/ply_off_check.h): connected components
//               are the elements, named "<stem>#K". OpenMesh rebuilds
//               non-manifold faces with duplicated vertices (its documented
//               fallback); welding here joins them again. Faces with fewer
//               than 3 vertices or a repeated vertex are dropped and counted
//               in Model::dropped_degenerate. The file is read twice (the
//               check, then OpenMesh); what OpenMesh made must match the
//               check's counts.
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
// Errors: every problem is an InputError (exit 1 in the tools) naming the
// file and, in the message, the feature (OBJ line, glTF node, accessor,
// buffer or URI, PLY/OFF header line, vertex or face number); nothing is
// skipped silently but what is counted above. Refused:
//   - a path that is not a regular file (a folder, FIFO, device, socket:
//     never opened, never waited on) or is larger than max_input_bytes
//     (core/output.h, 4 GiB); an unknown extension;
//   - a NaN or infinite coordinate, or one beyond ReadOptions::max_coordinate
//     (after the glTF transforms and the up turn), naming element and vertex;
//     a glTF node whose world transform is not finite;
//   - an index out of range (or zero, or negative where the format has no
//     relative indices), a malformed number, a model without any triangle;
//   - OBJ: more distinct o/g names than max_elements, more vertices than
//     max_vertices or triangles than max_triangles;
//   - glTF: JSON nested deeper than io::max_json_depth (io/json.h; for .glb
//     the JSON chunk) or holding more than max_gltf_values values, both
//     checked before tinygltf parses it; a .glb whose header length is not
//     the file size, whose chunk lengths run past it, or whose chunks are not
//     JSON then BIN; a buffer URI other than a data: URI or a relative path
//     that stays inside the model's folder (see
//     ReadOptions::allow_external_uris), a target that is not a regular file
//     or whose size is not the buffer's byteLength, a data: URI decoding to
//     more than max_data_uri_bytes; a buffer view or accessor that runs past
//     its buffer or view (overflow-safe: a count of 2^62 is refused, not
//     wrapped), checked before anything is allocated; sparse accessors;
//     POSITION other than float VEC3; a node hierarchy with a cycle, or
//     whose expansion (counted on the DAG before anything is expanded) has
//     more than max_elements primitive instances, max_node_instances node
//     instances, max_vertices vertices or max_triangles triangles. The
//     hierarchy is walked without recursion: depth is not limited. tinygltf
//     opens no file itself (only buffer files approved here), and image URIs
//     are never opened (textures are not read);
//   - PLY: no "ply" line, a format other than ascii, binary_little_endian or
//     binary_big_endian 1.0, an unknown header line, no end_header in the
//     first 64 KiB; counts beyond the limits or more than the file's size
//     can hold (checked before anything is allocated); layouts OpenMesh
//     would misread (list properties other than the face's vertex_indices
//     and texcoord before the face element's end, vertex_indices not first,
//     list counts other than uchar, uint8, uint16 or int, integer x/y/z or
//     normals in a binary file, a binary header whose end_header does not
//     directly follow an element or property line); in ascii, a value that
//     OpenMesh parses as a number (coordinate, normal, colour, index) and
//     std::istream would not; a file that ends early or has data after its
//     last element; a face index that is negative or not below the
//     vertex count ("face 0 uses vertex 7, but the file has 3 vertices");
//   - OFF: a header other than [ST][C][N]OFF alone on the first line (4OFF,
//     nOFF and binary OFF are not read), a counts line other than three
//     integers, counts beyond the limits or the file's size, a malformed
//     coordinate, a face index as for PLY, values after a face's indices
//     (colours need COFF), a file that ends early or has data after its last
//     face.
// Faces with a repeated vertex or zero area are dropped and counted
// (Model::dropped_degenerate); elements left without faces are dropped. One
// element is a valid model here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mesh/model.h"
#include "mesh/up.h"

namespace gf::mesh {

constexpr double default_weld_tolerance = 1e-6;  // metres, as in the data's own conversion

// The axis to read a file with: y, z, or decided from the model.
enum class UpChoice { y, z, automatic };

// What a read may do and how much it may hold. The defaults are safe for a
// file from anywhere; a limit passed is an InputError that says the number.
struct ReadOptions {
  // glTF buffer URIs. Without it a URI is a data: URI or a relative path
  // (percent-decoded) that resolves, links followed, to a file inside the
  // model's folder; absolute paths, "..", links leading out and file: URIs
  // are refused. With it they are read wherever they point (file:///path
  // too). Other schemes (http:, ...) are always refused, and so is a target
  // that is not a regular file.
  bool allow_external_uris = false;
  std::uint64_t max_elements = 1'000'000;         // glTF primitive instances after expanding the nodes; OBJ o/g names
  std::string max_elements_flag;                  // the tool's flag that raises max_elements, named in its message
  std::uint64_t max_node_instances = 10'000'000;  // glTF node instances visited while expanding (repeats counted)
  std::uint64_t max_vertices = 100'000'000;       // the whole model as read, before welding (~2.4 GB of positions)
  std::uint64_t max_triangles = 100'000'000;      // the whole model, polygons fan-triangulated
  std::uint64_t max_data_uri_bytes = std::uint64_t{512} << 20;  // decoded size of one glTF data: URI (512 MiB)
  // Values (objects, arrays, numbers, strings) of a glTF document's JSON,
  // counted before it is parsed: tinygltf holds up to ~0.5 KB per object.
  std::uint64_t max_gltf_values = 5'000'000;
  // |x|, |y|, |z| in model units after transforms: Embree (adapters/) works
  // in float, where larger coordinates lose the precision of a building.
  double max_coordinate = 1e9;
};

Model read_model(const std::string& path, ElementMode mode = ElementMode::automatic, Up up = Up::z,
                 double weld_tolerance = default_weld_tolerance);
// `guess`, when given, receives guess_up's answer where it was asked
// (automatic, a file other than glTF) and is reset otherwise.
Model read_model(const std::string& path, ElementMode mode, UpChoice up, double weld_tolerance = default_weld_tolerance,
                 std::optional<UpGuess>* guess = nullptr);
// The same with explicit options; the overloads above use ReadOptions{}.
Model read_model(const std::string& path, const ReadOptions& options, ElementMode mode = ElementMode::automatic,
                 UpChoice up = UpChoice::z, double weld_tolerance = default_weld_tolerance,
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
