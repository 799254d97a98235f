#include "coverage/lot_features.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>

#include "ppm/strategies.h"

namespace gf::coverage {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The features, in order. Comments give units and the parameter each one is
// meant to inform (thesis Table 5.1 names).
const std::array<const char*, lot_feature_count> kNames = {
    "log_area",               //  0 log10 of the inside area, m^2
    "elongation",             //  1 sqrt of the ratio of the inside pixels' principal second moments (1 = square)
    "inscribed_radius",       //  2 max E, m
    "covered_fraction",       //  3 covered / inside (tau, mu)
    "band_0_1",               //  4 covered share of the inside pixels with E in [0, 1) m (beta)
    "band_1_2",               //  5 ... [1, 2) m
    "band_2_4",               //  6 ... [2, 4) m
    "band_4_6",               //  7 ... [4, 6) m
    "band_6_10",              //  8 ... [6, 10) m
    "band_10_inf",            //  9 ... [10, inf) m
    "component_density",      // 10 covered components per 100 m^2 inside
    "component_mean_area",    // 11 m^2
    "component_max_share",    // 12 largest component / covered area
    "component_mean_radius",  // 13 mean equivalent radius sqrt(area / pi), m
    "log_disks",              // 14 log10(1 + detected disks)
    "disk_density",           // 15 disks per 100 m^2 inside (mu, tau)
    "disk_radius_mean",       // 16 m (mu)
    "disk_radius_std",        // 17 m (sigma)
    "disk_radius_median",     // 18 m (mu)
    "disk_radius_p90",        // 19 m (mu + sigma)
    "disk_radius_max",        // 20 m
    "coverage_depth_mean",    // 21 mean D over covered pixels, m
    "centroid_spread",        // 22 rms distance of covered pixels to their centroid / the same for inside pixels
    "nn_mean",                // 23 mean nearest-neighbour distance of disk centres, m
    "nn_cv",                  // 24 its coefficient of variation (regularity)
    "nn_packing",             // 25 nn_mean / (2 disk_radius_mean): 1 = touching disks (tau)
    "nn4_ratio",              // 26 mean 4th / 1st nearest-neighbour distance (~1 on a square lattice)
    "order4",                 // 27 |mean exp(4 i theta)| over vectors to the 4 nearest neighbours (square lattice: 1)
    "order6",                 // 28 |mean exp(6 i theta)| over the 6 nearest (hexagonal packing)
    "clark_evans",            // 29 nn_mean / (0.5 sqrt(area / disks)), no edge correction
    "centre_edge_mean",       // 30 mean E at disk centres, m (beta)
    "centre_edge_p90",        // 31 m (beta)
    "centre_edge_max",        // 32 m (beta)
    "covered_edge_p95",       // 33 95th percentile of E over covered pixels, m (beta + r)
    "centre_edge_max_rel",    // 34 centre_edge_max / inscribed_radius
    "dilate2_log_count",      // 35 log10(1 + components of the 2 m dilation)
    "dilate2_radius",         // 36 area-weighted mean equivalent radius of those components - 2 m
    "dilate2_fraction",       // 37 dilated area / inside area
    "dilate4_log_count",      // 38 the same at 4 m (clusters: pi)
    "dilate4_radius",         // 39 (kappa)
    "dilate4_fraction",       // 40
    "dilate8_log_count",      // 41 the same at 8 m
    "dilate8_radius",         // 42
    "dilate8_fraction",       // 43
    "cluster_spread",   // 44 rms distance of covered pixels to the centroid of their 4 m dilation component, m (kappa)
    "cluster_fill",     // 45 covered / 4 m dilated area (tau within clusters)
    "axis_cover_1",     // 46 share of covered pixels within 1 m of the medial axis (equidistant)
    "axis_cover_3",     // 47 ... within 3 m
    "axis_centres",     // 48 share of disk centres within 1.5 m of the medial axis
    "axis_inside_1",    // 49 share of inside pixels within 1 m of the medial axis (what axis_cover_1 is compared with)
    "nn_p10_ratio",     // 50 10th percentile / mean nearest-neighbour distance (gaps in thinned rows and lattices: tau)
    "nn_median_ratio",  // 51 median / mean nearest-neighbour distance
    "neighbours_2_5r",  // 52 mean count of other disk centres within 2.5 disk_radius_mean (tau in packings)
    "neighbours_4r",    // 53 ... within 4 disk_radius_mean
    "neighbours_6r",    // 54 ... within 6 disk_radius_mean
    "fill_1r",          // 55 covered / inside pixels within disk_radius_mean of a covered pixel (tau)
    "fill_2r",          // 56 ... within 2 disk_radius_mean
    "log_covered_area",  // 57 log10(1 + covered area in m^2)
};

// 1-D squared Euclidean distance transform of a sampled function
// (Felzenszwalb and Huttenlocher 2012, "Distance transforms of sampled functions").
void edt_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = -1;  // index of the rightmost parabola of the lower envelope; only finite samples make parabolas
  auto meet = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p); };
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s = meet(q, v[k]);
    while (s <= z[k]) s = meet(q, v[--k]);  // z[0] = -inf ends the loop
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

