// The only file that draws with OpenCV (imgproc + imgcodecs).
#include <algorithm>
#include <cmath>
#include <functional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/canvas.h"

namespace gf::io {

namespace {
constexpr int kShift = 4;  // sub-pixel bits for OpenCV's fixed-point drawing
constexpr double kSub = 1 << kShift;
cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }
}  // namespace

struct Canvas::Impl {
  cv::Mat image;
  cv::Mat layer;  // drawing target while a layer is open
  cv::Mat mask;
  bool in_layer = false;
  cv::Mat& target() { return in_layer ? layer : image; }
  void mark(const std::function<void(cv::Mat&)>& draw) {
    draw(target());
    if (in_layer) draw(mask);
  }
};

Canvas::Canvas(const geo::Box& world, int max_side, int margin, int footer, Rgb background)
    : impl_(std::make_unique<Impl>()), world_(world), margin_(margin) {
  const double w = std::max(world.width(), 1e-6), h = std::max(world.height(), 1e-6);
  const int inner = std::max(16, max_side - 2 * margin);
  scale_ = inner / std::max(w, h);
  const int pw = static_cast<int>(std::ceil(w * scale_)) + 2 * margin;
  plot_h_ = static_cast<int>(std::ceil(h * scale_)) + 2 * margin;
  impl_->image = cv::Mat(plot_h_ + footer, pw, CV_8UC3, bgr(background));
}

Canvas::~Canvas() = default;

int Canvas::width() const { return impl_->image.cols; }
int Canvas::height() const { return impl_->image.rows; }

std::array<double, 2> Canvas::to_pixel(geo::Vec2 p) const {
  return {margin_ + (p.x - world_.min.x) * scale_, plot_h_ - margin_ - (p.y - world_.min.y) * scale_};
}

namespace {
std::vector<cv::Point> ring_points(const Canvas& c, const geo::Ring& ring) {
  std::vector<cv::Point> pts;
  pts.reserve(ring.size());
  for (geo::Vec2 p : ring) {
    const auto q = c.to_pixel(p);
    pts.emplace_back(static_cast<int>(std::lround(q[0] * kSub)), static_cast<int>(std::lround(q[1] * kSub)));
  }
  return pts;
}
}  // namespace

void Canvas::fill_polygon(const geo::Polygon& polygon, Rgb colour) {
  std::vector<std::vector<cv::Point>> rings{ring_points(*this, polygon.outer)};
  for (const geo::Ring& h : polygon.holes) rings.push_back(ring_points(*this, h));
  impl_->mark([&](cv::Mat& m) {
    cv::fillPoly(m, rings, m.channels() == 1 ? cv::Scalar(255) : bgr(colour), cv::LINE_AA, kShift);
  });
}

void Canvas::stroke_ring(const geo::Ring& ring, Rgb colour, double width_px) {
  const std::vector<std::vector<cv::Point>> rings{ring_points(*this, ring)};
  const int t = std::max(1, static_cast<int>(std::lround(width_px)));
  impl_->mark([&](cv::Mat& m) {
    cv::polylines(m, rings, true, m.channels() == 1 ? cv::Scalar(255) : bgr(colour), t, cv::LINE_AA, kShift);
  });
}

void Canvas::stroke_polyline(const std::vector<geo::Vec2>& line, Rgb colour, double width_px) {
  const std::vector<std::vector<cv::Point>> lines{ring_points(*this, line)};
  const int t = std::max(1, static_cast<int>(std::lround(width_px)));
  impl_->mark([&](cv::Mat& m) {
    cv::polylines(m, lines, false, m.channels() == 1 ? cv::Scalar(255) : bgr(colour), t, cv::LINE_AA, kShift);
  });
}

void Canvas::stroke_ring_metres(const geo::Ring& ring, Rgb colour, double width_m) {
  stroke_ring(ring, colour, width_m * scale_);
}

void Canvas::fill_circle(geo::Vec2 centre, double radius_m, Rgb colour) {
  const auto q = to_pixel(centre);
  const cv::Point c(static_cast<int>(std::lround(q[0] * kSub)), static_cast<int>(std::lround(q[1] * kSub)));
  const int r = std::max(1, static_cast<int>(std::lround(radius_m * scale_ * kSub)));
  impl_->mark([&](cv::Mat& m) {
    cv::circle(m, c, r, m.channels() == 1 ? cv::Scalar(255) : bgr(colour), cv::FILLED, cv::LINE_AA, kShift);
  });
}

void Canvas::stroke_circle(geo::Vec2 centre, double radius_m, Rgb colour, double width_px) {
  const auto q = to_pixel(centre);
  const cv::Point c(static_cast<int>(std::lround(q[0] * kSub)), static_cast<int>(std::lround(q[1] * kSub)));
  const int r = std::max(1, static_cast<int>(std::lround(radius_m * scale_ * kSub)));
  const int t = std::max(1, static_cast<int>(std::lround(width_px)));
  impl_->mark([&](cv::Mat& m) {
    cv::circle(m, c, r, m.channels() == 1 ? cv::Scalar(255) : bgr(colour), t, cv::LINE_AA, kShift);
  });
}

void Canvas::text(int x, int y, const std::string& s, Rgb colour, double size_px) {
  const double scale = size_px / 22.0;  // FONT_HERSHEY_SIMPLEX is about 22 px high at scale 1
  const int t = std::max(1, static_cast<int>(std::lround(size_px / 12.0)));
  impl_->mark([&](cv::Mat& m) {
    cv::putText(m, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, scale,
                m.channels() == 1 ? cv::Scalar(255) : bgr(colour), t, cv::LINE_AA);
  });
}

void Canvas::fill_rect_px(int x0, int y0, int x1, int y1, Rgb colour) {
  impl_->mark([&](cv::Mat& m) {
    cv::rectangle(m, cv::Point(x0, y0), cv::Point(x1, y1), m.channels() == 1 ? cv::Scalar(255) : bgr(colour),
                  cv::FILLED);
  });
}

void Canvas::begin_layer() {
  impl_->layer = impl_->image.clone();
  impl_->mask = cv::Mat::zeros(impl_->image.size(), CV_8UC1);
  impl_->in_layer = true;
}

void Canvas::end_layer(double opacity) {
  if (!impl_->in_layer) return;
  impl_->in_layer = false;
  cv::Mat blended;
  cv::addWeighted(impl_->layer, opacity, impl_->image, 1.0 - opacity, 0.0, blended);
  blended.copyTo(impl_->image, impl_->mask);
  impl_->layer.release();
  impl_->mask.release();
}

std::string encode_rgb_png(const std::vector<std::uint8_t>& rgb, int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(p[2], p[1], p[0]);
    }
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", image, buf)) throw WriteError("preview", "PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

std::string Canvas::encode_png() const {
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", impl_->image, buf)) throw WriteError("preview", "PNG encoding failed");
  return std::string(buf.begin(), buf.end());
}

}  // namespace gf::io
