// SPDX-License-Identifier: GPL-3.0-or-later
// lod/baseline.h through meshoptimizer 0.18 (the only file that includes it),
// plus what both baselines share: the concatenation of the welded elements,
// the split back into elements, and the dispatch.
#include <meshoptimizer.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "core/error.h"
#include "lod/baseline.h"
#include "lod/baseline_detail.h"
#include "mesh/read.h"

namespace gf::lod {

namespace detail {

Concatenation concatenate(const mesh::Model& model) {
  // Box centre over the raw input: geo-referenced coordinates lose metres in float.
  mesh::Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity()};
  mesh::Vec3 hi{-lo[0], -lo[1], -lo[2]};
  for (const auto& e : model.elements)
    for (const auto& p : e.positions)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
  mesh::Vec3 centre{0, 0, 0};
  if (lo[0] <= hi[0])
    for (int k = 0; k < 3; ++k) centre[k] = 0.5 * (lo[k] + hi[k]);

  Concatenation c;
  c.welded.reserve(model.elements.size());
  std::size_t vertices = 0;
  for (const auto& e : model.elements) {
    c.welded.push_back(mesh::weld(e));
    const mesh::Element& w = c.welded.back();
    c.weld_dropped += e.triangle_count() - w.triangle_count();
    if (vertices + w.positions.size() >= std::numeric_limits<std::uint32_t>::max())
      throw InputError(model.source, "too many vertices for a 32-bit index buffer");
    const auto first = static_cast<std::uint32_t>(vertices);
    c.first_vertex.push_back(first);
    c.source.insert(c.source.end(), w.positions.size(), static_cast<std::uint32_t>(c.welded.size() - 1));
    for (const auto& p : w.positions) c.centred.push_back({p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]});
    for (const std::uint32_t i : w.triangles) c.indices.push_back(first + i);
    vertices += w.positions.size();
  }
  return c;
}

BaselineResult split_elements(const mesh::Model& model, const Concatenation& c,
                              const std::vector<std::uint32_t>& indices, std::string method, std::size_t dropped) {
  std::vector<std::vector<std::uint32_t>> per_element(c.welded.size());
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    auto& tris = per_element[c.source[indices[t]]];
    tris.insert(tris.end(), indices.begin() + t, indices.begin() + t + 3);
  }
  BaselineResult r;
  r.method = std::move(method);
  r.model.source = model.source;
  r.model.up = model.up;
  r.model.skipped_primitives = model.skipped_primitives;
  r.model.dropped_degenerate = model.dropped_degenerate + c.weld_dropped + dropped;
  for (std::size_t k = 0; k < c.welded.size(); ++k) {
    if (per_element[k].empty()) continue;
    const mesh::Element& w = c.welded[k];
    mesh::Element e;
    e.id = w.id;
    e.name = w.name;
    e.material = w.material;
    e.label = w.label;
    // Sloppy clustering may give a triangle vertices of other elements: each is copied in.
    std::unordered_map<std::uint32_t, std::uint32_t> local;
    for (const std::uint32_t g : per_element[k]) {
      const auto [it, fresh] = local.try_emplace(g, static_cast<std::uint32_t>(e.positions.size()));
      if (fresh) e.positions.push_back(c.welded[c.source[g]].positions[g - c.first_vertex[c.source[g]]]);
      e.triangles.push_back(it->second);
    }
    r.triangles += e.triangle_count();
    r.model.elements.push_back(std::move(e));
  }
  return r;
}

}  // namespace detail

namespace {

BaselineResult decimate_meshopt(const mesh::Model& model, std::size_t target_triangles) {
  const detail::Concatenation c = detail::concatenate(model);
  std::vector<float> xyz;
  xyz.reserve(3 * c.centred.size());
  for (const auto& p : c.centred)
    for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(p[k]));
  const std::size_t vertex_count = c.centred.size();
  const std::size_t target_indices = 3 * target_triangles;
  // target_error is relative to the mesh extent: 1 sets no limit, the count decides.
  constexpr float no_error_limit = 1.0f;
  std::vector<std::uint32_t> out(c.indices.size());  // the worst case is the input's size
  float error = 0;
  std::size_t n = meshopt_simplify(out.data(), c.indices.data(), c.indices.size(), xyz.data(), vertex_count,
                                   3 * sizeof(float), target_indices, no_error_limit, 0, &error);
  std::string method = "meshopt_simplify";
  if (static_cast<double>(n / 3) > 1.05 * static_cast<double>(target_triangles)) {
    // 0.18 locks every vertex whose position another vertex shares (where elements
    // touch), and those stop the collapses: cluster instead.
    n = meshopt_simplifySloppy(out.data(), c.indices.data(), c.indices.size(), xyz.data(), vertex_count,
                               3 * sizeof(float), target_indices, no_error_limit, &error);
    method = "meshopt_simplifySloppy";
  }
  out.resize(n);
  return detail::split_elements(model, c, out, std::move(method));
}

}  // namespace

BaselineResult decimate(const mesh::Model& model, std::size_t target_triangles, BaselineMethod method) {
  std::size_t input_triangles = 0;
  for (const auto& e : model.elements) input_triangles += e.triangle_count();
  if (target_triangles >= input_triangles)
    return {model, method == BaselineMethod::meshopt ? "meshopt_simplify" : "openmesh_decimater", input_triangles};
  return method == BaselineMethod::meshopt ? decimate_meshopt(model, target_triangles)
                                           : detail::decimate_openmesh(model, target_triangles);
}

}  // namespace gf::lod
