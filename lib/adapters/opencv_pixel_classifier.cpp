// Learned coverage models over OpenCV: random trees on per-pixel features
// (ml) and ONNX segmentation networks (dnn). Contract in coverage/pixel_classifier.h.
#include "coverage/pixel_classifier.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "adapters/opencv_storage.h"
#include "core/error.h"
#include "core/output.h"
#include "core/rng.h"
#include "coverage/image_ops.h"
#include "coverage/indices.h"

namespace gf::coverage {

namespace {

constexpr int kFormatVersion = 1;
constexpr const char* kFormatName = "gestalt-forest pixel coverage model";
constexpr double kScales[] = {2.0, 5.0, 12.0};  // Gaussian sigmas of the local statistics, pixels

bool ends_with_onnx(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".onnx";
}

// The raster's R, G, B as one float image (and NIR, alpha validity when present).
struct Bands {
  cv::Mat rgb;                      // CV_32FC3, R G B order, [0, 1] for 8-bit input
  cv::Mat nir;                      // CV_32F or empty
  std::vector<std::uint8_t> valid;  // empty = all valid
};

Bands split_bands(const Raster& raster, BandLayout layout) {
  const BandLayout used = resolve_bands(raster, layout);
  Bands b;
  const int w = raster.width, h = raster.height, c = raster.channels;
  b.rgb.create(h, w, CV_32FC3);
  if (used == BandLayout::rgbn) b.nir.create(h, w, CV_32F);
  if (used == BandLayout::rgba) b.valid.resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    float* row = b.rgb.ptr<float>(y);
    const float* src = &raster.data[static_cast<std::size_t>(y) * w * c];
    for (int x = 0; x < w; ++x) {
      row[3 * x] = src[x * c], row[3 * x + 1] = src[x * c + 1], row[3 * x + 2] = src[x * c + 2];
      if (!b.nir.empty()) b.nir.at<float>(y, x) = src[x * c + 3];
      if (!b.valid.empty()) b.valid[static_cast<std::size_t>(y) * w + x] = src[x * c + 3] > 0.0f;
    }
  }
  return b;
}

// Median of a plane over valid pixels, from at most ~65k evenly spaced ones.
float plane_median(const cv::Mat& plane, const std::vector<std::uint8_t>& valid) {
  const std::size_t n = plane.total(), step = std::max<std::size_t>(1, n / 65536);
  const float* p = plane.ptr<float>();
  std::vector<float> v;
  for (std::size_t i = 0; i < n; i += step)
    if (valid.empty() || valid[i]) v.push_back(p[i]);
  if (v.empty()) return 0.0f;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

cv::Mat blur(const cv::Mat& m, double sigma) {
  cv::Mat out;
  cv::GaussianBlur(m, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  return out;
}

// The feature planes of pixel_feature_names(use_nir), each CV_32F h x w.
std::vector<cv::Mat> feature_planes(const Bands& b, bool use_nir) {
  const int h = b.rgb.rows, w = b.rgb.cols;
  std::vector<cv::Mat> rgb;
  cv::split(b.rgb, rgb);
  cv::Mat chroma[3], exg(h, w, CV_32F), vari_m(h, w, CV_32F), gli(h, w, CV_32F);
  for (auto& m : chroma) m.create(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    const float *r = rgb[0].ptr<float>(y), *g = rgb[1].ptr<float>(y), *bl = rgb[2].ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float s = r[x] + g[x] + bl[x];
      const float inv = s > 1e-6f ? 1.0f / s : 0.0f;
      chroma[0].at<float>(y, x) = r[x] * inv;
      chroma[1].at<float>(y, x) = g[x] * inv;
      chroma[2].at<float>(y, x) = bl[x] * inv;
      exg.at<float>(y, x) = excess_green(r[x], g[x], bl[x]);
      vari_m.at<float>(y, x) = vari(r[x], g[x], bl[x]);
      gli.at<float>(y, x) = green_leaf_index(r[x], g[x], bl[x]);
    }
  }
  cv::Mat clipped, hsv, lab;
  cv::min(cv::max(b.rgb, 0.0), 1.0, clipped);
  cv::cvtColor(clipped, hsv, cv::COLOR_RGB2HSV);  // H in [0, 360), S, V in [0, 1]
  cv::cvtColor(clipped, lab, cv::COLOR_RGB2Lab);  // L in [0, 100], a, b about [-127, 127]
  std::vector<cv::Mat> hsv_p, lab_p;
  cv::split(hsv, hsv_p);
  cv::split(lab, lab_p);
  const cv::Mat& light = lab_p[0];

  std::vector<cv::Mat> f;
  for (auto& m : chroma) f.push_back(m);
  for (auto& m : rgb) f.push_back(m);
  for (auto& m : hsv_p) f.push_back(m);
  for (auto& m : lab_p) f.push_back(m);
  f.push_back(exg);
  f.push_back(vari_m);
  f.push_back(gli);
  // Relative to the image: scenes differ in exposure and haze.
  f.push_back(light - plane_median(light, b.valid));
  f.push_back(exg - plane_median(exg, b.valid));
  const cv::Mat light2 = light.mul(light), exg2 = exg.mul(exg);
  for (const double s : kScales) {
    const cv::Mat ml = blur(light, s), me = blur(exg, s);
    cv::Mat vl = blur(light2, s) - ml.mul(ml), ve = blur(exg2, s) - me.mul(me);
    cv::sqrt(cv::max(vl, 0.0), vl);
    cv::sqrt(cv::max(ve, 0.0), ve);
    f.push_back(ml);
    f.push_back(vl);
    f.push_back(me);
    f.push_back(ve);
    f.push_back(blur(lab_p[1], s));
  }
  cv::Mat gx, gy, mag;
  cv::Sobel(light, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REFLECT);
  cv::Sobel(light, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REFLECT);
  cv::magnitude(gx, gy, mag);
  f.push_back(blur(mag, kScales[0]));
  f.push_back(blur(mag, kScales[1]));
  if (use_nir) {
    cv::Mat nd(h, w, CV_32F);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) nd.at<float>(y, x) = ndvi(rgb[0].at<float>(y, x), b.nir.at<float>(y, x));
    f.push_back(nd);
  }
  for (auto& m : f)
    if (!m.isContinuous()) m = m.clone();
  return f;
}

// Rows [y0, y1) of the feature planes as samples (one row per pixel).
cv::Mat sample_rows(const std::vector<cv::Mat>& planes, int y0, int y1) {
  const int w = planes[0].cols, nf = static_cast<int>(planes.size());
  cv::Mat s((y1 - y0) * w, nf, CV_32F);
  for (int k = 0; k < nf; ++k) {
    const float* p = planes[k].ptr<float>(y0);
    for (int i = 0; i < s.rows; ++i) s.at<float>(i, k) = p[i];
  }
  return s;
}

// Fraction of the trees voting vegetation per pixel, parallel over strips.
// With labels 0 and 1, PREDICT_SUM adds each tree's leaf label: its votes.
std::vector<float> forest_probability(const cv::ml::RTrees& forest, const std::vector<cv::Mat>& planes) {
  const int h = planes[0].rows, w = planes[0].cols;
  const int trees = static_cast<int>(forest.getRoots().size());
  constexpr int kStrip = 32;
  std::vector<float> prob(static_cast<std::size_t>(w) * h);
  cv::parallel_for_(cv::Range(0, (h + kStrip - 1) / kStrip), [&](const cv::Range& range) {
    for (int s = range.start; s < range.end; ++s) {
      const int y0 = s * kStrip, y1 = std::min(h, y0 + kStrip);
      const cv::Mat samples = sample_rows(planes, y0, y1);
      for (int i = 0; i < samples.rows; ++i)
        prob[static_cast<std::size_t>(y0) * w + i] =
            forest.predict(samples.row(i), cv::noArray(), cv::ml::DTrees::PREDICT_SUM) / trees;
    }
  });
  return prob;
}

// Softmax channel 1 (or the single channel) of a 1xCxHxW output.
void network_probability(const cv::Mat& out, int x0, int y0, int w, int h, int width, int height,
                         std::vector<float>& prob, const std::string& path) {
  if (out.dims != 4 || out.size[0] != 1 || out.size[2] != h || out.size[3] != w)
    throw InputError(path, "the network's output is not 1xCx" + std::to_string(h) + "x" + std::to_string(w) +
                               " (C = 1 probability or C >= 2 class scores, same size as the input)");
  const int c = out.size[1];
  const std::size_t plane = static_cast<std::size_t>(h) * w;
  const float* o = out.ptr<float>();
  for (int y = 0; y < h && y0 + y < height; ++y)
    for (int x = 0; x < w && x0 + x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      float p;
      if (c == 1) {
        p = o[i];
      } else {
        float mx = o[i];
        for (int k = 1; k < c; ++k) mx = std::max(mx, o[k * plane + i]);
        double sum = 0.0;
        for (int k = 0; k < c; ++k) sum += std::exp(o[k * plane + i] - mx);
        p = static_cast<float>(std::exp(o[plane + i] - mx) / sum);
      }
      prob[static_cast<std::size_t>(y0 + y) * width + x0 + x] = p;
    }
}

}  // namespace

