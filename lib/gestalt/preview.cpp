// The --preview picture of gestalt-group (gestalt/preview.h).
#include "gestalt/preview.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "gestalt/visibility.h"
#include "io/render.h"
#include "mesh/vec3.h"

namespace gf::gestalt {

namespace {

constexpr int kAzimuths = 8;
constexpr int kProbe = 64;  // ID-buffer side for the view choice

using V = mesh::Vec3;
using mesh::add;
using mesh::cross;
using mesh::scale;

}  // namespace

std::vector<int> element_layers(const std::vector<mesh::Descriptor>& descriptors) {
  std::vector<double> areas;
  for (const auto& d : descriptors) areas.push_back(d.area);
  return element_layers(areas);
}

double preview_azimuth(const mesh::Model& model, const std::vector<std::int32_t>& group_of,
                       const std::vector<int>& layers, double elevation_deg) {
  const std::size_t n = model.elements.size();
  if (group_of.size() != n || layers.size() != n)
    throw InputError("preview", "group_of or layers do not match the elements");
  std::size_t groups = 0;
  for (std::int32_t g : group_of) groups = std::max(groups, static_cast<std::size_t>(std::max(g + 1, 0)));
  // The bounds as the renderer takes them (the ground z = 0 included).
  V lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), 0.0};
  V hi{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 0.0};
  for (const auto& e : model.elements)
    for (const V& p : e.positions)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  if (groups == 0 || !(lo[0] <= hi[0])) return 22.5;
  const V centre = scale(add(lo, hi), 0.5);
  const double radius = 0.5 * mesh::norm(mesh::sub(hi, lo)) + 1.0;
  const double depth = io::kLayerDepth * radius;
  const detail::ElementScene scene(model);

  std::vector<std::vector<double>> won(kAzimuths, std::vector<double>(groups, 0.0));
  for (int k = 0; k < kAzimuths; ++k) {
    const double a = (22.5 + 45.0 * k) * M_PI / 180.0, el = elevation_deg * M_PI / 180.0;
    const V back{std::sin(a) * std::cos(el), std::cos(a) * std::cos(el), std::sin(el)};
    const V dir = scale(back, -1.0);
    const V right = mesh::normalised(cross(dir, {0, 0, 1}), {0, 0, 1}), up = cross(right, dir);
    won[k] = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, kProbe), std::vector<double>(groups, 0.0),
        [&](const tbb::blocked_range<int>& rows, std::vector<double> acc) {
          std::vector<std::uint32_t> hits;
          std::vector<double> t;
          for (int y = rows.begin(); y != rows.end(); ++y)
            for (int x = 0; x < kProbe; ++x) {
              const double u = ((x + 0.5) / kProbe * 2 - 1) * radius, v = ((y + 0.5) / kProbe * 2 - 1) * radius;
              const V origin = add(add(centre, scale(back, 2 * radius)), add(scale(right, u), scale(up, v)));
              if (scene.all_hits(origin, dir, hits, t) < 0) continue;
              const double nearest = *std::min_element(t.begin(), t.end());
              // The highest layer within the depth tolerance wins the pixel;
              // among equal layers the nearer, then the lower id.
              std::size_t best = hits.size();
              for (std::size_t i = 0; i < hits.size(); ++i) {
                if (t[i] > nearest + depth) continue;
                if (best == hits.size() || layers[hits[i]] > layers[hits[best]] ||
                    (layers[hits[i]] == layers[hits[best]] &&
                     (t[i] < t[best] || (t[i] == t[best] && hits[i] < hits[best]))))
                  best = i;
              }
              const std::int32_t g = group_of[hits[best]];
              if (g >= 0) acc[static_cast<std::size_t>(g)] += 1.0;
            }
          return acc;
        },
        [](std::vector<double> a, const std::vector<double>& b) {
          for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
          return a;
        });
  }
  double best_score = -1.0, best_azimuth = 22.5;
  for (int k = 0; k < kAzimuths; ++k) {
    double score = 0.0;
    for (std::size_t g = 0; g < groups; ++g) {
      double most = 0.0;
      for (int j = 0; j < kAzimuths; ++j) most = std::max(most, won[j][g]);
      if (most > 0.0) score += won[k][g] / most;
    }
    if (score > best_score) best_score = score, best_azimuth = 22.5 + 45.0 * k;
  }
  return best_azimuth;
}

io::Rgb group_colour(std::size_t i) {
  const double h = std::fmod(0.07 + 0.6180339887498949 * static_cast<double>(i), 1.0) * 6.0;
  const double s = 0.7, v = 0.92, c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  auto byte = [&](double t) { return static_cast<int>(std::lround((t + m) * 255)); };
  return {byte(r), byte(g), byte(b)};
}

std::string group_preview_png(const mesh::Model& model, const std::vector<mesh::Descriptor>& descriptors,
                              const std::vector<std::int32_t>& group_of) {
  const std::size_t n = model.elements.size();
  if (descriptors.size() != n || group_of.size() != n)
    throw InputError("preview", "descriptors or group_of do not match the elements");
  const std::vector<int> layers = element_layers(descriptors);
  std::vector<io::RenderMesh> meshes;
  for (std::size_t e = 0; e < n; ++e) {
    io::RenderMesh rm;
    for (const auto& p : model.elements[e].positions)
      for (double c : p) rm.positions.push_back(static_cast<float>(c));
    rm.indices = model.elements[e].triangles;
    rm.colour = group_of[e] >= 0 ? group_colour(static_cast<std::size_t>(group_of[e])) : io::Rgb{170, 170, 170};
    rm.layer = layers[e];
    meshes.push_back(std::move(rm));
  }
  io::RenderOptions view;
  view.azimuth_deg = preview_azimuth(model, group_of, layers, view.elevation_deg);
  return io::render_png(meshes, view);
}

}  // namespace gf::gestalt
