// Strokes (thesis 3.5.2-3.5.3), the headless form of the sketch interface:
// 2D polylines drawn over a camera's image say which group to abstract and
// how.
//
//   {"camera": {...io/camera.h...}, "strokes": [{"points": [[x, y], ...], "t": [s, ...]}, ...]}
//
// pixels of the camera's image (origin top left), t in seconds per point.
// - Stroke sets: a stroke joins the previous set when it starts within 1 s
//   of the previous stroke's end and within 3 % of the image diagonal of
//   one of the set's points.
// - A stroke is closed when its ends lie within 10 % of its length, a
//   zig-zag when it turns by more than 120 degrees at least three times
//   (after dropping points closer than 0.5 % of the diagonal), else a line.
//   A set is a zig-zag if any of its strokes is, closed if all are, else a
//   line.
// - Which group (Fig. 3.11): A is the strokes' 2D alpha shape (alpha = 3 %
//   of the diagonal) with the strokes themselves drawn 1 % of the diagonal
//   wide; B is each candidate's projected hull (convex; the alpha shape of
//   the projected vertices for regularity groups, alpha = 1.5 x the largest
//   projected member) less the pixels where the camera's ID buffer shows
//   something that is not a member and lies more than max(0.5 m, 1 % of
//   the model's diagonal) in front of the group's nearest vertex. LoD3
//   windows lying in their wall's plane show: in the ID buffer the smallest
//   of the parts met within 1 % of the scene's radius of the nearest wins,
//   as in the previews. P = |A n B| / |B|, R = |A n B| / |A|,
//   F1 = 2PR / (P + R); the best F1 wins (lower index on ties); R = 0 never.
//   Masks are computed at most 320 pixels on the longer side.
// - Which operator, the first rule that fits: zig-zag and line sets
//   together -> base shape; at least two element-shaped sets (closed, under
//   2 x the median projected member area) over a regularity group ->
//   summary with k = their number; at least two line sets with R >= 0.9
//   over a regularity group -> summary with k = their number; otherwise
//   (closed or zig-zag sets) -> embracing. A summary runs along the lattice
//   direction that lies closest to the line through the sets' centres.
//
// Bad input throws InputError(where, ...): no camera, a stroke of fewer
// than 2 points, points not finite or off the image, times going back,
// and strokes that meet no group.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "abstraction/abstract.h"
#include "abstraction/raster.h"
#include "io/camera.h"
#include "mesh/model.h"

namespace gf::abstraction {

struct Stroke {
  std::vector<Pixel2> points;
  std::vector<double> t;  // seconds, one per point
};

struct Sketch {
  io::Camera camera;
  std::vector<Stroke> strokes;
};

Sketch parse_sketch(const nlohmann::json& doc, const std::string& where);

enum class StrokeKind { line, closed, zigzag };
const char* stroke_kind_name(StrokeKind k);  // "line", "closed", "zigzag"

StrokeKind classify_stroke(const Stroke& stroke, double image_diagonal);

struct StrokeSet {
  std::vector<std::size_t> strokes;  // indices into Sketch::strokes
  StrokeKind kind = StrokeKind::line;
  Pixel2 centre{0, 0};  // mean of its points
  double area = 0;      // pixels^2: the 2D hull of its points
};

std::vector<StrokeSet> stroke_sets(const Sketch& sketch);

// The camera's ID buffer: per pixel (row-major, w x h) the nearest element,
// or among parts met within 1 % of the scene's radius of it the smallest
// (coplanar layers: a window in its wall's plane shows), -1 for nothing;
// and its depth along the camera's forward axis, metres.
struct IdBuffer {
  int w = 0, h = 0;
  std::vector<std::int32_t> id;
  std::vector<double> depth;
};
IdBuffer id_buffer(const mesh::Model& model, const io::Camera& cam);

struct GroupMatch {
  std::size_t group = 0;  // index into the groups given
  double precision = 0, recall = 0, f1 = 0;
};

struct SketchChoice {
  std::size_t group = 0;     // index into the groups given
  OperationRequest request;  // its operation (request.group = group)
  std::string reason;
};

struct SketchIntent {
  std::size_t group = 0;     // the winner, index into the groups given
  OperationRequest request;  // its operation (request.group = group)
  std::string reason;
  std::vector<StrokeSet> sets;
  std::vector<GroupMatch> ranking;         // every group with R > 0, best first
  std::vector<SketchChoice> alternatives;  // the runners-up (ranking[1..]) with the operation each would get
};

// The group and operation the strokes mean, among `groups` (final groups
// and candidates), and up to `alternatives` runners-up (Fig. 3.9's gallery).
SketchIntent interpret_sketch(const mesh::Model& model, const std::vector<Group>& groups, const Sketch& sketch,
                              std::size_t alternatives = 0);

}  // namespace gf::abstraction
