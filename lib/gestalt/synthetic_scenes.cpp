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

// A box of half sizes `half` around `centre`, turned by `yaw` radians about z.
void add_turned_box(mesh::Element& e, const Vec3& centre, const Vec3& half, double yaw) {
  const auto base = static_cast<std::uint32_t>(e.positions.size());
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (int k = 0; k < 8; ++k) {
    const double x = (k & 1 ? 1 : -1) * half[0], y = (k >> 1 & 1 ? 1 : -1) * half[1],
                 z = (k >> 2 & 1 ? 1 : -1) * half[2];
    e.positions.push_back({centre[0] + c * x - s * y, centre[1] + s * x + c * y, centre[2] + z});
  }
  for (const auto& q : kBoxQuads) add_triangle(e, base, q[0], q[1], q[2]), add_triangle(e, base, q[0], q[2], q[3]);
}

// An upright prism of `sides` sides (a column shaft), radius r, from z0 to z1.
void add_prism(mesh::Element& e, double x, double y, double r, double z0, double z1, int sides) {
  const auto base = static_cast<std::uint32_t>(e.positions.size());
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * M_PI * k / sides;
    e.positions.push_back({x + r * std::cos(a), y + r * std::sin(a), z0});
    e.positions.push_back({x + r * std::cos(a), y + r * std::sin(a), z1});
  }
  const auto n = static_cast<std::uint32_t>(sides);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t a = 2 * k, b = 2 * ((k + 1) % n);
    e.triangles.insert(e.triangles.end(), {base + a, base + b, base + b + 1, base + a, base + b + 1, base + a + 1});
  }
  for (std::uint32_t k = 1; k + 1 < n; ++k) {
    e.triangles.insert(e.triangles.end(), {base, base + 2 * (k + 1), base + 2 * k});              // bottom, down
    e.triangles.insert(e.triangles.end(), {base + 1, base + 2 * k + 1, base + 2 * (k + 1) + 1});  // top, up
  }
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
    add_box(shop, {margin + k * shop_s + noise.offset(shop_s), -depth, margin * 0.5 + noise.offset(0.2)},
            {ww, depth, wh});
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

// A wall box along x at y in [0, 0.3] (the front face at y = 0).
mesh::Element wall_box(double length, double height) {
  mesh::Element wall;
  add_box(wall, {0, 0, 0}, {length, 0.3, height});
  return wall;
}

// A window (a thin box standing on a wall face): on the front (y < 0) or on
// the back face of a body `depth` deep.
mesh::Element window(Noise& noise, double x, double z, double w, double h, double spacing_x, double spacing_z,
                     bool back = false, double depth = 0.3) {
  mesh::Element win;
  const double ww = w * noise.scale(), wh = h * noise.scale(), t = 0.1 * noise.scale();
  add_box(win, {x + noise.offset(spacing_x), back ? depth : -t, z + noise.offset(spacing_z)}, {ww, t, wh});
  return win;
}

// A box building with a row (or two) of windows on its front and the same
// on its back: no view shows both, so they are two groups.
Draft front_back(Rng& shape, Noise& noise) {
  const int rows = 1 + static_cast<int>(shape.below(2)), cols = 5 + static_cast<int>(shape.below(4));
  const double w = shape.uniform(0.9, 1.3), h = shape.uniform(1.1, 1.5), sx = w + shape.uniform(0.9, 1.5);
  const double storey = h + shape.uniform(1.2, 1.8), depth = shape.uniform(8.0, 12.0), margin = 1.2;
  Draft d;
  mesh::Element body;
  add_box(body, {0, 0, 0}, {2 * margin + (cols - 1) * sx + w, depth, rows * storey + 1.0});
  d.add(std::move(body), -1);
  for (int side = 0; side < 2; ++side)
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        d.add(window(noise, margin + c * sx, 0.9 + r * storey, w, h, sx, storey, side == 1, depth), side);
  return d;
}

