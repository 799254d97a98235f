// coverage-infer benchmark (run by scripts/bench; not a test).
//   1. Coverage-map throughput (megapixels per second) of the built-in
//      method (index, guarded Otsu, morphology) on a synthetic 4000 x 4000
//      RGB image and a 2000 x 2000 RGB+NIR one, after reading.
//   2. Point-pattern statistics of 10^5 uniform points in a 1 km square and
//      in an L-shaped window with a hole, on the machine's threads.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/rng.h"
#include "coverage/coverage_map.h"
#include "coverage/point_stats.h"

using namespace gf;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Green blobs on a dusty background, with noise.
coverage::Raster synthetic_image(int size, int channels, Rng& rng) {
  coverage::Raster r;
  r.width = r.height = size;
  r.channels = channels;
  r.data.resize(static_cast<std::size_t>(size) * size * channels);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const bool green = std::sin(x * 0.013) * std::cos(y * 0.017) > 0.35;
      float* p = &r.data[(static_cast<std::size_t>(y) * size + x) * channels];
      const float n = static_cast<float>(rng.uniform(-0.05, 0.05));
      p[0] = (green ? 0.25f : 0.55f) + n;
      p[1] = (green ? 0.45f : 0.50f) + n;
      p[2] = (green ? 0.20f : 0.40f) + n;
      if (channels == 4) p[3] = (green ? 0.70f : 0.45f) + n;
    }
  return r;
}

}  // namespace

int main() {
  Rng rng(3);
  for (const auto& [size, channels] : {std::pair{4000, 3}, std::pair{2000, 4}}) {
    const coverage::Raster img = synthetic_image(size, channels, rng);
    coverage::CoverageOptions options;
    double best = 1e30, fraction = 0;
    for (int k = 0; k < 3; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const coverage::CoverageResult result = coverage::coverage_map(img, options);
      best = std::min(best, seconds_since(t0));
      fraction = result.vegetation_fraction;
    }
    const double mp = size * static_cast<double>(size) / 1e6;
    std::printf("coverage map  %d x %d, %d bands: %.3f s (best of 3), %.1f megapixels/s, vegetation %.1f %%\n", size,
                size, channels, best, mp / best, 100.0 * fraction);
  }

  const geo::MultiPolygon square = {geo::Polygon{{{0, 0}, {1000, 0}, {1000, 1000}, {0, 1000}}, {}}};
  const geo::MultiPolygon ell = {geo::Polygon{{{0, 0}, {1400, 0}, {1400, 600}, {600, 600}, {600, 1400}, {0, 1400}},
                                              {{{200, 200}, {400, 200}, {400, 400}, {200, 400}}}}};
  for (const auto& [name, window] : {std::pair{"square 1 km", &square}, std::pair{"L with a hole", &ell}}) {
    const geo::Box box = geo::bounds(*window);
    std::vector<geo::Vec2> points;
    while (points.size() < 100000) {
      const geo::Vec2 p{rng.uniform(box.min.x, box.max.x), rng.uniform(box.min.y, box.max.y)};
      if (geo::contains(*window, p)) points.push_back(p);
    }
    double best = 1e30, r = 0;
    for (int k = 0; k < 3; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const coverage::PointStats s = coverage::point_stats(points, *window);
      best = std::min(best, seconds_since(t0));
      r = s.clark_evans;
    }
    std::printf("point stats   10^5 points, %s: %.3f s (best of 3), Clark-Evans R %.3f\n", name, best, r);
  }
  return 0;
}