struct CoverageModel::Impl {
  cv::Ptr<cv::ml::RTrees> forest;  // pixel model
  cv::dnn::Net net;                // ONNX
  bool onnx = false;
  bool use_nir = false;
  double threshold = 0.5;
  std::string path;
};

CoverageModel::CoverageModel() : impl(std::make_unique<Impl>()) {}
CoverageModel::~CoverageModel() = default;
CoverageModel::CoverageModel(CoverageModel&&) noexcept = default;
CoverageModel& CoverageModel::operator=(CoverageModel&&) noexcept = default;

bool CoverageModel::is_onnx() const { return impl->onnx; }
bool CoverageModel::uses_nir() const { return impl->use_nir; }
double CoverageModel::threshold() const { return impl->threshold; }
std::string CoverageModel::description() const {
  if (impl->onnx) return "ONNX network";
  return "pixel model, " + std::to_string(impl->forest ? impl->forest->getRoots().size() : 0) + " trees";
}

std::vector<std::string> pixel_feature_names(bool use_nir) {
  std::vector<std::string> n = {"chroma_r", "chroma_g",   "chroma_b", "red",       "green",  "blue",
                                "hue",      "saturation", "value",    "lab_l",     "lab_a",  "lab_b",
                                "exg",      "vari",       "gli",      "lab_l_rel", "exg_rel"};
  for (const double s : kScales) {
    const std::string k = "_s" + std::to_string(static_cast<int>(s));
    for (const char* stat : {"lab_l_mean", "lab_l_std", "exg_mean", "exg_std", "lab_a_mean"}) n.push_back(stat + k);
  }
  n.push_back("gradient_s2");
  n.push_back("gradient_s5");
  if (use_nir) n.push_back("ndvi");
  return n;
}

