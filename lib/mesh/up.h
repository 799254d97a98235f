// Which axis of a model file points up, y or z, decided from the geometry of
// a building or city model (the tools' `--up auto`).
//
// guess_up takes the model in the file's own coordinates (read with Up::z,
// no turn) and weighs two readings: z up, or y up (the reader's turn
// (x, y, z) -> (x, -z, y), whose up is the file's +y). Per reading it
// measures, over the faces and the vertices that faces use:
//   floors  area share of the faces that are horizontal (normal within 10
//           degrees of up): floors, slabs, flat roofs, the ground.
//   tilted  area share of the faces neither horizontal nor vertical (normal
//           more than 10 degrees off both): walls stand vertical at any
//           azimuth, so under the wrong reading walls that face no axis tilt.
//   roofs   sum of area x (normal . up) over the tilted faces, as a share of
//           the whole area: pitched roofs face up, and their slopes cancel
//           under the wrong reading. It trusts the winding to be outward
//           (CityGML, IFC and glTF say so); a file wound inside out turns
//           this cue around.
//   ground  share of the vertices in the lowest 1 % of the height minus the
//           share in the highest 1 %, counting only elements that rise at
//           least 2 m (or half the height) along the axis: walls, columns and
//           piers stand on the ground outline, a top has fewer vertices
//           (ridges, spires), and front and back facades balance under the
//           wrong reading.
//   plates  share of the elements that are small plates (no side over 4 m,
//           thickness under 0.2 of width: windows, doors, wall panels)
//           standing (plate normal within 20 degrees of horizontal) minus
//           the share lying (within 20 degrees of up).
// score = (floors_y - floors_z) + (tilted_z - tilted_y) + (roofs_y - roofs_z)
//       + 4 (ground_y - ground_z) + (plates_y - plates_z) + extent;
// y is up when score > 0, else z (also on a tie, e.g. no faces: the
// project's convention). The vertex shares of a 1 % band are small beside
// area shares, hence the 4. `extent` only breaks what the cues leave even:
// 0.02 (r_z - r_y), r = height / longer side of the footprint under the
// reading, capped at 2. Buildings are rarely taller than wide, but towers
// are, so it stays below what any cue that speaks says (for a bare box,
// `floors` already prefers the flatter reading).
//
// What it decides on the project's data (../shared/data/meshes): IFC
// (duplex, steel frame) and AC3D (bridges, parliament) y, CityGML and
// CityJSON z, all right; the closest call is the Thousand Islands north
// span (+0.05: its piers' ground outweighs its girders' sides).
//
// Limits: a bare box (walls and a flat roof, nothing else) has only its
// proportions to go by (`floors` favours the reading under which it is
// flatter), so a box tower comes out lying; a model that is mostly facades
// facing one axis (low-poly landmarks, bridge girders) pulls `floors` the
// wrong way and needs its ground, roofs or windows to win it back; terrain
// and road polygons count as lying plates; units are taken as metres (the
// 2 m and 4 m); x up is never considered. Linear in triangles and vertices,
// no sampling: the same model gives the same answer. Non-finite
// coordinates, out-of-range indices and zero-area faces are skipped.
#pragma once

#include <string>

#include "mesh/model.h"

namespace gf::mesh {

struct UpCues {  // of one reading, as described above
  double floors = 0, tilted = 0, roofs = 0, ground = 0, plates = 0;
  double height = 0, width = 0;  // extent along up; longer side of the footprint (metres)
};

struct UpGuess {
  Up up = Up::z;
  double score = 0;  // > 0: y
  UpCues y, z;       // under each reading
};

UpGuess guess_up(const Model& raw);

// One line for -v, the terms of the score; for the IFC duplex "up y (auto,
// score +0.514: floors +0.357, walls +0.002, roofs +0.000, ground +0.000,
// plates +0.121, extent +0.034; > 0 is y)".
std::string describe_up_guess(const UpGuess& guess);

// The reader's turn of a y-up file into z up, (x, y, z) -> (x, -z, y), on
// every position; sets model.up to Up::y. The same numbers as reading the
// file with Up::y.
void turn_y_up(Model& model);

}  // namespace gf::mesh