// A row of shop windows with a door in the middle cell, windows above: the
// door interrupts the row, it does not split it.
Draft shop_door(Rng& shape, Noise& noise) {
  const int shops = 2 * (2 + static_cast<int>(shape.below(3))) + 1;  // odd: 5, 7, 9 cells, the middle one the door
  const double shop_w = shape.uniform(1.6, 2.4), shop_h = shape.uniform(1.8, 2.4),
               pitch = shop_w + shape.uniform(0.6, 1.0);
  const int rows = 2 + static_cast<int>(shape.below(2)), cols = shops;
  const double w = shape.uniform(0.8, 1.1), h = shape.uniform(1.1, 1.4), storey = h + shape.uniform(1.2, 1.6);
  const double margin = 1.0, ground = shop_h + 1.6;
  Draft d;
  d.add(wall_box(2 * margin + (shops - 1) * pitch + shop_w, ground + rows * storey + 1.0), -1);
  for (int k = 0; k < shops; ++k) {
    if (k == shops / 2) {
      mesh::Element door;
      add_box(door, {margin + k * pitch + 0.5 * (shop_w - 1.0), -0.12, 0.0}, {1.0, 0.12, shop_h + 0.5});
      d.add(std::move(door), -1);
    } else {
      d.add(window(noise, margin + k * pitch, 0.5, shop_w, shop_h, pitch, 0.5), 0);
    }
  }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      d.add(window(noise, margin + c * pitch + 0.5 * (shop_w - w), ground + r * storey, w, h, pitch, storey), 1);
  return d;
}

// Two stacks of 2-4 balconies of different widths on a wall: small groups
// with strong evidence (exact repetition, one spacing).
Draft balconies(Rng& shape, Noise& noise) {
  const int na = 2 + static_cast<int>(shape.below(3)), nb = 2 + static_cast<int>(shape.below(3));
  const double storey = shape.uniform(2.8, 3.3), wa = shape.uniform(1.6, 2.2), wb = wa * shape.uniform(1.7, 2.1);
  const double length = 4.0 + wa + wb + shape.uniform(2.0, 4.0);
  Draft d;
  d.add(wall_box(length, (std::max(na, nb) + 1) * storey), -1);
  auto stack = [&](int n, double x, double w, int group) {
    for (int k = 0; k < n; ++k) {
      mesh::Element b;
      const double ww = w * noise.scale(), deep = 1.1 * noise.scale();
      const double bx = x + noise.offset(storey), bz = (k + 1) * storey + noise.offset(storey);
      add_box(b, {bx, -deep, bz}, {ww, deep, 0.25});        // the slab
      add_box(b, {bx, -deep, bz + 0.25}, {ww, 0.08, 1.0});  // the parapet
      d.add(std::move(b), group);
    }
  };
  stack(na, 1.5, wa, 0);
  stack(nb, length - 1.5 - wb, wb, 1);
  return d;
}

// Two or three window grids side by side on one wall, each of its own
// window size: like neighbours that must not merge.
Draft twin_grids(Rng& shape, Noise& noise) {
  const int grids = 2 + static_cast<int>(shape.below(2));
  const int rows = 3 + static_cast<int>(shape.below(2));
  const double storey = shape.uniform(2.8, 3.4);
  double x = 1.0;
  Draft d;
  d.add(mesh::Element{}, -1);  // the wall, sized below
  double w = shape.uniform(0.7, 0.9);
  for (int g = 0; g < grids; ++g) {
    const int cols = 3 + static_cast<int>(shape.below(3));
    const double h = g % 2 == 0 ? 1.3 : 1.9, sx = w + shape.uniform(0.8, 1.1);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) d.add(window(noise, x + c * sx, 0.8 + r * storey, w, h, sx, storey), g);
    x += (cols - 1) * sx + w + 2.5;
    w *= 1.6;
  }
  d.elements[0] = wall_box(x - 1.5, rows * storey + 1.0);
  return d;
}