CoverageModel train_pixel_classifier(const std::vector<LabelledImage>& images, const PixelTrainOptions& options,
                                     std::uint64_t seed) {
  if (images.empty()) throw InputError("pixel model", "no training images");
  if (!(options.samples_per_class > 0) || options.samples_per_class > 1000000)
    throw InputError("pixel model", "samples per class must be in [1, 1000000]");
  const int nf = static_cast<int>(pixel_feature_names(options.use_nir).size());
  Rng rng(derive_seed(seed, "pixel samples"));
  std::vector<float> rows;
  std::vector<int> labels;
  std::size_t counts[2] = {0, 0};
  for (const LabelledImage& im : images) {
    const std::size_t n = static_cast<std::size_t>(im.image.width) * im.image.height;
    if (im.truth.size() != n)
      throw InputError(im.image.path, "the reference mask is not " + std::to_string(im.image.width) + "x" +
                                          std::to_string(im.image.height));
    if (options.use_nir && im.image.channels != 4)
      throw InputError(im.image.path, "NDVI training needs 4 bands (R, G, B, NIR)");
    const Bands b = split_bands(im.image, options.use_nir ? BandLayout::rgbn : BandLayout::automatic);
    const std::vector<cv::Mat> planes = feature_planes(b, options.use_nir);
    std::vector<std::uint32_t> pixels[2];
    for (std::size_t i = 0; i < n; ++i)
      if (b.valid.empty() || b.valid[i]) pixels[im.truth[i] ? 1 : 0].push_back(static_cast<std::uint32_t>(i));
    for (int c = 0; c < 2; ++c) {
      auto& p = pixels[c];
      const std::size_t want =
          std::min(p.size(), static_cast<std::size_t>(std::lround(options.samples_per_class * im.weight)));
      if (counts[0] + counts[1] + want > kMaxTrainingSamples)
        throw InputError(im.image.path, "the training images give more than " + std::to_string(kMaxTrainingSamples) +
                                            " samples: use fewer images or lower weights");
      for (std::size_t k = 0; k < want; ++k) {  // partial Fisher-Yates: `want` distinct pixels
        std::swap(p[k], p[k + rng.below(p.size() - k)]);
        for (const cv::Mat& m : planes) rows.push_back(m.ptr<float>()[p[k]]);
        labels.push_back(c);
      }
      counts[c] += want;
    }
  }
  if (counts[0] < 100 || counts[1] < 100)
    throw InputError("pixel model", "too few training pixels (" + std::to_string(counts[1]) + " vegetation, " +
                                        std::to_string(counts[0]) + " other; 100 of each are needed)");
  const int n = static_cast<int>(labels.size());
  cv::Mat x(n, nf, CV_32F, rows.data());
  cv::Mat y(n, 1, CV_32S, labels.data());
  cv::Mat var_type(1, nf + 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  var_type.at<uchar>(nf) = cv::ml::VAR_CATEGORICAL;
  auto data =
      cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y, cv::noArray(), cv::noArray(), cv::noArray(), var_type);

  CoverageModel model;
  auto& f = model.impl->forest = cv::ml::RTrees::create();
  f->setMaxDepth(options.max_depth);
  f->setMinSampleCount(options.min_samples);
  f->setRegressionAccuracy(0.0f);
  f->setUseSurrogates(false);
  f->setMaxCategories(2);
  f->setCVFolds(0);
  f->setCalculateVarImportance(false);
  f->setActiveVarCount(0);  // sqrt(features)
  f->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, options.trees, 0.0));
  // Bootstrap samples and split candidates come from cv::theRNG.
  cv::theRNG().state = mix64(derive_seed(seed, "pixel forest")) | 1u;
  f->train(data);
  model.impl->use_nir = options.use_nir;
  model.impl->threshold = options.threshold;
  return model;
}