// Euclidean distance (pixels) of every pixel to the nearest `feature` pixel; inf without any.
std::vector<double> distance_transform(const std::vector<std::uint8_t>& feature, int w, int h) {
  std::vector<double> g(feature.size());
  for (std::size_t k = 0; k < feature.size(); ++k) g[k] = feature[k] ? 0.0 : kInf;
  const int n = std::max(w, h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int i = 0; i < w; ++i) {
    for (int j = 0; j < h; ++j) f[j] = g[static_cast<std::size_t>(j) * w + i];
    edt_1d(f.data(), h, d.data(), v.data(), z.data());
    for (int j = 0; j < h; ++j) g[static_cast<std::size_t>(j) * w + i] = d[j];
  }
  for (int j = 0; j < h; ++j) {
    double* row = g.data() + static_cast<std::size_t>(j) * w;
    std::copy(row, row + w, f.begin());
    edt_1d(f.data(), w, d.data(), v.data(), z.data());
    for (int i = 0; i < w; ++i) row[i] = std::sqrt(d[i]);
  }
  return g;
}

struct Component {
  std::size_t pixels = 0;
  double sx = 0, sy = 0;  // sums of pixel coordinates
};

// 4-connected components of `mask`; labels (-1 outside the mask) and sizes.
std::vector<Component> components(const std::vector<std::uint8_t>& mask, int w, int h, std::vector<int>& label) {
  label.assign(mask.size(), -1);
  std::vector<Component> out;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < mask.size(); ++start) {
    if (!mask[start] || label[start] >= 0) continue;
    const int id = static_cast<int>(out.size());
    Component c;
    label[start] = id;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(k % w), j = static_cast<int>(k / w);
      ++c.pixels;
      c.sx += i;
      c.sy += j;
      auto visit = [&](std::size_t n) {
        if (mask[n] && label[n] < 0) {
          label[n] = id;
          stack.push_back(n);
        }
      };
      if (i > 0) visit(k - 1);
      if (i + 1 < w) visit(k + 1);
      if (j > 0) visit(k - w);
      if (j + 1 < h) visit(k + w);
    }
    out.push_back(c);
  }
  return out;
}

double mean(const std::vector<double>& x) {
  return x.empty() ? 0.0 : std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}
double stddev(const std::vector<double>& x) {
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size()));
}
// Quantile by nearest rank of a copy.
double quantile(std::vector<double> x, double q) {
  if (x.empty()) return 0.0;
  const std::size_t k = std::min(x.size() - 1, static_cast<std::size_t>(q * static_cast<double>(x.size())));
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
  return x[k];
}

struct Disk {
  double x, y, r;  // metres
};

