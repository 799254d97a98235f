// A ray-traced preview of triangle meshes (Embree): a perspective camera on
// a circle around the scene looking at its centre, one primary ray per pixel
// (2 x 2 supersampled), Lambert shading under a sun with a shadow ray, sky
// light and a ground plane at z = 0. Deterministic: every pixel depends only
// on the scene and the view. Returns PNG bytes.
//
// Coordinates: metres, z up (x east, y north), as the lots.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/canvas.h"

namespace gf::io {

struct RenderMesh {
  std::vector<float> positions;        // x, y, z per vertex
  std::vector<std::uint32_t> indices;  // three per triangle
  Rgb colour{128, 128, 128};
  // 0..31. Where surfaces of different layers meet a ray within
  // kLayerDepth x the scene's radius of each other, the higher layer is
  // drawn: a window modelled in (or just behind) the plane of its wall shows
  // instead of flickering with it or hiding.
  int layer = 0;
};

inline constexpr double kLayerDepth = 0.01;

struct RenderOptions {
  int width = 1200, height = 800;  // pixels
  double azimuth_deg = 200.0;      // where the camera stands, clockwise from north (200 = south-south-west)
  double elevation_deg = 35.0;     // above the horizon
  double fov_deg = 40.0;           // vertical field of view
  double sun_azimuth_deg = 150.0, sun_elevation_deg = 50.0;
  Rgb ground{196, 206, 180};
  Rgb sky{214, 228, 242};
  // Frame the camera on this box instead of the meshes' own bounds (so that
  // several renders share one view, e.g. the levels of a level-of-detail set).
  bool frame_given = false;
  std::array<double, 3> frame_lo{0, 0, 0}, frame_hi{0, 0, 0};
};

// Throws InputError when there is nothing to draw, WriteError when encoding fails.
std::string render_png(const std::vector<RenderMesh>& meshes, const RenderOptions& options);

// The same image as RGB bytes (width x height x 3, row by row).
std::vector<std::uint8_t> render_rgb(const std::vector<RenderMesh>& meshes, const RenderOptions& options);

}  // namespace gf::io
