// The abstraction of a grouped model (thesis 3.5, 3.7): operators applied
// to the groups of a groups file, automatically or as asked, giving a new
// model and a record of every operation.
//
// Operators: embracing (embrace.h: box, aabb, obb, hull, wrap, or the
// automatic choice), visual summarization (summarize.h) and base shape
// substitution (relief.h). Every operation removes the group's members and
// adds what replaces them at the place of the group's first member; the
// holes the members sat in (openings.h) are filled in their hosts, and a
// result that would lie behind such a host's surface is moved to 5 mm in
// front of it, so the abstraction neither turns the wall see-through nor
// hides behind it.
//
// Automatic rules (no requests; 3.5.1-3.5.2, 3.6.3, 3.7.3), per final group:
// - regularity groups of thin members (width along the lattice direction
//   < 0.25 x spacing) lying on a plane (sigma3 <= 0.1 sigma2): base shape;
// - regularity groups of more than 20 (summary_above): summarization with
//   k = summary_count(n, strength, tau-bar); a scale above 3 becomes base
//   shape (on a plane) or embracing;
// - common-region groups (Group::region: the openings of one wall, of
//   several shapes; gestalt/candidates.h): base shape with the wall as its
//   plate (relief.h, plate false): each opening becomes its outline, a
//   prism raised from the openings' plane, and the holes are filled. Any
//   embracing shape of them would be a plate over the wall between them,
//   which no artist would draw. Off a plane, or where the outlines would
//   have more triangles than the members, the group is left as it is;
// - every other group: embracing, shape by choose_embrace_shape; never more
//   triangles than the members (wrap -> hull -> box; a group no shape makes
//   smaller is left as it is, with the reason).
// The automatic rules embrace no group whose members lie far apart for their
// size: the largest gap on their spanning tree (embrace.h wrap_alpha) above
// 2 x the median member's box diagonal (like buildings across a district,
// whose shape would be mostly empty space); such a group is left as it is.
// An embracing shape never buries a part that is seen (it falls back to the
// next shape, or the group is left as it is); hidden parts it buries are
// taken in (AbstractOptions::hidden).
// Groups go by rising dominance (or Group::cost where set; ties by id): the
// hidden ones first and harder (fewer exemplars); a fully hidden group is
// embraced, never deleted.
// strength 0 changes nothing.
//
// Requests name a group and an operator; a summary of a group that is not a
// regularity group, or a relief of a group off a plane, throws InputError.
// A relief asked of a common-region group has no plate, as above.
// Deterministic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abstraction/summarize.h"
#include "mesh/model.h"

namespace gf::abstraction {

struct Group {
  std::uint32_t id = 0;
  std::string name;                     // what new elements are named after; empty = "group-<id>"
  std::int64_t transferred_from = -1;   // the group this one was found like (transfer.h), or -1
  std::string type;                     // "proximity", "similarity", "regularity"
  std::vector<std::uint32_t> elements;  // sorted ids
  Lattice lattice;                      // regularity only
  double spacing = 0;                   // metres, regularity only
  double dominance = 0;                 // tau-bar in [0, 1]
  bool region = false;                  // similarity: the openings of one surface (common region, candidates.h)
  double cost = -1;  // order key of the automatic run when >= 0 (lod-chain: cost to the eye), else dominance

  std::string display_name() const { return name.empty() ? "group-" + std::to_string(id) : name; }
};

enum class Operator { embrace, box, aabb, obb, hull, wrap, summary, relief };

// "embrace", "box", "aabb", "obb", "hull", "wrap", "summary" (also
// "summarize"), "relief" (also "base"); false for anything else.
bool parse_operator(const std::string& s, Operator& op);
const char* operator_name(Operator op);

struct OperationRequest {
  std::uint32_t group = 0;  // index into the groups given (not the group's id)
  Operator op = Operator::embrace;
  int k = 0;  // summary: exemplars per line (0 = summary_count)
  SummaryDirection direction = SummaryDirection::automatic;
  double depth = 0;  // relief: d, metres (0 = half the plate's thickness)
};

struct AbstractOptions {
  double strength = 0.5;                   // 0..1
  std::vector<OperationRequest> requests;  // empty = every group, automatically
  double min_thickness = 0;                // metres: the plate of a relief is at least this thick
  // lod-chain: the automatic run stops once the model has at most this many
  // elements (0 = never), and an operation that would add triangles (with
  // its hosts' fills) is left out.
  std::size_t stop_at_elements = 0;
  bool keep_triangles = false;
  // Automatic summaries for regular groups of more than this many members
  // (3.5.1 gives 20; lod-chain summarizes smaller grids again level after
  // level, so windows stay countable while they shrink in number).
  int summary_above = 20;
  // Per input element (empty = none): elements no operation may change
  // (lod-chain's region). An operation with a frozen member, or one that
  // would fill holes in a frozen host, is left out ("none", with the reason).
  std::vector<bool> frozen;
  // Per input element (empty = none): parts no viewer sees (visibility A(p)
  // at most kHiddenVisibility in the groups file). An embracing shape that
  // would bury such parts takes them in, replacing them with its members
  // (OperationRecord::parameters "absorbed"), instead of being refused: a
  // part that nobody sees changes no view when it is covered. A part that is
  // seen still refuses the shape.
  std::vector<bool> hidden;
  // The lattice direction automatic summaries take (lod-chain --directions):
  // automatic (the one with more cells), rows or columns, or horizontal /
  // vertical: the lattice axis whose step is nearer the ground plane / the
  // up axis (z). A path always goes along itself.
  enum class Direction { automatic, rows, columns, horizontal, vertical };
  Direction summary_direction = Direction::automatic;
};

// "auto", "rows", "columns", "horizontal", "vertical"; false for anything else.
bool parse_summary_preference(const std::string& s, AbstractOptions::Direction& d);

struct OperationRecord {
  std::uint32_t group = 0;
  std::string group_name;  // Group::display_name()
  std::int64_t transferred_from = -1;
  std::string group_type;
  std::string op;             // "box", ..., "summary", "relief", or "none" (left as it is)
  nlohmann::json parameters;  // the operator's parameters and measures
  std::string reason;
  std::vector<std::uint32_t> sources;  // element ids replaced
  std::vector<std::string> results;    // names of the new elements
  std::vector<std::uint32_t> hosts;    // elements whose holes were filled
  std::size_t holes_filled = 0;
  std::size_t triangles_before = 0, triangles_after = 0;  // members and hosts / results and hosts
  std::vector<std::string> warnings;
};

struct AbstractResult {
  mesh::Model model;  // untouched elements as given; new ones get ids from the input's count up
  std::vector<OperationRecord> operations;
  // Per element of `model`: -1 untouched, -2 a host that was filled, else the
  // index into `operations` that made it.
  std::vector<std::int32_t> made_by;
  // Per element of `model`: glTF node extras of new elements ({group,
  // operation, sources, label}); null for the others.
  std::vector<nlohmann::json> extras;
};

// Visibility at or below which a part counts as hidden (AbstractOptions::hidden).
inline constexpr double kHiddenVisibility = 0.01;

AbstractResult abstract_model(const mesh::Model& model, const std::vector<Group>& groups,
                              const AbstractOptions& options);

}  // namespace gf::abstraction