void CoverageModel::save(const std::string& path) const {
  if (impl->onnx) throw UsageError(path, "an ONNX network is not saved as a pixel model");
  if (!impl->forest || !impl->forest->isTrained()) throw WriteError(path, "the pixel model is not trained");
  adapters::write_storage(path, "pixel model", [&](cv::FileStorage& fs) {
    fs << "format" << kFormatName << "version" << kFormatVersion;
    fs << "threshold" << impl->threshold << "use_nir" << static_cast<int>(impl->use_nir);
    fs << "features"
       << "[";
    for (const std::string& name : pixel_feature_names(impl->use_nir)) fs << name;
    fs << "]";
    fs << "forest"
       << "{";
    impl->forest->write(fs);
    fs << "}";
  });
}

CoverageModel CoverageModel::load(const std::string& path) {
  check_input_file(path);  // a FIFO or a device must not reach OpenCV
  CoverageModel model;
  model.impl->path = path;
  if (ends_with_onnx(path)) {
    try {
      model.impl->net = cv::dnn::readNetFromONNX(path);
    } catch (const cv::Exception& e) {
      throw InputError(path, std::string("the ONNX model does not load: ") + e.err);
    }
    if (model.impl->net.empty()) throw InputError(path, "the ONNX model does not load: no layers");
    model.impl->onnx = true;
    return model;
  }
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw InputError(path, "not a pixel model file");
    if (fs["format"].isNone() || !fs["format"].isString() || static_cast<std::string>(fs["format"]) != kFormatName)
      throw InputError(path, "not a pixel model file (no format header)");
    if (static_cast<int>(fs["version"]) != kFormatVersion)
      throw InputError(path, "pixel model format version " + std::to_string(static_cast<int>(fs["version"])) +
                                 " is not " + std::to_string(kFormatVersion));
    model.impl->use_nir = static_cast<int>(fs["use_nir"]) != 0;
    model.impl->threshold = static_cast<double>(fs["threshold"]);
    const std::vector<std::string> expected = pixel_feature_names(model.impl->use_nir);
    const cv::FileNode names = fs["features"];
    if (!names.isSeq() || names.size() != expected.size())
      throw InputError(path, "the model was trained on another feature list");
    for (std::size_t k = 0; k < expected.size(); ++k)
      if (static_cast<std::string>(names[static_cast<int>(k)]) != expected[k])
        throw InputError(path, "the model was trained on another feature list (feature " + std::to_string(k) +
                                   " is not " + expected[k] + ")");
    const cv::FileNode fn = fs["forest"];
    if (!fn.isMap()) throw InputError(path, "the model has no forest");
    model.impl->forest = cv::ml::RTrees::create();
    model.impl->forest->read(fn);
    if (!model.impl->forest->isTrained() || model.impl->forest->getVarCount() != static_cast<int>(expected.size()))
      throw InputError(path, "the forest does not load");
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("the pixel model does not load: ") + e.err);
  }
  if (!(model.impl->threshold > 0.0 && model.impl->threshold < 1.0))
    throw InputError(path, "the threshold must be in (0, 1)");
  return model;
}

