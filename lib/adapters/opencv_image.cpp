// Mask morphology, region tracing and coverage previews over OpenCV
// (imgproc + imgcodecs); the contract is in coverage/image_ops.h.
#include <algorithm>
#include <cmath>
#include <tuple>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "coverage/image_ops.h"

namespace gf::coverage {

namespace {

cv::Mat wrap(const Mask& mask, int width, int height) {
  return cv::Mat(height, width, CV_8UC1, const_cast<std::uint8_t*>(mask.data()));
}

void binarise(Mask& mask) {
  for (auto& v : mask) v = v ? 255 : 0;
}

cv::Mat disc(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

// Joins regions that touch only at a corner (a 2x2 block "10/01" or "01/10")
// by switching on one of the two off pixels, so that 8- and 4-connectivity
// agree and every traced ring is simple.
void bridge_diagonals(cv::Mat& m) {
  for (int y = 0; y + 1 < m.rows; ++y) {
    std::uint8_t* r0 = m.ptr<std::uint8_t>(y);
    std::uint8_t* r1 = m.ptr<std::uint8_t>(y + 1);
    for (int x = 0; x + 1 < m.cols; ++x) {
      const bool a = r0[x], b = r0[x + 1], c = r1[x], d = r1[x + 1];
      if (a && d && !b && !c)
        r0[x + 1] = 255;
      else if (b && c && !a && !d)
        r0[x] = 255;
    }
  }
}

double shoelace(const std::vector<cv::Point>& pts) {
  double s = 0.0;
  for (std::size_t i = 0, n = pts.size(); i < n; ++i) {
    const cv::Point& p = pts[i];
    const cv::Point& q = pts[(i + 1) % n];
    s += static_cast<double>(p.x) * q.y - static_cast<double>(q.x) * p.y;
  }
  return 0.5 * s;
}

// A contour traced on the mask upsampled 2x runs through the centres of its
// border pixels, a quarter of an original pixel inside the true pixel edges.
// Moving every vertex that far out of the region (a mitred offset) puts the
// ring on the pixel edges: a lone pixel becomes its unit square.
PixelRing to_pixel_edges(const std::vector<cv::Point>& pts, bool hole) {
  constexpr double kInset = 0.25;  // original pixels
  const std::size_t n = pts.size();
  // Outward of the region is right of travel for a positive-area outer ring
  // and left of travel for a positive-area hole.
  const double side = ((shoelace(pts) > 0.0) != hole) ? 1.0 : -1.0;
  PixelRing ring;
  ring.x.reserve(n);
  ring.y.reserve(n);
  auto normal = [&](const cv::Point& a, const cv::Point& b) {
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    return std::pair<double, double>{side * dy / len, -side * dx / len};
  };
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point& prev = pts[(i + n - 1) % n];
    const cv::Point& cur = pts[i];
    const cv::Point& next = pts[(i + 1) % n];
    const auto [n1x, n1y] = normal(prev, cur);
    const auto [n2x, n2y] = normal(cur, next);
    // Mitre: the offset lines of both edges meet at (n1 + n2) / (1 + n1.n2);
    // limited to twice the inset at sharp corners.
    const double denom = std::max(1.0 + n1x * n2x + n1y * n2y, 0.25);
    const double ox = kInset * (n1x + n2x) / denom, oy = kInset * (n1y + n2y) / denom;
    ring.x.push_back((cur.x + 0.5) / 2.0 + ox);
    ring.y.push_back((cur.y + 0.5) / 2.0 + oy);
  }
  return ring;
}

// Suzuki's border following steps diagonally past the corner pixel of a
// concave corner; re-insert that pixel (the on-neighbour that touches the
// background) so the chain is 4-connected, then drop collinear points.
std::vector<cv::Point> four_connected(const std::vector<cv::Point>& chain, const cv::Mat& m) {
  auto on = [&](int x, int y) { return x >= 0 && y >= 0 && x < m.cols && y < m.rows && m.at<std::uint8_t>(y, x) != 0; };
  auto border = [&](int x, int y) {
    return on(x, y) && (!on(x - 1, y) || !on(x + 1, y) || !on(x, y - 1) || !on(x, y + 1));
  };
  std::vector<cv::Point> path;
  path.reserve(chain.size() * 2);
  for (std::size_t i = 0, n = chain.size(); i < n; ++i) {
    const cv::Point a = chain[i], b = chain[(i + 1) % n];
    path.push_back(a);
    if (a.x != b.x && a.y != b.y && n > 1) {
      const cv::Point c1(b.x, a.y), c2(a.x, b.y);
      path.push_back(border(c1.x, c1.y) || !on(c2.x, c2.y) ? c1 : c2);
    }
  }
  std::vector<cv::Point> out;
  for (std::size_t i = 0, n = path.size(); i < n; ++i) {
    const cv::Point p = path[(i + n - 1) % n], c = path[i], q = path[(i + 1) % n];
    if (c == q) continue;
    if ((c - p).cross(q - c) == 0 && (c - p).dot(q - c) > 0) continue;  // straight through
    out.push_back(c);
  }
  return out.size() >= 3 ? out : path;
}

}  // namespace

void open_close(Mask& mask, int width, int height, int open_radius, int close_radius) {
  binarise(mask);
  cv::Mat m = wrap(mask, width, height);
  if (open_radius > 0) cv::morphologyEx(m, m, cv::MORPH_OPEN, disc(open_radius));
  if (close_radius > 0) cv::morphologyEx(m, m, cv::MORPH_CLOSE, disc(close_radius));
}

void remove_small_regions(Mask& mask, int width, int height, int min_area) {
  binarise(mask);
  if (min_area <= 1) return;
  cv::Mat m = wrap(mask, width, height);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  std::vector<bool> drop(n, false);
  for (int i = 1; i < n; ++i) drop[i] = stats.at<int>(i, cv::CC_STAT_AREA) < min_area;
  for (int y = 0; y < height; ++y) {
    const int* l = labels.ptr<int>(y);
    std::uint8_t* row = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < width; ++x)
      if (drop[l[x]]) row[x] = 0;
  }
  // Holes: background components that do not touch the border.
  cv::Mat background = (m == 0);
  const int k = cv::connectedComponentsWithStats(background, labels, stats, centroids, 4, CV_32S);
  std::vector<bool> fill(k, false);
  for (int i = 1; i < k; ++i) {
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    const int x1 = x0 + stats.at<int>(i, cv::CC_STAT_WIDTH), y1 = y0 + stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const bool border = x0 == 0 || y0 == 0 || x1 == width || y1 == height;
    fill[i] = !border && stats.at<int>(i, cv::CC_STAT_AREA) < min_area;
  }
  for (int y = 0; y < height; ++y) {
    const int* l = labels.ptr<int>(y);
    std::uint8_t* row = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < width; ++x)
      if (fill[l[x]]) row[x] = 255;
  }
}

