// Elements of a building-like model: the unit that gestalt-group reasons on.
//
// Every reader (mesh/read.h) returns coordinates in metres, z up, right-handed:
// a y-up source (IFC/AC3D OBJ, every glTF) is turned with (x, y, z) -> (x, -z, y),
// the inverse of io::gltf::z_up_to_y_up. Units are taken as they are (the
// project's models are in metres); nothing is scaled.
//
// An element owns its vertices (indexed triangle list, no shared vertices
// between elements). `id` is its position in file order (0, 1, ...) and stays
// fixed for a given file and ElementMode; `name` comes from the file (OBJ
// o/g name, glTF node name) or is made up as documented in read.h; `label`
// is optional semantic information carried along (grouping does not use it).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gf::mesh {

using Vec3 = std::array<double, 3>;

enum class Up { y, z };  // the up axis of the source file

// How a file is cut into elements (read.h): automatic = the file's own parts
// (OBJ groups, glTF node primitives; connected components for PLY/OFF).
enum class ElementMode { automatic, nodes, groups, components };

struct Element {
  std::uint32_t id = 0;
  std::string name;
  std::vector<Vec3> positions;           // metres, z up
  std::vector<std::uint32_t> triangles;  // 3 indices into positions per triangle
  std::string material;                  // material name from the file, or empty
  // What the element is (e.g. "Window", "IfcColumn"), or empty: a glTF
  // node's extras.label, or a labels CSV (mesh/labels.h). Kept by the GLB
  // writer, not by OBJ (which has no place for it).
  std::string label;

  std::size_t triangle_count() const { return triangles.size() / 3; }
};

struct Model {
  std::vector<Element> elements;
  std::string source;                  // the path it was read from
  Up up = Up::z;                       // up axis of the source (coordinates are z up)
  std::size_t dropped_degenerate = 0;  // faces dropped: repeated vertex or zero area
  std::size_t skipped_primitives = 0;  // glTF primitives that are not triangles
};

}  // namespace gf::mesh
