// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/up.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "mesh/pca.h"
#include "mesh/vec3.h"

namespace gf::mesh {

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kHorizontal = std::cos(10 * kPi / 180);   // |normal . up| from here: a horizontal face
const double kVertical = std::sin(10 * kPi / 180);     // up to here: a vertical face
constexpr double kBand = 0.01;                         // ground and top bands, share of the height
constexpr double kRise = 2.0;                          // metres an element rises to count in a band
constexpr double kSmallPlate = 4.0;                    // metres, longest side: a window, a door, a panel
constexpr double kThin = 0.2;                          // thickness / width of a plate (PCA spreads)
const double kPlateStands = std::sin(20 * kPi / 180);  // |plate normal . up| below: standing
const double kPlateLies = std::cos(20 * kPi / 180);    // above: lying
constexpr double kGroundWeight = 4.0;
constexpr double kExtentWeight = 0.02;
constexpr double kTallest = 2.0;  // cap of height / width in the extent cue

bool finite(const Vec3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

// The two readings: axis index in file coordinates.
constexpr int kAxis[2] = {1, 2};  // y, z

struct Terms {
  double floors, walls, roofs, ground, plates, extent, score;
};

double ratio(const UpCues& c) {
  if (!(c.height > 0)) return 0;
  if (!(c.width > 0)) return kTallest;
  return std::min(c.height / c.width, kTallest);
}

// The score of up.h, term by term; > 0 favours y.
Terms terms_of(const UpGuess& g) {
  Terms t{};
  t.floors = g.y.floors - g.z.floors;
  t.walls = g.z.tilted - g.y.tilted;
  t.roofs = g.y.roofs - g.z.roofs;
  t.ground = kGroundWeight * (g.y.ground - g.z.ground);
  t.plates = g.y.plates - g.z.plates;
  t.extent = kExtentWeight * (ratio(g.z) - ratio(g.y));
  t.score = t.floors + t.walls + t.roofs + t.ground + t.plates + t.extent;
  return t;
}

}  // namespace

UpGuess guess_up(const Model& raw) {
  UpGuess g;
  UpCues* cues[2] = {&g.y, &g.z};
  // Pass 1: faces (area classes per reading), used vertices, the extent.
  double area = 0;
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  std::vector<std::vector<char>> used(raw.elements.size());
  for (std::size_t k = 0; k < raw.elements.size(); ++k) {
    const Element& e = raw.elements[k];
    used[k].assign(e.positions.size(), 0);
    for (std::size_t t = 0; t + 2 < e.triangles.size(); t += 3) {
      const std::uint32_t a = e.triangles[t], b = e.triangles[t + 1], c = e.triangles[t + 2];
      if (a >= e.positions.size() || b >= e.positions.size() || c >= e.positions.size()) continue;
      const Vec3 &pa = e.positions[a], &pb = e.positions[b], &pc = e.positions[c];
      if (!finite(pa) || !finite(pb) || !finite(pc)) continue;
      const Vec3 n = cross(sub(pb, pa), sub(pc, pa));
      const double twice = norm(n);
      if (!(twice > 0) || !std::isfinite(twice)) continue;
      const double face = twice / 2;
      area += face;
      for (int r = 0; r < 2; ++r) {
        const double up = n[kAxis[r]] / twice;
        if (std::abs(up) >= kHorizontal) {
          cues[r]->floors += face;
        } else if (std::abs(up) > kVertical) {
          cues[r]->tilted += face;
          cues[r]->roofs += face * up;
        }
      }
      for (const std::uint32_t v : {a, b, c}) {
        used[k][v] = 1;
        for (int i = 0; i < 3; ++i)
          lo[i] = std::min(lo[i], e.positions[v][i]), hi[i] = std::max(hi[i], e.positions[v][i]);
      }
    }
  }
  if (!(area > 0)) return g;
  for (UpCues* c : cues) c->floors /= area, c->tilted /= area, c->roofs /= area;
  const Vec3 size{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  g.y.height = size[1], g.y.width = std::max(size[0], size[2]);
  g.z.height = size[2], g.z.width = std::max(size[0], size[1]);

  // Pass 2, per element over its used vertices: the ground and top bands,
  // and whether it is a small plate, standing or lying.
  std::size_t vertices = 0, elements = 0;
  double bottom[2] = {0, 0}, top[2] = {0, 0}, upright[2] = {0, 0}, lying[2] = {0, 0};
  std::vector<Vec3> points;
  for (std::size_t k = 0; k < raw.elements.size(); ++k) {
    const Element& e = raw.elements[k];
    points.clear();
    Vec3 elo = hi, ehi = lo;
    for (std::size_t v = 0; v < e.positions.size(); ++v) {
      if (!used[k][v]) continue;
      points.push_back(e.positions[v]);
      for (int i = 0; i < 3; ++i)
        elo[i] = std::min(elo[i], e.positions[v][i]), ehi[i] = std::max(ehi[i], e.positions[v][i]);
    }
    if (points.empty()) continue;
    vertices += points.size();
    ++elements;
    for (int r = 0; r < 2; ++r) {
      const int i = kAxis[r];
      const double band = kBand * size[i];
      const bool rises = ehi[i] - elo[i] >= std::min(kRise, 0.5 * size[i]) && size[i] > 0;
      if (!rises) continue;
      for (const Vec3& p : points) {
        if (p[i] <= lo[i] + band) bottom[r] += 1;
        if (p[i] >= hi[i] - band) top[r] += 1;
      }
    }
    const PointPca pca = point_pca(points);
    const double longest = std::max({ehi[0] - elo[0], ehi[1] - elo[1], ehi[2] - elo[2]});
    if (longest <= kSmallPlate && pca.sigma[1] > 0 && pca.sigma[2] < kThin * pca.sigma[1]) {
      for (int r = 0; r < 2; ++r) {
        const double up = std::abs(pca.axes[2][kAxis[r]]);
        if (up < kPlateStands) upright[r] += 1;
        if (up > kPlateLies) lying[r] += 1;
      }
    }
  }
  for (int r = 0; r < 2; ++r) {
    cues[r]->ground = (bottom[r] - top[r]) / static_cast<double>(vertices);
    cues[r]->plates = (upright[r] - lying[r]) / static_cast<double>(elements);
  }
  g.score = terms_of(g).score;
  g.up = g.score > 0 ? Up::y : Up::z;
  return g;
}

std::string describe_up_guess(const UpGuess& guess) {
  const Terms t = terms_of(guess);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "up %s (auto, score %+.3f: floors %+.3f, walls %+.3f, roofs %+.3f, ground %+.3f, plates %+.3f, "
                "extent %+.3f; > 0 is y)",
                guess.up == Up::y ? "y" : "z", t.score, t.floors, t.walls, t.roofs, t.ground, t.plates, t.extent);
  return buf;
}

void turn_y_up(Model& model) {
  for (Element& e : model.elements)
    for (Vec3& p : e.positions) p = {p[0], p[2] == 0.0 ? 0.0 : -p[2], p[1]};
  model.up = Up::y;
}

}  // namespace gf::mesh