// Local maxima of D at least one pixel deep, suppressed greedily in decreasing D.
std::vector<Disk> detect_disks(const LotRaster& r, const std::vector<double>& depth) {
  struct Peak {
    double d;
    std::size_t k;
  };
  std::vector<Peak> peaks;
  for (int j = 0; j < r.h; ++j)
    for (int i = 0; i < r.w; ++i) {
      const std::size_t k = r.index(i, j);
      if (!r.covered[k] || depth[k] < 1.0) continue;
      bool top = true;
      for (int dj = -1; dj <= 1 && top; ++dj)
        for (int di = -1; di <= 1 && top; ++di) {
          const int ii = i + di, jj = j + dj;
          if ((di || dj) && ii >= 0 && jj >= 0 && ii < r.w && jj < r.h && r.covered[r.index(ii, jj)] &&
              depth[r.index(ii, jj)] > depth[k])
            top = false;
        }
      if (top) peaks.push_back({depth[k], k});
    }
  std::sort(peaks.begin(), peaks.end(),
            [](const Peak& a, const Peak& b) { return a.d != b.d ? a.d > b.d : a.k < b.k; });
  if (peaks.empty()) return {};
  // Accepted peaks bucketed in cells of the largest radius: a suppressor is in the 3 x 3 cells around.
  const double cell = std::max(1.0, peaks.front().d);
  const int cw = static_cast<int>(r.w / cell) + 1, ch = static_cast<int>(r.h / cell) + 1;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(cw) * ch);
  std::vector<Peak> kept;
  for (const Peak& p : peaks) {
    const double pi = static_cast<double>(p.k % r.w), pj = static_cast<double>(p.k / r.w);
    const int ci = static_cast<int>(pi / cell), cj = static_cast<int>(pj / cell);
    bool suppressed = false;
    for (int dj = -1; dj <= 1 && !suppressed; ++dj)
      for (int di = -1; di <= 1 && !suppressed; ++di) {
        const int a = ci + di, b = cj + dj;
        if (a < 0 || b < 0 || a >= cw || b >= ch) continue;
        for (std::uint32_t q : grid[static_cast<std::size_t>(b) * cw + a]) {
          const double qi = static_cast<double>(kept[q].k % r.w), qj = static_cast<double>(kept[q].k / r.w);
          if ((qi - pi) * (qi - pi) + (qj - pj) * (qj - pj) < kept[q].d * kept[q].d) {
            suppressed = true;
            break;
          }
        }
      }
    if (suppressed) continue;
    grid[static_cast<std::size_t>(cj) * cw + ci].push_back(static_cast<std::uint32_t>(kept.size()));
    kept.push_back(p);
  }
  std::vector<Disk> disks;
  disks.reserve(kept.size());
  for (const Peak& p : kept) {
    const geo::Vec2 c = r.centre(static_cast<int>(p.k % r.w), static_cast<int>(p.k / r.w));
    disks.push_back({c.x, c.y, p.d * r.pixel});
  }
  return disks;
}

// The k nearest other disks of every disk (distances and directions), through a uniform grid.
struct Neighbours {
  std::vector<std::vector<std::pair<double, double>>> of;  // per disk: (distance, angle) sorted by distance
};
Neighbours nearest(const std::vector<Disk>& disks, std::size_t k, double cell) {
  Neighbours out;
  out.of.resize(disks.size());
  if (disks.size() < 2) return out;
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  for (const Disk& d : disks) {
    x0 = std::min(x0, d.x), y0 = std::min(y0, d.y), x1 = std::max(x1, d.x), y1 = std::max(y1, d.y);
  }
  const int cw = static_cast<int>((x1 - x0) / cell) + 1, ch = static_cast<int>((y1 - y0) / cell) + 1;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(cw) * ch);
  auto cell_of = [&](const Disk& d) {
    return std::pair<int, int>{static_cast<int>((d.x - x0) / cell), static_cast<int>((d.y - y0) / cell)};
  };
  for (std::uint32_t n = 0; n < disks.size(); ++n) {
    const auto [a, b] = cell_of(disks[n]);
    grid[static_cast<std::size_t>(b) * cw + a].push_back(n);
  }
  const std::size_t want = std::min(k, disks.size() - 1);
  std::vector<std::pair<double, std::uint32_t>> best;
  for (std::uint32_t n = 0; n < disks.size(); ++n) {
    const auto [a, b] = cell_of(disks[n]);
    best.clear();
    for (int ring = 0;; ++ring) {
      for (int bj = b - ring; bj <= b + ring; ++bj)
        for (int ai = a - ring; ai <= a + ring; ++ai) {
          if (std::max(std::abs(ai - a), std::abs(bj - b)) != ring) continue;
          if (ai < 0 || bj < 0 || ai >= cw || bj >= ch) continue;
          for (std::uint32_t m : grid[static_cast<std::size_t>(bj) * cw + ai])
            if (m != n) best.push_back({std::hypot(disks[m].x - disks[n].x, disks[m].y - disks[n].y), m});
        }
      // Everything unvisited is at least ring * cell away.
      if (best.size() >= want) {
        std::nth_element(best.begin(), best.begin() + static_cast<std::ptrdiff_t>(want - 1), best.end());
        if (best[want - 1].first <= ring * cell) break;
      }
      if (ring > cw + ch) break;
    }
    std::sort(best.begin(), best.end());
    for (std::size_t q = 0; q < want && q < best.size(); ++q) {
      const Disk& m = disks[best[q].second];
      out.of[n].push_back({best[q].first, std::atan2(m.y - disks[n].y, m.x - disks[n].x)});
    }
  }
  return out;
}

