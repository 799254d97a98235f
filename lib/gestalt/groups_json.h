// The groups file of gestalt-group (configs/gestalt-groups.schema.json):
// writing it from a Grouping, and reading it back for tools that build on
// the groups (abstract).
//
// Writing: groups_document gives the document (metres, z up, numbers
// rounded to 6 decimals); dump_groups gives its bytes: sorted keys, one
// array item per line, a final newline; byte-stable for the same Grouping.
// Regularity groups carry step_u and step_v (the lattice basis, metres;
// step_v [0, 0, 0] for a path) and cells (per member in `order` order, its
// [row, column] in the bounding lattice, from 0); other groups have neither.
//
// Reading: parse_groups / read_groups check the document and return plain
// structs. Every problem throws InputError(where, what): text that is not
// JSON (with the byte offset), a missing or wrongly typed field, element ids
// that are not 0..n-1 in order, a group with fewer than two elements or
// unsorted/repeated ones, an element id out of range, an element in two
// final groups, an element's `group` that disagrees with the groups' lists,
// a regularity group whose `order` is not a permutation of its elements (an
// empty order is fine for the other types), cells that do not match `order`
// or lie outside rows x columns, a parameters.up other than "y" or "z".
// Unknown fields are ignored (forward compatible); `raw` keeps the whole
// document.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "gestalt/candidates.h"
#include "gestalt/grouping.h"
#include "mesh/model.h"

namespace gf::gestalt {

// What the document says beyond the Grouping: how the model was read and
// who wrote it (the `generator` object, which golden comparisons ignore).
struct GroupsDocumentInfo {
  std::string elements = "auto";  // the --elements mode as given
  std::string up = "z";           // the axis the model was read with, "y" or "z" (--up auto resolved)
  std::string tool = "gestalt-group";
  std::string version;
  std::string args;  // the command line, without the program name
  std::uint64_t seed = 1;
};

// The document for `grouping` of `model` (whose elements give ids and names).
// Throws InputError when the grouping does not belong to the model (sizes).
nlohmann::json groups_document(const mesh::Model& model, const Grouping& grouping, const GroupsDocumentInfo& info);

// The document's bytes, in the file's fixed layout.
std::string dump_groups(const nlohmann::json& doc);

struct GroupsElement {
  std::uint32_t id = 0;
  std::string name;
  std::int32_t group = -1;     // index into GroupsFile::groups, -1 = in no group
  Vec3 centroid{0, 0, 0};      // area-weighted surface centroid, metres
  std::array<Vec3, 2> bbox{};  // min, max
  std::array<Vec3, 3> axes{};  // PCA axes by decreasing spread
  double visibility = 0;       // A(p) with p's final group
};

struct GroupsEntry {  // a final group or a candidate
  std::uint32_t id = 0;
  std::uint32_t candidate = 0;  // its candidate (a candidate's own index)
  GroupType type = GroupType::proximity;
  std::vector<std::uint32_t> elements;  // sorted ids
  std::vector<std::uint32_t> order;     // regularity: row-major lattice order; else empty
  double spacing = 0;                   // metres
  int rows = 0, columns = 0;
  double dominance = 0, cost = 0;
  bool region = false;  // similarity: a common-region group (candidates.h); "region": true
  // Regularity (absent in files written before they existed: has_lattice false).
  bool has_lattice = false;
  Vec3 step_u{0, 0, 0}, step_v{0, 0, 0};  // metres
  std::vector<std::array<int, 2>> cells;  // [row, column] per member of `order`
};

struct GroupsParameters {
  std::string elements;  // as given to gestalt-group
  std::string up;        // "y" or "z": the axis the model was read with
  int k = 0;
  double t_p = 0, t_s = 0, t_l = 0, t_angle = 0;  // t_p in metres, t_angle in radians
  bool visibility = true;
  int views = 0, rays = 0;
  bool has_camera = false;
  Vec3 camera{0, 0, 0};  // unit view direction when has_camera
};

struct GroupsFile {
  std::vector<GroupsElement> elements;
  std::vector<GroupsEntry> groups;  // final groups
  std::vector<GroupsEntry> candidates;
  GroupsParameters parameters;
  nlohmann::json raw;  // the whole document
};

// `where` names the text in errors (a path).
GroupsFile parse_groups(std::string_view text, const std::string& where);
GroupsFile read_groups(const std::string& path);  // InputError also when unreadable

// Checks that the file was made from `model`: the same element count, and
// per element the same name and an area-weighted surface centroid within
// 1e-4 m of the file's (mesh::describe's centroid, computed here without
// the descriptor's sampling). Throws InputError(where, ...) naming the first
// element that differs.
void check_groups_match_model(const GroupsFile& file, const mesh::Model& model, const std::string& where);

}  // namespace gf::gestalt