CoverageResult classify(const CoverageModel& model, const Raster& raster, const ModelCoverageOptions& options) {
  const CoverageModel::Impl& m = *model.impl;
  if (!m.onnx && !m.forest) throw InputError("pixel model", "the model is not trained");
  CoverageResult r;
  r.width = raster.width;
  r.height = raster.height;
  r.bands_used = resolve_bands(raster, options.bands);
  if (m.use_nir && r.bands_used != BandLayout::rgbn)
    throw InputError(raster.path, "the model needs a NIR band (4 bands read as rgbn)");
  Bands b = split_bands(raster, options.bands);
  if (!raster.no_data.empty()) {  // NaN pixels: no data, as alpha 0
    if (b.valid.empty()) b.valid.assign(raster.no_data.size(), 1);
    for (std::size_t i = 0; i < b.valid.size(); ++i) b.valid[i] = b.valid[i] && !raster.no_data[i];
  }
  const int w = r.width, h = r.height;
  if (m.onnx) {
    r.index.assign(static_cast<std::size_t>(w) * h, 0.0f);
    cv::Mat input;
    cv::min(cv::max(b.rgb, 0.0), 1.0, input);
    const int tile = options.tile_size;
    cv::Mat padded = input;
    if (tile > 0) {
      const int ph = (h + tile - 1) / tile * tile - h, pw = (w + tile - 1) / tile * tile - w;
      cv::copyMakeBorder(input, padded, 0, ph, 0, pw, cv::BORDER_REFLECT_101);
    }
    const int tw = tile > 0 ? tile : w, th = tile > 0 ? tile : h;
    cv::dnn::Net net = m.net;  // shares the weights; forward() is not const
    try {
      for (int y0 = 0; y0 < h; y0 += th)
        for (int x0 = 0; x0 < w; x0 += tw) {
          const cv::Mat part = padded(cv::Rect(x0, y0, tw, th));
          net.setInput(cv::dnn::blobFromImage(part, 1.0, cv::Size(), cv::Scalar(), false, false, CV_32F));
          const cv::Mat out = net.forward();
          network_probability(out, x0, y0, tw, th, w, h, r.index, m.path);
        }
    } catch (const cv::Exception& e) {
      throw InputError(m.path, std::string("the ONNX model does not run on this image: ") + e.err);
    }
    r.threshold = 0.5;
  } else {
    r.index = forest_probability(*m.forest, feature_planes(b, m.use_nir));
    r.threshold = m.threshold;
  }
  const std::size_t n = r.index.size();
  r.mask.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) r.mask[i] = (b.valid.empty() || b.valid[i]) && r.index[i] > r.threshold ? 255 : 0;
  r.vegetation_fraction =
      finish_mask(r.mask, w, h, b.valid, options.open_radius, options.close_radius, options.min_region_area);
  return r;
}

}  // namespace gf::coverage