// |mean exp(i m theta)| over each disk's first `count` neighbours.
double orientation_order(const Neighbours& nb, std::size_t count, int m) {
  std::complex<double> sum = 0.0;
  std::size_t n = 0;
  for (const auto& list : nb.of) {
    if (list.size() < count) continue;
    for (std::size_t q = 0; q < count; ++q) {
      sum += std::polar(1.0, m * list[q].second);
      ++n;
    }
  }
  return n ? std::abs(sum) / static_cast<double>(n) : 0.0;
}

// Mean number of other disk centres within `radius` of each disk.
double mean_neighbours_within(const std::vector<Disk>& disks, double radius) {
  if (disks.size() < 2 || !(radius > 0)) return 0.0;
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  for (const Disk& d : disks)
    x0 = std::min(x0, d.x), y0 = std::min(y0, d.y), x1 = std::max(x1, d.x), y1 = std::max(y1, d.y);
  const int cw = static_cast<int>((x1 - x0) / radius) + 1, ch = static_cast<int>((y1 - y0) / radius) + 1;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(cw) * ch);
  for (std::uint32_t n = 0; n < disks.size(); ++n)
    grid[static_cast<std::size_t>((disks[n].y - y0) / radius) * cw +
         static_cast<std::size_t>((disks[n].x - x0) / radius)]
        .push_back(n);
  std::size_t count = 0;
  for (std::uint32_t n = 0; n < disks.size(); ++n) {
    const int a = static_cast<int>((disks[n].x - x0) / radius), b = static_cast<int>((disks[n].y - y0) / radius);
    for (int bj = std::max(0, b - 1); bj <= std::min(ch - 1, b + 1); ++bj)
      for (int ai = std::max(0, a - 1); ai <= std::min(cw - 1, a + 1); ++ai)
        for (std::uint32_t m : grid[static_cast<std::size_t>(bj) * cw + ai])
          if (m != n && std::hypot(disks[m].x - disks[n].x, disks[m].y - disks[n].y) <= radius) ++count;
  }
  return static_cast<double>(count) / static_cast<double>(disks.size());
}

}  // namespace

const std::array<const char*, lot_feature_count>& lot_feature_names() { return kNames; }

std::vector<double> lot_features(const ppm::Lot& lot, const LotRaster& raster) {
  return lot_features(raster, ppm::lot_medial_axis(lot));
}

