// SPDX-License-Identifier: GPL-3.0-or-later
// lod-chain's contact sheet; see preview.h.
#include "lod/preview.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "core/error.h"
#include "gestalt/preview.h"
#include "io/canvas.h"
#include "io/render.h"

namespace gf::lod {

namespace {

std::vector<int> layers_of(const mesh::Model& m) {
  std::vector<mesh::Descriptor> d(m.elements.size());
  for (std::size_t e = 0; e < d.size(); ++e)
    d[e].area = abstraction::surface_area({m.elements[e].positions, m.elements[e].triangles});
  return gestalt::element_layers(d);
}

std::vector<io::RenderMesh> meshes_of(const mesh::Model& m) {
  std::vector<io::RenderMesh> out;
  const std::vector<int> layers = layers_of(m);
  for (const auto& e : m.elements) {
    io::RenderMesh rm;
    for (const auto& p : e.positions)
      for (double c : p) rm.positions.push_back(static_cast<float>(c));
    rm.indices = e.triangles;
    // A stable colour per name (FNV-1a), from gestalt-group's palette.
    std::uint64_t h = 1469598103934665603ull;
    for (const unsigned char c : e.name) h = (h ^ c) * 1099511628211ull;
    rm.colour = gestalt::group_colour(static_cast<std::size_t>(h % 997));
    rm.layer = layers[out.size()];  // small parts over the larger ones they lie in (LoD3 windows)
    out.push_back(std::move(rm));
  }
  return out;
}

}  // namespace

std::string contact_sheet_png(const std::vector<const mesh::Model*>& levels,
                              const std::vector<const mesh::Model*>& baseline, int tile_width) {
  if (levels.empty() || !levels.front()) throw InputError("preview", "no levels to draw");
  io::RenderOptions o;
  o.width = tile_width;
  o.height = tile_width * 3 / 4;
  o.frame_given = true;
  o.frame_lo = {INFINITY, INFINITY, INFINITY}, o.frame_hi = {-INFINITY, -INFINITY, -INFINITY};
  for (const auto& e : levels.front()->elements)
    for (const auto& p : e.positions)
      for (int k = 0; k < 3; ++k)
        o.frame_lo[k] = std::min(o.frame_lo[k], p[k]), o.frame_hi[k] = std::max(o.frame_hi[k], p[k]);
  o.frame_lo[2] = std::min(o.frame_lo[2], 0.0),
  o.frame_hi[2] = std::max(o.frame_hi[2], 0.0);  // as the renderer's own bounds
  // The azimuth that shows the most of level 0's parts, each counted as its own group.
  std::vector<std::int32_t> own(levels.front()->elements.size());
  for (std::size_t e = 0; e < own.size(); ++e) own[e] = static_cast<std::int32_t>(e);
  o.azimuth_deg = gestalt::preview_azimuth(*levels.front(), own, layers_of(*levels.front()), o.elevation_deg);
  const int gap = 4, cols = 2, rows = static_cast<int>(levels.size());
  const int w = cols * o.width + (cols + 1) * gap, h = rows * o.height + (rows + 1) * gap;
  std::vector<std::uint8_t> sheet(static_cast<std::size_t>(w) * h * 3, 255);
  auto paste = [&](const mesh::Model& m, int row, int col) {
    const std::vector<std::uint8_t> tile = io::render_rgb(meshes_of(m), o);
    const int x0 = gap + col * (o.width + gap), y0 = gap + row * (o.height + gap);
    for (int y = 0; y < o.height; ++y)
      std::copy_n(&tile[static_cast<std::size_t>(y) * o.width * 3], o.width * 3,
                  &sheet[(static_cast<std::size_t>(y0 + y) * w + x0) * 3]);
  };
  for (int k = 0; k < rows; ++k) {
    paste(*levels[k], k, 0);
    const mesh::Model* b = k < static_cast<int>(baseline.size()) && baseline[k] ? baseline[k] : levels[k];
    paste(*b, k, 1);
  }
  return io::encode_rgb_png(sheet, w, h);
}

}  // namespace gf::lod
