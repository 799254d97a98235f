// SPDX-License-Identifier: GPL-3.0-or-later
// The --preview picture of abstract; see preview.h.
#include "abstraction/preview.h"

#include <algorithm>
#include <cmath>

#include "abstraction/geometry.h"
#include "abstraction/members.h"
#include "core/error.h"
#include "gestalt/preview.h"
#include "io/render.h"

namespace gf::abstraction {

namespace {

std::vector<int> layers_by_area(const mesh::Model& m) {
  std::vector<mesh::Descriptor> d(m.elements.size());
  for (std::size_t e = 0; e < d.size(); ++e)
    d[e].area = surface_area({m.elements[e].positions, m.elements[e].triangles});
  return gestalt::element_layers(d);
}

io::Rgb darker(io::Rgb c) { return {c.r * 3 / 5, c.g * 3 / 5, c.b * 3 / 5}; }

}  // namespace

std::string abstraction_preview_png(const mesh::Model& before, const std::vector<std::int32_t>& group_of,
                                    const AbstractResult& after) {
  if (group_of.size() != before.elements.size() || after.made_by.size() != after.model.elements.size() ||
      after.extras.size() != after.model.elements.size())
    throw InputError("preview", "group_of or the result do not match the elements");
  const std::vector<int> layers = layers_by_area(before);
  io::RenderOptions view;
  view.azimuth_deg = gestalt::preview_azimuth(before, group_of, layers, view.elevation_deg);
  // The renderer's camera: right = forward x up, forward = -(sin a, cos a) horizontally.
  const double a = view.azimuth_deg * M_PI / 180.0;
  const Vec3 right{-std::cos(a), std::sin(a), 0};
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* m : {&before, &after.model})
    for (const auto& e : m->elements)
      for (const Vec3& p : e.positions)
        lo = std::min(lo, p[0] * right[0] + p[1] * right[1]), hi = std::max(hi, p[0] * right[0] + p[1] * right[1]);
  const double shift = std::isfinite(lo) ? 1.15 * (hi - lo) + 1.0 : 0.0;

  std::vector<io::RenderMesh> meshes;
  auto add_mesh = [&](const mesh::Element& e, io::Rgb colour, int layer, double offset) {
    io::RenderMesh rm;
    for (const Vec3& p : e.positions) {
      rm.positions.push_back(static_cast<float>(p[0] + offset * right[0]));
      rm.positions.push_back(static_cast<float>(p[1] + offset * right[1]));
      rm.positions.push_back(static_cast<float>(p[2]));
    }
    rm.indices = e.triangles;
    rm.colour = colour;
    rm.layer = layer;
    meshes.push_back(std::move(rm));
  };
  const io::Rgb grey{170, 170, 170};
  for (std::size_t e = 0; e < before.elements.size(); ++e)
    add_mesh(before.elements[e], group_of[e] >= 0 ? gestalt::group_colour(static_cast<std::size_t>(group_of[e])) : grey,
             layers[e], 0.0);
  const std::vector<int> after_layers = layers_by_area(after.model);
  for (std::size_t e = 0; e < after.model.elements.size(); ++e) {
    io::Rgb c = grey;
    if (after.made_by[e] == -2) c = darker(grey);
    if (after.made_by[e] >= 0) {
      const auto& op = after.operations.at(static_cast<std::size_t>(after.made_by[e]));
      // The group's colour in the "before" half: its members' group index.
      const std::int32_t g = op.sources.empty() ? -1 : group_of.at(op.sources.front());
      c = g >= 0 ? gestalt::group_colour(static_cast<std::size_t>(g)) : io::Rgb{90, 140, 220};
    }
    add_mesh(after.model.elements[e], c, after_layers[e], shift);
  }
  return io::render_png(meshes, view);
}

}  // namespace gf::abstraction
