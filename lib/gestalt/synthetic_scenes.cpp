#include "gestalt/synthetic_scenes.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/rng.h"

namespace gf::gestalt {

namespace {

using mesh::Vec3;

// Outward quads of a box, corner k at lo + size * (k&1, k>>1&1, k>>2&1).
constexpr int kBoxQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

void add_triangle(mesh::Element& e, std::uint32_t base, int a, int b, int c) {
  e.triangles.insert(e.triangles.end(), {base + a, base + b, base + c});
}

void add_box(mesh::Element& e, const Vec3& lo, const Vec3& size) {
  const auto base = static_cast<std::uint32_t>(e.positions.size());
  for (int k = 0; k < 8; ++k)
    e.positions.push_back({lo[0] + size[0] * (k & 1), lo[1] + size[1] * (k >> 1 & 1), lo[2] + size[2] * (k >> 2 & 1)});
  for (const auto& q : kBoxQuads) add_triangle(e, base, q[0], q[1], q[2]), add_triangle(e, base, q[0], q[2], q[3]);
}

// A gable roof over the rectangle lo .. lo + size (x, y) at height lo[2],
// ridge along x at the middle of y, size[2] high.
void add_gable_roof(mesh::Element& e, const Vec3& lo, const Vec3& size) {
  const auto base = static_cast<std::uint32_t>(e.positions.size());
  const double x0 = lo[0], x1 = lo[0] + size[0], y0 = lo[1], y1 = lo[1] + size[1];
  const double ym = lo[1] + 0.5 * size[1], z0 = lo[2], zt = lo[2] + size[2];
  e.positions.insert(e.positions.end(),
                     {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0}, {x0, ym, zt}, {x1, ym, zt}});
  add_triangle(e, base, 0, 3, 2), add_triangle(e, base, 0, 2, 1);  // bottom
  add_triangle(e, base, 0, 1, 5), add_triangle(e, base, 0, 5, 4);  // slope facing -y
  add_triangle(e, base, 2, 3, 4), add_triangle(e, base, 2, 4, 5);  // slope facing +y
  add_triangle(e, base, 0, 4, 3);                                  // gable at x0
  add_triangle(e, base, 1, 2, 5);                                  // gable at x1
}

// The noise of one repeated element, from the noise stream.
struct Noise {
  Rng& rng;
  double jitter;
  double offset(double spacing) { return jitter > 0 ? rng.uniform(-jitter, jitter) * spacing : 0.0; }
  double scale() { return jitter > 0 ? 1.0 + rng.uniform(-0.5, 0.5) * jitter : 1.0; }
};

struct Draft {
  std::vector<mesh::Element> elements;
  std::vector<int> group;  // the truth group of each element, -1 for none
  void add(mesh::Element e, int g) { elements.push_back(std::move(e)), group.push_back(g); }
  void add(mesh::Element e, bool member) { add(std::move(e), member ? 0 : -1); }
};

Draft facade(Rng& shape, Noise& noise) {
  const int rows = 3 + static_cast<int>(shape.below(3)), cols = 4 + static_cast<int>(shape.below(4));
  const double w = shape.uniform(0.8, 1.4), h = shape.uniform(1.0, 1.6);
  const double sx = w + shape.uniform(0.8, 1.4), sz = h + shape.uniform(0.8, 1.4), margin = 1.0;
  // A ground floor of wide shop windows (a second truth group) and a door
  // (no group) below the grid of windows: like parts must not merge.
  // At least three: a pair is the weakest of groups, and the cut (eq. 3.8)
  // rarely pays a label for two elements.
  const int shops = std::max(3, cols / 2);
  const double shop_s = ((cols - 1) * sx + w) / (shops + 0.5);  // pitch; the door takes the last half pitch
  const double shop_w = std::min(2.2 * w, 0.75 * shop_s), shop_h = 1.3 * h;
  const double ground = shop_h + 1.2;  // storey height of the ground floor
  Draft d;
  mesh::Element wall;
  add_box(wall, {0, 0, 0}, {2 * margin + (cols - 1) * sx + w, 0.3, 2 * margin + ground + (rows - 1) * sz + h});
  d.add(std::move(wall), false);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      mesh::Element win;
      const double ww = w * noise.scale(), wh = h * noise.scale(), depth = 0.1 * noise.scale();
      add_box(win, {margin + c * sx + noise.offset(sx), -depth, margin + ground + r * sz + noise.offset(sz)},
              {ww, depth, wh});
      d.add(std::move(win), 0);
    }
  for (int k = 0; k < shops; ++k) {
    mesh::Element shop;
    const double ww = shop_w * noise.scale(), wh = shop_h * noise.scale(), depth = 0.1 * noise.scale();
    add_box(shop, {margin + k * shop_s + noise.offset(shop_s), -depth, margin * 0.5 + noise.offset(0.2)}, {ww, depth, wh});
    d.add(std::move(shop), 1);
  }
  mesh::Element door;
  add_box(door, {margin + (shops - 1) * shop_s + shop_w + 0.25 * shop_s, -0.12, 0.0}, {0.9, 0.12, 2.1});
  d.add(std::move(door), -1);
  return d;
}