// One facade whose ground-floor windows are a little taller than the
// others: one group, not one per size or per column.
Draft two_sizes(Rng& shape, Noise& noise) {
  const int rows = 3 + static_cast<int>(shape.below(3)), cols = 4 + static_cast<int>(shape.below(4));
  const double w = shape.uniform(0.9, 1.3), h = shape.uniform(1.2, 1.5), sx = w + shape.uniform(0.9, 1.4);
  const double storey = h + shape.uniform(1.3, 1.7), taller = shape.uniform(1.05, 1.1), margin = 1.0;
  Draft d;
  d.add(wall_box(2 * margin + (cols - 1) * sx + w, rows * storey + 1.5), -1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      d.add(window(noise, margin + c * sx, 0.8 + r * storey, w, r == 0 ? h * taller : h, sx, storey), 0);
  return d;
}

// One facade whose windows are of three shapes but about one size: on the
// ground floor wide lights with a low transom above each, above them
// near-square windows, and one column of narrow tall ones at the end (a
// stair well). A person sees the facade's windows; no two kinds are alike
// enough for similarity alone.
Draft mixed_kinds(Rng& shape, Noise& noise) {
  const int cols = 4 + static_cast<int>(shape.below(3)), upper = 1 + static_cast<int>(shape.below(3));
  const double wide = shape.uniform(1.3, 1.5), low = 0.55 * wide, transom = 0.33 * wide;
  const double square = 0.8 * wide, narrow = 0.55 * wide, tall = 1.15 * wide;
  const double sx = wide + shape.uniform(0.9, 1.3), storey = shape.uniform(2.9, 3.3), margin = 1.0;
  const double length = 2 * margin + cols * sx + narrow;
  Draft d;
  d.add(wall_box(length, (upper + 1) * storey + 1.0), -1);
  for (int c = 0; c < cols; ++c) {
    const double x = margin + c * sx;
    d.add(window(noise, x, 0.9, wide, low, sx, storey), 0);
    d.add(window(noise, x, 0.9 + low + 0.15, wide, transom, sx, storey), 0);
    for (int r = 1; r <= upper; ++r)
      d.add(window(noise, x + 0.5 * (wide - square), 0.9 + r * storey, square, square, sx, storey), 0);
  }
  for (int r = 0; r <= upper; ++r)
    d.add(window(noise, margin + cols * sx, 0.6 + r * storey, narrow, tall, sx, storey), 0);
  return d;
}

// A spiral stair: steps turned about a central post, one rise each.
Draft spiral(Rng& shape, Noise& noise) {
  const int n = 10 + static_cast<int>(shape.below(7));
  const double turn = shape.uniform(0.35, 0.5), rise = shape.uniform(0.17, 0.2), radius = shape.uniform(0.9, 1.3);
  Draft d;
  mesh::Element post;
  add_prism(post, 0, 0, 0.12, 0, (n + 1) * rise + 1.0, 8);
  d.add(std::move(post), -1);
  for (int i = 0; i < n; ++i) {
    mesh::Element step;
    const double a = i * turn + noise.offset(turn), r = 0.5 * (radius + 0.12);
    const double hw = 0.5 * (radius - 0.12) * noise.scale(), hd = 0.5 * radius * std::sin(turn) * noise.scale();
    add_turned_box(step, {r * std::cos(a), r * std::sin(a), (i + 0.5) * rise + noise.offset(rise)},
                   {hw, hd, 0.5 * rise}, a);
    d.add(std::move(step), 0);
  }
  return d;
}

// A portico: a flight of steps up to a row of round columns under a
// pediment, a wall with a door behind.
Draft portico(Rng& shape, Noise& noise) {
  const int n = 4 + 2 * static_cast<int>(shape.below(3)), steps = 3 + static_cast<int>(shape.below(3));
  const double r = shape.uniform(0.3, 0.45), s = shape.uniform(2.2, 3.0), height = shape.uniform(4.5, 6.5);
  const double run = 0.35, rise = 0.17, length = (n - 1) * s + 4 * r + 2.0, deep = 4.0, base = steps * rise;
  Draft d;
  for (int i = 0; i < steps; ++i) {  // steps[0] lowest, in front
    mesh::Element step;
    add_box(step, {0, -(steps - i) * run + noise.offset(run), i * rise}, {length, (steps - i) * run + deep, rise});
    d.add(std::move(step), 1);
  }
  for (int i = 0; i < n; ++i) {
    mesh::Element column;
    const double x = 1.0 + 2 * r + i * s + noise.offset(s);
    add_prism(column, x, 0.6 + noise.offset(0.2), r * noise.scale(), base, base + height, 12);
    d.add(std::move(column), 0);
  }
  mesh::Element roof;
  add_box(roof, {0, 0, base + height}, {length, deep, 0.8});
  add_gable_roof(roof, {0, 0, base + height + 0.8}, {length, deep, 1.5});
  d.add(std::move(roof), -1);
  mesh::Element wall;
  add_box(wall, {0, deep - 0.4, base}, {length, 0.4, height});
  d.add(std::move(wall), -1);
  mesh::Element door;
  add_box(door, {0.5 * length - 0.8, deep - 0.52, base}, {1.6, 0.12, 3.0});
  d.add(std::move(door), -1);
  return d;
}

// A gently curved facade (an arc of 25-40 degrees) with windows turned to
// follow it: one group, though no two windows face exactly the same way.
Draft curved(Rng& shape, Noise& noise) {
  const int rows = 2 + static_cast<int>(shape.below(3)), cols = 6 + static_cast<int>(shape.below(4));
  const double arc = shape.uniform(25.0, 40.0) * M_PI / 180.0, w = shape.uniform(0.9, 1.2), h = shape.uniform(1.2, 1.5);
  const double storey = h + shape.uniform(1.3, 1.7), pitch = w + shape.uniform(1.0, 1.4);
  const double radius = (cols + 1) * pitch / arc;
  Draft d;
  mesh::Element wall;
  const int segments = 2 * cols + 2;
  for (int k = 0; k < segments; ++k) {  // the wall as slabs along the arc, the front face at `radius`
    const double a = -0.5 * arc + (k + 0.5) * arc / segments;
    add_turned_box(
        wall, {(radius + 0.15) * std::sin(a), -(radius + 0.15) * std::cos(a) + radius, 0.5 * (rows * storey + 1.0)},
        {0.5 * arc / segments * radius + 0.02, 0.15, 0.5 * (rows * storey + 1.0)}, a);
  }
  d.add(std::move(wall), -1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      mesh::Element win;
      const double a = -0.5 * arc + (c + 1) * pitch / radius + noise.offset(pitch) / radius;
      const double t = 0.05, rho = radius + 0.3 + t;  // on the wall's outer (convex) face
      add_turned_box(
          win, {rho * std::sin(a), -rho * std::cos(a) + radius, 0.8 + r * storey + 0.5 * h + noise.offset(storey)},
          {0.5 * w * noise.scale(), t, 0.5 * h * noise.scale()}, a);
      d.add(std::move(win), 0);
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
    case SceneKind::front_back:
      return "front_back";
    case SceneKind::shop_door:
      return "shop_door";
    case SceneKind::balconies:
      return "balconies";
    case SceneKind::twin_grids:
      return "twin_grids";
    case SceneKind::two_sizes:
      return "two_sizes";
    case SceneKind::spiral:
      return "spiral";
    case SceneKind::portico:
      return "portico";
    case SceneKind::curved:
      return "curved";
    case SceneKind::mixed_kinds:
      return "mixed_kinds";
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
    case SceneKind::front_back:
      d = front_back(shape, noise);
      break;
    case SceneKind::shop_door:
      d = shop_door(shape, noise);
      break;
    case SceneKind::balconies:
      d = balconies(shape, noise);
      break;
    case SceneKind::twin_grids:
      d = twin_grids(shape, noise);
      break;
    case SceneKind::two_sizes:
      d = two_sizes(shape, noise);
      break;
    case SceneKind::spiral:
      d = spiral(shape, noise);
      break;
    case SceneKind::portico:
      d = portico(shape, noise);
      break;
    case SceneKind::curved:
      d = curved(shape, noise);
      break;
    case SceneKind::mixed_kinds:
      d = mixed_kinds(shape, noise);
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
