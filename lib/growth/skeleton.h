// A grown plant as a branching skeleton: what the growth model produces and
// the mesher, the glTF writer and the skeleton JSON consume.
//
// Frame: local metres of the lots (x east, y north, the same planar frame as
// ppm-place's lots), z up from the ground at 0. Node 0 is the base of the
// trunk at the plant's position. Every other node has a parent of lower
// index, so a single pass in index order visits parents before children.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace gf::growth {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(Vec3 a) {
  const double l = length(a);
  return l > 0.0 ? a * (1.0 / l) : Vec3{0.0, 0.0, 1.0};
}

struct Skeleton {
  std::string plant_id;  // the plant's id from ppm-place ("lot/7")
  std::string species;   // species id
  Vec3 base;             // position of node 0
  // Per node (same length): position, parent index (-1 for node 0), branch
  // radius at the node (pipe model), and whether a leaf cluster sits there
  // (the node ends a live shoot).
  std::vector<Vec3> position;
  std::vector<std::int32_t> parent;
  std::vector<double> radius;
  std::vector<std::uint8_t> leaf;
  // Growth cycles run and internodes made (including shed ones), for statistics.
  int cycles = 0;
  std::size_t internodes_created = 0;

  std::size_t size() const { return position.size(); }
};

}  // namespace gf::growth