Draft colonnade(Rng& shape, Noise& noise) {
  const int n = 6 + static_cast<int>(shape.below(5));
  const double a = shape.uniform(0.5, 0.9), height = shape.uniform(3.5, 5.5), s = shape.uniform(2.0, 3.0);
  const double slab = 0.4, overhang = 1.0, beam = 0.6;
  Draft d;
  mesh::Element floor;
  add_box(floor, {0, 0, 0}, {(n - 1) * s + a + 2 * overhang, a + 2 * overhang, slab});
  d.add(std::move(floor), false);
  for (int i = 0; i < n; ++i) {
    // The height is fixed by the slab and the architrave: only the section varies.
    mesh::Element column;
    const double ax = a * noise.scale(), ay = a * noise.scale();
    add_box(column, {overhang + i * s + noise.offset(s), overhang + noise.offset(s), slab}, {ax, ay, height});
    d.add(std::move(column), true);
  }
  mesh::Element architrave;
  add_box(architrave, {overhang - 0.2, overhang - 0.2, slab + height}, {(n - 1) * s + a + 0.4, a + 0.4, beam});
  d.add(std::move(architrave), false);
  return d;
}

Draft stairs(Rng& shape, Noise& noise) {
  const int n = 6 + static_cast<int>(shape.below(7));
  const double run = shape.uniform(0.26, 0.34), rise = shape.uniform(0.15, 0.19), width = shape.uniform(1.2, 2.5);
  Draft d;
  for (int i = 0; i < n; ++i) {
    mesh::Element step;
    add_box(step, {0, i * run + noise.offset(run), i * rise + noise.offset(rise)},
            {width * noise.scale(), run * noise.scale(), rise * noise.scale()});
    d.add(std::move(step), true);
  }
  return d;
}

Draft house_row(Rng& shape, Noise& noise) {
  const int m = 4 + static_cast<int>(shape.below(4));
  const double w = shape.uniform(5.0, 8.0), depth = shape.uniform(6.0, 10.0), body = shape.uniform(3.0, 6.0);
  const double roof = shape.uniform(1.5, 3.0), s = w + shape.uniform(2.0, 4.0);
  Draft d;
  for (int i = 0; i < m; ++i) {
    mesh::Element house;
    const double x = i * s + noise.offset(s), y = noise.offset(s);
    const double hw = w * noise.scale(), hd = depth * noise.scale(), hb = body * noise.scale(),
                 hr = roof * noise.scale();
    add_box(house, {x, y, 0}, {hw, hd, hb});
    add_gable_roof(house, {x, y, hb}, {hw, hd, hr});
    d.add(std::move(house), true);
  }
  return d;
}

}  // namespace

const char* scene_kind_name(SceneKind kind) {
  switch (kind) {
    case SceneKind::facade:
      return "facade";
    case SceneKind::colonnade:
      return "colonnade";
    case SceneKind::stairs:
      return "stairs";
    case SceneKind::house_row:
      return "house_row";
  }
  return "?";
}