std::vector<double> lot_features(const LotRaster& r, const std::vector<geo::MedialBranch>& axis) {
  std::vector<double> f(lot_feature_count, 0.0);
  const int w = r.w, h = r.h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const double px = r.pixel, pixel_area = px * px;

  // Distance to the lot edge (E), in metres.
  std::vector<std::uint8_t> mask(n);
  for (std::size_t k = 0; k < n; ++k) mask[k] = !r.inside[k];
  std::vector<double> edge = distance_transform(mask, w, h);
  for (double& e : edge) e = std::max(0.0, (e - 0.5) * px);

  std::size_t inside = 0, covered = 0;
  double ix = 0, iy = 0, ixx = 0, iyy = 0, ixy = 0, cx = 0, cy = 0, max_edge = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const std::size_t k = r.index(i, j);
      if (!r.inside[k]) continue;
      ++inside;
      const double x = (i + 0.5) * px, y = (j + 0.5) * px;
      ix += x, iy += y, ixx += x * x, iyy += y * y, ixy += x * y;
      max_edge = std::max(max_edge, edge[k]);
      if (r.covered[k]) ++covered, cx += x, cy += y;
    }
  if (inside == 0) return f;
  const double area = static_cast<double>(inside) * pixel_area;
  const double ni = static_cast<double>(inside);
  ix /= ni, iy /= ni;
  const double sxx = ixx / ni - ix * ix, syy = iyy / ni - iy * iy, sxy = ixy / ni - ix * iy;
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = tr / 2 + disc, l2 = std::max(1e-12, tr / 2 - disc);
  f[0] = std::log10(area);
  f[1] = std::sqrt(l1 / l2);
  f[2] = max_edge;
  f[3] = static_cast<double>(covered) / ni;

  // Bands of distance to the edge.
  const std::array<double, 7> bands = {0, 1, 2, 4, 6, 10, kInf};
  std::array<double, 6> band_in{}, band_cov{};
  std::vector<double> covered_edge;
  for (std::size_t k = 0; k < n; ++k) {
    if (!r.inside[k]) continue;
    std::size_t b = 0;
    while (b + 1 < 6 && edge[k] >= bands[b + 1]) ++b;
    band_in[b] += 1;
    if (r.covered[k]) band_cov[b] += 1, covered_edge.push_back(edge[k]);
  }
  for (std::size_t b = 0; b < 6; ++b) f[4 + b] = band_in[b] > 0 ? band_cov[b] / band_in[b] : 0.0;
  f[33] = quantile(covered_edge, 0.95);
  if (covered == 0) return f;

  // Covered components.
  std::vector<int> label;
  const std::vector<Component> comps = components(r.covered, w, h, label);
  double sum_area = 0, max_area = 0, sum_radius = 0;
  for (const Component& c : comps) {
    const double a = static_cast<double>(c.pixels) * pixel_area;
    sum_area += a;
    max_area = std::max(max_area, a);
    sum_radius += std::sqrt(a / kPi);
  }
  f[10] = static_cast<double>(comps.size()) / area * 100.0;
  f[11] = sum_area / static_cast<double>(comps.size());
  f[12] = max_area / sum_area;
  f[13] = sum_radius / static_cast<double>(comps.size());

  // Depth D: distance to the nearest uncovered inside pixel (the edge when there is none).
  bool any_open = false;
  for (std::size_t k = 0; k < n; ++k) {
    mask[k] = r.inside[k] && !r.covered[k];
    any_open = any_open || mask[k];
  }
  if (!any_open)
    for (std::size_t k = 0; k < n; ++k) mask[k] = !r.inside[k];
  const std::vector<double> depth = distance_transform(mask, w, h);
  double depth_sum = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (r.covered[k]) depth_sum += depth[k] * px;
  f[21] = depth_sum / static_cast<double>(covered);

  // Spread around the covered centroid, relative to the inside's.
  cx /= static_cast<double>(covered), cy /= static_cast<double>(covered);
  double cov_spread = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if (r.covered[r.index(i, j)]) {
        const double x = (i + 0.5) * px - cx, y = (j + 0.5) * px - cy;
        cov_spread += x * x + y * y;
      }
  f[22] = std::sqrt(cov_spread / static_cast<double>(covered)) / std::sqrt(std::max(1e-12, tr));

  // Disks.
  const std::vector<Disk> disks = detect_disks(r, depth);
  std::vector<double> radii, centre_edge;
  for (const Disk& d : disks) {
    radii.push_back(d.r);
    const int i = std::clamp(static_cast<int>((d.x - r.origin.x) / px), 0, w - 1);
    const int j = std::clamp(static_cast<int>((d.y - r.origin.y) / px), 0, h - 1);
    centre_edge.push_back(edge[r.index(i, j)]);
  }
  f[14] = std::log10(1.0 + static_cast<double>(disks.size()));
  f[15] = static_cast<double>(disks.size()) / area * 100.0;
  if (!disks.empty()) {
    f[16] = mean(radii);
    f[17] = stddev(radii);
    f[18] = quantile(radii, 0.5);
    f[19] = quantile(radii, 0.9);
    f[20] = *std::max_element(radii.begin(), radii.end());
    f[30] = mean(centre_edge);
    f[31] = quantile(centre_edge, 0.9);
    f[32] = *std::max_element(centre_edge.begin(), centre_edge.end());
    f[34] = max_edge > 0 ? f[32] / max_edge : 0.0;
  }
  if (disks.size() >= 2) {
    const Neighbours nb = nearest(disks, 6, std::max(px, 2.0 * f[16]));
    std::vector<double> nn;
    double ratio4 = 0;
    std::size_t n4 = 0;
    for (const auto& list : nb.of) {
      nn.push_back(list[0].first);
      if (list.size() >= 4 && list[0].first > 0) ratio4 += list[3].first / list[0].first, ++n4;
    }
    f[23] = mean(nn);
    f[24] = f[23] > 0 ? stddev(nn) / f[23] : 0.0;
    f[25] = f[16] > 0 ? f[23] / (2.0 * f[16]) : 0.0;
    f[26] = n4 ? ratio4 / static_cast<double>(n4) : 0.0;
    f[27] = orientation_order(nb, 4, 4);
    f[28] = orientation_order(nb, 6, 6);
    f[29] = f[23] / (0.5 * std::sqrt(area / static_cast<double>(disks.size())));
    if (f[23] > 0) f[50] = quantile(nn, 0.1) / f[23], f[51] = quantile(nn, 0.5) / f[23];
    f[52] = mean_neighbours_within(disks, 2.5 * f[16]);
    f[53] = mean_neighbours_within(disks, 4.0 * f[16]);
    f[54] = mean_neighbours_within(disks, 6.0 * f[16]);
  }
  f[57] = std::log10(1.0 + static_cast<double>(covered) * pixel_area);

  // Dilations at 2, 4 and 8 m: distance of inside pixels to the nearest covered one.
  const std::vector<double> to_cover = distance_transform(r.covered, w, h);
  for (int m = 1; m <= 2 && f[16] > 0; ++m) {
    double within = 0;
    for (std::size_t k = 0; k < n; ++k) within += r.inside[k] && to_cover[k] * px <= m * f[16];
    f[54 + m] = within > 0 ? static_cast<double>(covered) / within : 0.0;
  }
  const std::array<double, 3> scales = {2.0, 4.0, 8.0};
  for (std::size_t s = 0; s < scales.size(); ++s) {
    for (std::size_t k = 0; k < n; ++k) mask[k] = r.inside[k] && to_cover[k] * px <= scales[s];
    std::vector<int> dl;
    const std::vector<Component> dc = components(mask, w, h, dl);
    double total = 0, weighted = 0;
    for (const Component& c : dc) {
      const double a = static_cast<double>(c.pixels) * pixel_area;
      total += a;
      weighted += a * std::sqrt(a / kPi);
    }
    f[35 + 3 * s] = std::log10(1.0 + static_cast<double>(dc.size()));
    f[36 + 3 * s] = total > 0 ? weighted / total - scales[s] : 0.0;
    f[37 + 3 * s] = total / area;
    if (scales[s] == 4.0) {
      // Centroids of the covered pixels of each 4 m component, then their rms spread.
      std::vector<double> sx(dc.size(), 0), sy(dc.size(), 0), cnt(dc.size(), 0);
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
          const std::size_t k = r.index(i, j);
          if (!r.covered[k] || dl[k] < 0) continue;
          sx[dl[k]] += i, sy[dl[k]] += j, cnt[dl[k]] += 1;
        }
      double spread = 0;
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
          const std::size_t k = r.index(i, j);
          if (!r.covered[k] || dl[k] < 0) continue;
          const double dx = i - sx[dl[k]] / cnt[dl[k]], dy = j - sy[dl[k]] / cnt[dl[k]];
          spread += dx * dx + dy * dy;
        }
      f[44] = std::sqrt(spread / static_cast<double>(covered)) * px;
      f[45] = total > 0 ? static_cast<double>(covered) * pixel_area / total : 0.0;
    }
  }

  // Medial axis.
  std::fill(mask.begin(), mask.end(), 0);
  bool any_axis = false;
  auto mark = [&](geo::Vec2 p) {
    const int i = static_cast<int>(std::floor((p.x - r.origin.x) / px));
    const int j = static_cast<int>(std::floor((p.y - r.origin.y) / px));
    if (i >= 0 && j >= 0 && i < w && j < h) mask[r.index(i, j)] = 1, any_axis = true;
  };
  for (const geo::MedialBranch& b : axis) {
    if (b.points.size() == 1) mark(b.points[0]);
    for (std::size_t q = 0; q + 1 < b.points.size(); ++q) {
      const geo::Vec2 a = b.points[q], c = b.points[q + 1];
      const int steps = 1 + static_cast<int>(geo::distance(a, c) / (0.5 * px));
      for (int s = 0; s <= steps; ++s) mark(a + (c - a) * (static_cast<double>(s) / steps));
    }
  }
  if (any_axis) {
    const std::vector<double> to_axis = distance_transform(mask, w, h);
    double c1 = 0, c3 = 0, i1 = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!r.inside[k]) continue;
      const double d = to_axis[k] * px;
      if (d <= 1.0) i1 += 1;
      if (!r.covered[k]) continue;
      if (d <= 1.0) c1 += 1;
      if (d <= 3.0) c3 += 1;
    }
    f[46] = c1 / static_cast<double>(covered);
    f[47] = c3 / static_cast<double>(covered);
    f[49] = i1 / ni;
    double near = 0;
    for (const Disk& d : disks) {
      const int i = std::clamp(static_cast<int>((d.x - r.origin.x) / px), 0, w - 1);
      const int j = std::clamp(static_cast<int>((d.y - r.origin.y) / px), 0, h - 1);
      if (to_axis[r.index(i, j)] * px <= 1.5) near += 1;
    }
    f[48] = disks.empty() ? 0.0 : near / static_cast<double>(disks.size());
  }
  return f;
}

}  // namespace gf::coverage