std::vector<PixelPolygon> trace_regions(const Mask& mask, int width, int height, double tolerance_px) {
  cv::Mat up;
  cv::resize(wrap(mask, width, height) != 0, up, cv::Size(2 * width, 2 * height), 0, 0, cv::INTER_NEAREST);
  bridge_diagonals(up);
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(up.clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  auto simplified = [&](const std::vector<cv::Point>& chain) {
    const std::vector<cv::Point> c = four_connected(chain, up);
    if (tolerance_px <= 0.0 || c.size() <= 4) return c;
    std::vector<cv::Point> s;
    cv::approxPolyDP(c, s, 2.0 * tolerance_px, true);
    return s.size() >= 3 ? s : c;
  };
  struct Keyed {
    int top, left;
    PixelPolygon polygon;
  };
  std::vector<Keyed> out;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] != -1) continue;  // a hole; handled with its parent
    Keyed k;
    const cv::Rect box = cv::boundingRect(contours[i]);
    k.top = box.y;
    k.left = box.x;
    k.polygon.outer = to_pixel_edges(simplified(contours[i]), false);
    for (int h = hierarchy[i][2]; h >= 0; h = hierarchy[h][0])
      k.polygon.holes.push_back(to_pixel_edges(simplified(contours[h]), true));
    out.push_back(std::move(k));
  }
  std::sort(out.begin(), out.end(),
            [](const Keyed& a, const Keyed& b) { return std::tie(a.top, a.left) < std::tie(b.top, b.left); });
  std::vector<PixelPolygon> polygons;
  polygons.reserve(out.size());
  for (auto& k : out) polygons.push_back(std::move(k.polygon));
  return polygons;
}

std::string render_coverage_preview(const std::vector<std::uint8_t>& rgb, const Mask& mask, int width, int height,
                                    const PreviewStyle& style) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = rgb.data() + static_cast<std::size_t>(y) * width * 3;
    std::uint8_t* dst = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      dst[3 * x] = src[3 * x + 2];
      dst[3 * x + 1] = src[3 * x + 1];
      dst[3 * x + 2] = src[3 * x];
    }
  }
  cv::Mat on = wrap(mask, width, height) != 0;
  const double scale = std::min(4.0, static_cast<double>(style.max_side) / std::max(width, height));
  if (std::abs(scale - 1.0) > 1e-9) {
    const cv::Size size(std::max(1, static_cast<int>(std::lround(width * scale))),
                        std::max(1, static_cast<int>(std::lround(height * scale))));
    cv::resize(image, image, size, 0, 0, scale < 1.0 ? cv::INTER_AREA : cv::INTER_NEAREST);
    cv::resize(on, on, size, 0, 0, cv::INTER_NEAREST);
  }
  cv::Mat tinted;
  cv::addWeighted(image, 1.0 - style.tint_opacity,
                  cv::Mat(image.size(), CV_8UC3, cv::Scalar(style.tint_b, style.tint_g, style.tint_r)),
                  style.tint_opacity, 0.0, tinted);
  tinted.copyTo(image, on);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(on, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(image, contours, -1, cv::Scalar(style.outline_b, style.outline_g, style.outline_r), 1, cv::LINE_8);
  for (const PreviewLot& lot : style.lots) {
    std::vector<std::vector<cv::Point>> rings;
    double cx = 0.0, cy = 0.0;
    std::size_t n = 0;
    for (const auto& ring : lot.rings) {
      std::vector<cv::Point> pts;
      for (const auto& p : ring) {
        pts.emplace_back(static_cast<int>(std::lround(p[0] * scale)), static_cast<int>(std::lround(p[1] * scale)));
        if (&ring == &lot.rings.front()) cx += p[0] * scale, cy += p[1] * scale, ++n;
      }
      rings.push_back(std::move(pts));
    }
    cv::polylines(image, rings, true, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::polylines(image, rings, true, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    if (n > 0 && !lot.label.empty()) {
      const cv::Point at(static_cast<int>(cx / n), static_cast<int>(cy / n));
      int base = 0;
      const cv::Size size = cv::getTextSize(lot.label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base);
      const cv::Point corner(at.x - size.width / 2, at.y + size.height / 2);
      cv::putText(image, lot.label, corner, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      cv::putText(image, lot.label, corner, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", image, buf)) throw WriteError("preview", "PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

}  // namespace gf::coverage