SyntheticScene synthetic_scene(SceneKind kind, std::uint64_t seed, const SceneOptions& options) {
  if (!(options.jitter >= 0 && options.jitter <= 0.4))
    throw UsageError("", "scene jitter " + std::to_string(options.jitter) + " is outside [0, 0.4]");
  if (!(options.missing >= 0 && options.missing <= 0.9))
    throw UsageError("", "scene missing fraction " + std::to_string(options.missing) + " is outside [0, 0.9]");
  // Layout and noise come from separate streams: a noisy scene is its clean twin, disturbed.
  Rng shape(derive_seed(seed, scene_kind_name(kind)));
  Rng noise_rng(derive_seed(seed, "noise"));
  Noise noise{noise_rng, options.jitter};
  Draft d;
  switch (kind) {
    case SceneKind::facade:
      d = facade(shape, noise);
      break;
    case SceneKind::colonnade:
      d = colonnade(shape, noise);
      break;
    case SceneKind::stairs:
      d = stairs(shape, noise);
      break;
    case SceneKind::house_row:
      d = house_row(shape, noise);
      break;
  }

  const int groups = d.group.empty() ? 0 : *std::max_element(d.group.begin(), d.group.end()) + 1;
  std::vector<bool> removed(d.elements.size(), false);
  for (int g = 0; g < groups; ++g) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < d.elements.size(); ++i)
      if (d.group[i] == g) members.push_back(i);
    const auto drop = std::min<std::size_t>(static_cast<std::size_t>(std::lround(options.missing * members.size())),
                                            members.size() > 3 ? members.size() - 3 : 0);
    for (std::size_t k = 0; k < drop; ++k) {  // partial Fisher-Yates over the members
      const std::size_t j = k + static_cast<std::size_t>(noise_rng.below(members.size() - k));
      std::swap(members[k], members[j]);
      removed[members[k]] = true;
    }
  }

  SyntheticScene scene;
  scene.kind = kind;
  scene.model.source = std::string("synthetic:") + scene_kind_name(kind) + ":" + std::to_string(seed);
  scene.truth.resize(static_cast<std::size_t>(groups));
  for (std::size_t i = 0; i < d.elements.size(); ++i) {
    if (removed[i]) continue;
    mesh::Element e = std::move(d.elements[i]);
    e.id = static_cast<std::uint32_t>(scene.model.elements.size());
    e.name = "e" + std::to_string(e.id);
    if (d.group[i] >= 0) scene.truth[static_cast<std::size_t>(d.group[i])].push_back(e.id);
    scene.model.elements.push_back(std::move(e));
  }
  return scene;
}

double element_volume(const mesh::Element& element) {
  double six_v = 0.0;
  const auto& p = element.positions;
  for (std::size_t t = 0; t + 2 < element.triangles.size(); t += 3) {
    const Vec3 &a = p[element.triangles[t]], &b = p[element.triangles[t + 1]], &c = p[element.triangles[t + 2]];
    six_v +=
        a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return std::fabs(six_v) / 6.0;
}

// Eq. 3.10 (thesis 3.6.1): P and R weigh the shared segments by volume;
// each user-defined (truth) group takes its best-matching automatic group,
// and the accuracy is the mean of those F1 values over the truth groups.
BestMatch best_match_f1(const std::vector<std::vector<std::uint32_t>>& truth,
                        const std::vector<std::vector<std::uint32_t>>& found, const std::vector<double>& volumes) {
  const std::size_t n = volumes.size();
  auto volume_of = [&](const std::vector<std::uint32_t>& g) {
    double v = 0.0;
    for (std::uint32_t e : g) {
      if (e >= n) throw InputError("", "group element " + std::to_string(e) + " is not among " + std::to_string(n));
      v += volumes[e];
    }
    return v;
  };
  std::vector<double> found_volume;
  for (const auto& g : found) found_volume.push_back(volume_of(g));
  BestMatch result;
  for (const auto& a : truth) {
    const double va = volume_of(a);
    std::vector<bool> in_a(n, false);
    for (std::uint32_t e : a) in_a[e] = true;
    double best = 0.0;
    int best_index = -1;
    for (std::size_t b = 0; b < found.size(); ++b) {
      double shared = 0.0;
      for (std::uint32_t e : found[b])
        if (in_a[e]) shared += volumes[e];
      if (shared <= 0.0) continue;
      const double p = shared / found_volume[b], r = shared / va, f1 = 2 * p * r / (p + r);
      if (f1 > best) best = f1, best_index = static_cast<int>(b);
    }
    result.f1.push_back(best);
    result.best.push_back(best_index);
  }
  double sum = 0.0;
  for (double f : result.f1) sum += f;
  result.mean_f1 = truth.empty() ? 1.0 : sum / static_cast<double>(truth.size());
  return result;
}

}  // namespace gf::gestalt
