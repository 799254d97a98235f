// PNG of point-pattern statistics for a person: g(r), L(r) - r and the NN
// distance CDF side by side, patterns overlaid. Drawn on io::Canvas with a
// world box in pixels (scale 1), so data-to-pixel mapping stays here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/error.h"
#include "coverage/point_stats.h"
#include "io/canvas.h"

namespace gf::coverage {

namespace {

constexpr int kPanelW = 460, kPanelH = 340;
constexpr int kLeft = 62, kRight = 18, kTop = 34, kBottom = 46;  // plot-area insets inside a panel
constexpr int kLegendRow = 24;
const io::Rgb kInk{30, 30, 30}, kGrid{225, 225, 225}, kReference{150, 150, 150};
const io::Rgb kPalette[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189}, {255, 127, 14}};

// A round tick step giving about `target` ticks over `range`.
double tick_step(double range, int target) {
  const double raw = range / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

struct Panel {
  io::Canvas& canvas;
  int x0, y0;  // top-left pixel of the panel
  double xmin, xmax, ymin, ymax;

  int left() const { return x0 + kLeft; }
  int right() const { return x0 + kPanelW - kRight; }
  int top() const { return y0 + kTop; }
  int bottom() const { return y0 + kPanelH - kBottom; }
  double px(double x) const { return left() + (x - xmin) / (xmax - xmin) * (right() - left()); }
  double py(double y) const {
    const double t = (std::clamp(y, ymin, ymax) - ymin) / (ymax - ymin);
    return bottom() - t * (bottom() - top());
  }
  // Canvas world coordinates are pixels with y up.
  geo::Vec2 world(double ppx, double ppy) const { return {ppx, canvas.height() - ppy}; }

  void segment_px(double ax, double ay, double bx, double by, io::Rgb colour, double width) {
    canvas.stroke_ring({world(ax, ay), world(bx, by)}, colour, width);
  }

  void axes(const char* title, const char* xlabel) {
    char s[64];
    const double xs = tick_step(xmax - xmin, 5), ys = tick_step(ymax - ymin, 5);
    for (double t = std::ceil(xmin / xs) * xs; t <= xmax + 1e-9 * xs; t += xs) {
      const double x = px(t);
      segment_px(x, top(), x, bottom(), kGrid, 1);
      segment_px(x, bottom(), x, bottom() + 5, kInk, 1);
      std::snprintf(s, sizeof s, "%g", std::abs(t) < 1e-9 * xs ? 0.0 : t);
      canvas.text(static_cast<int>(x) - 4 * static_cast<int>(std::string(s).size()), bottom() + 20, s, kInk, 12);
    }
    for (double t = std::ceil(ymin / ys) * ys; t <= ymax + 1e-9 * ys; t += ys) {
      const double y = py(t);
      segment_px(left(), y, right(), y, kGrid, 1);
      segment_px(left() - 5, y, left(), y, kInk, 1);
      std::snprintf(s, sizeof s, "%g", std::abs(t) < 1e-9 * ys ? 0.0 : t);
      canvas.text(left() - 8 - 10 * static_cast<int>(std::string(s).size()), static_cast<int>(y) + 5, s, kInk, 12);
    }
    canvas.stroke_ring({world(left(), top()), world(right(), top()), world(right(), bottom()), world(left(), bottom())},
                       kInk, 1);
    canvas.text(left(), y0 + 22, title, kInk, 15);
    canvas.text((left() + right()) / 2 - 20, bottom() + 40, xlabel, kInk, 13);
  }

  // y = f(x) sampled on [a, b]; `dashed` for references.
  void curve(const std::function<double(double)>& f, double a, double b, io::Rgb colour, double width, bool dashed) {
    constexpr int kSteps = 240;
    a = std::max(a, xmin);
    b = std::min(b, xmax);
    if (!(b > a)) return;
    double qx = px(a), qy = py(f(a));
    for (int k = 1; k <= kSteps; ++k) {
      const double x = a + (b - a) * k / kSteps;
      const double nx = px(x), ny = py(f(x));
      if (!dashed || (k / 6) % 2 == 0) segment_px(qx, qy, nx, ny, colour, width);
      qx = nx;
      qy = ny;
    }
  }

  // Polyline through (xs, ys).
  void polyline(const std::vector<double>& xs, const std::vector<double>& ys, io::Rgb colour, double width) {
    for (std::size_t k = 1; k < xs.size() && k < ys.size(); ++k) {
      if (xs[k] < xmin || xs[k - 1] > xmax) continue;
      segment_px(px(xs[k - 1]), py(ys[k - 1]), px(xs[k]), py(ys[k]), colour, width);
    }
  }
};

}  // namespace

std::string plot_point_stats(const std::vector<const PointStats*>& patterns, const std::vector<std::string>& labels) {
  if (patterns.empty()) throw InputError("plot_point_stats", "no pattern to plot");
  if (labels.size() != patterns.size()) throw InputError("plot_point_stats", "one label per pattern is needed");
  for (const PointStats* p : patterns)
    if (p == nullptr || p->r.empty() || p->pcf.size() != p->r.size() || p->L.size() != p->r.size())
      throw InputError("plot_point_stats", "a pattern has no curves");

  // Ranges over all patterns.
  double r_hi = 0.0, g_hi = 1.5, lr_lo = 0.0, lr_hi = 0.0, nn_hi = 0.0;
  for (const PointStats* p : patterns) {
    r_hi = std::max(r_hi, p->r.back() + 0.5 * (p->r.size() > 1 ? p->r[1] - p->r[0] : p->r[0]));
    for (std::size_t k = 0; k < p->r.size(); ++k) {
      g_hi = std::max(g_hi, 1.1 * p->pcf[k]);
      lr_lo = std::min(lr_lo, p->L[k] - p->r[k]);
      lr_hi = std::max(lr_hi, p->L[k] - p->r[k]);
    }
    if (!p->nn_distance.empty())  // 99th percentile: a few isolated points must not squash the plot
      nn_hi = std::max(nn_hi, 1.15 * p->nn_distance[(p->nn_distance.size() - 1) * 99 / 100]);
  }
  g_hi = std::min(g_hi, 50.0);
  const double lr_pad = std::max(0.1, 0.1 * (lr_hi - lr_lo));
  if (!(nn_hi > 0.0)) nn_hi = r_hi;

  const int rows = static_cast<int>(patterns.size());
  const int width = 3 * kPanelW, height = kPanelH + 12 + kLegendRow * rows;
  io::Canvas canvas(geo::Box{{0, 0}, {static_cast<double>(width), static_cast<double>(height)}}, width, 0, 0,
                    {255, 255, 255});

  Panel g{canvas, 0, 0, 0.0, r_hi, 0.0, g_hi};
  Panel l{canvas, kPanelW, 0, 0.0, r_hi, lr_lo - lr_pad, lr_hi + lr_pad};
  Panel c{canvas, 2 * kPanelW, 0, 0.0, nn_hi, 0.0, 1.0};
  g.axes("pair correlation g(r)", "r (m)");
  l.axes("L(r) - r (m)", "r (m)");
  c.axes("nearest-neighbour distance CDF", "distance (m)");
  const double lambda = patterns.front()->intensity;
  g.curve([](double) { return 1.0; }, 0.0, r_hi, kReference, 1.5, true);
  l.curve([](double) { return 0.0; }, 0.0, r_hi, kReference, 1.5, true);
  c.curve([&](double r) { return 1.0 - std::exp(-lambda * std::acos(-1.0) * r * r); }, 0.0, nn_hi, kReference, 1.5,
          true);

  for (std::size_t k = 0; k < patterns.size(); ++k) {
    const PointStats& p = *patterns[k];
    const io::Rgb colour = kPalette[k % std::size(kPalette)];
    g.polyline(p.r, p.pcf, colour, 2);
    std::vector<double> lr(p.r.size());
    for (std::size_t q = 0; q < p.r.size(); ++q) lr[q] = p.L[q] - p.r[q];
    l.polyline(p.r, lr, colour, 2);
    if (!p.nn_distance.empty()) {
      const auto& d = p.nn_distance;
      c.curve(
          [&](double r) { return static_cast<double>(std::upper_bound(d.begin(), d.end(), r) - d.begin()) / d.size(); },
          0.0, nn_hi, colour, 2, false);
    }
    char s[320];
    std::snprintf(s, sizeof s, "%s: n = %zu, R = %.3f (naive %.3f), mean NN %.2f m", labels[k].c_str(), p.n,
                  p.clark_evans, p.clark_evans_naive, p.nn_mean);
    const int x = kLeft, y = kPanelH + 6 + kLegendRow * static_cast<int>(k) + 14;
    canvas.fill_rect_px(x, y - 10, x + 22, y - 4, colour);
    canvas.text(x + 30, y, s, kInk, 13);
  }
  canvas.text(2 * kPanelW + kLeft, kPanelH + 20, "dashed: complete spatial randomness", kReference, 13);
  return canvas.encode_png();
}

}  // namespace gf::coverage
