// Learned vegetation coverage: a per-pixel classifier trained on labelled
// tiles, or a segmentation network in ONNX format.
//
// Pixel model (OpenCV ml random trees, adapters/opencv_pixel_classifier.cpp):
// every pixel is described by pixel_feature_names(): colour in several spaces
// (RGB, chromaticity, HSV, CIE Lab), the indices ExG / VARI / GLI (and NDVI
// when the model was trained on RGB+NIR), brightness and ExG relative to the
// image's median, and local mean / standard deviation of brightness, ExG and
// Lab a* over Gaussian windows of sigma 2, 5 and 12 pixels, plus smoothed
// gradient magnitude (texture: tree crowns are rough, lawns smooth). Scales
// are in pixels, so a model fits imagery near its training resolution. Two
// models ship, one per labelled set, because their labels disagree (Dubai's
// "Vegetation" includes grass, Zurich's masks are trees only):
// configs/coverage-pixel-dubai.yml.gz (satellite, ~1 m, all vegetation) and
// configs/coverage-pixel-zurich.yml.gz (aerial, 0.5 m, tree canopy); their
// training and held-out lists are configs/coverage-pixel-{train,heldout}-*.txt.
// Training samples pixels per image, balanced between vegetation and the
// rest, reproducibly from a seed. The forest's vote share for vegetation is
// the probability; vegetation where it exceeds the model's threshold, then
// the clean-up of coverage_map (opening, closing, small regions).
//
// ONNX model (OpenCV dnn): input 1x3xHxW float32, channels R, G, B, values
// in [0, 1] (8-bit values / 255, no mean or scale), the image at its native
// size or in tiles of `tile_size` pixels (edges padded by reflection);
// output 1x1xHxW (probability of vegetation) or 1xCxHxW with C >= 2 (class
// scores; channel 1 = vegetation, softmax applied across channels). The
// output must have the input's height and width. Vegetation where the
// probability > 0.5.
//
// Model files: a pixel model is one cv::FileStorage document (.yml, .yml.gz,
// .xml, .json; .gz compresses) with a format name and version node, the
// feature names, the threshold and the forest. A path ending in .onnx is an
// ONNX network; anything else a pixel model. A file that does not load throws
// InputError naming it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coverage/coverage_map.h"
#include "coverage/raster.h"

namespace gf::coverage {

// One labelled training or evaluation image.
struct LabelledImage {
  Raster image;                     // RGB or RGB+NIR (channels as BandLayout::automatic reads them)
  std::vector<std::uint8_t> truth;  // w*h, non-zero = vegetation
  double weight = 1.0;              // multiplies the pixels sampled from this image
};

struct PixelTrainOptions {
  int samples_per_class = 2000;  // per image and class (vegetation / other), times the image's weight;
                                 // fewer when the image has fewer such pixels
  int trees = 30;                // forest size and depth set the file size (~25 kB per tree at depth 12, gzipped)
  int max_depth = 12;
  int min_samples = 8;     // a node with fewer samples is not split
  double threshold = 0.5;  // vote share for vegetation, stored in the model
  bool use_nir = false;    // add NDVI (every training image must then have 4 bands, the 4th NIR)
};

// A trained pixel model or a loaded ONNX network.
class CoverageModel {
 public:
  CoverageModel();
  ~CoverageModel();
  CoverageModel(CoverageModel&&) noexcept;
  CoverageModel& operator=(CoverageModel&&) noexcept;

  // Loads by extension (.onnx: network; else pixel model). Throws InputError
  // naming the path for a missing, unreadable, corrupt or foreign file.
  static CoverageModel load(const std::string& path);
  // Pixel models only: written to a temporary name, then renamed. Throws
  // WriteError when it cannot be written, UsageError for an ONNX network.
  void save(const std::string& path) const;

  bool is_onnx() const;
  bool uses_nir() const;            // pixel model trained with NDVI
  double threshold() const;         // probability above which a pixel is vegetation
  std::string description() const;  // "pixel model, 40 trees" / "ONNX network"

  struct Impl;
  std::unique_ptr<Impl> impl;
};

// Reads a training list: one image per line, "IMAGE MASK [COLOUR] [WEIGHT]",
// whitespace-separated, paths relative to the list's folder, '#' starts a
// comment. MASK is a one-band raster (non-zero = vegetation) unless COLOUR
// "R,G,B" (8-bit) names the vegetation colour of an RGB mask; WEIGHT (a
// number in (0, 100], default 1) multiplies the pixels sampled from the
// image. The images and masks together hold at most `max_pixels` pixels
// (each raster's header is checked before it is decoded; each counts as at
// least kMinCountedPixels, and the list's length is checked against the
// limit before any raster is read). Throws InputError
// naming "list:line" for a malformed line, a colour outside [0, 255], a
// weight that is not finite or out of range, a mask of another size, too
// many pixels, or an unreadable file (the list itself: a regular file of at
// most 16 MB).
// Every raster of the list counts as at least kMinCountedPixels (256 x 256):
// reading and sampling an image costs that much however small it is, so
// that 100,000 lines of tiny tiles are refused before any is read.
inline constexpr double kMaxTrainingWeight = 100.0;
inline constexpr std::uint64_t kMinCountedPixels = 256 * 256;
inline constexpr std::uint64_t kMaxTrainingListBytes = 16u << 20;
std::vector<LabelledImage> read_training_list(const std::string& path, std::uint64_t max_pixels = kMaxRasterPixels);

// The reference mask of `image` from a mask raster: channel 0 non-zero, or,
// when `colour` (8-bit R, G, B) is given, pixels of exactly that colour.
std::vector<std::uint8_t> decode_mask(const Raster& mask, const int* colour);

// The feature names of a pixel model, in order (with or without NDVI).
std::vector<std::string> pixel_feature_names(bool use_nir);

// Trains a pixel model. Reproducible: the same images, options and seed give
// the same model (cv::theRNG is seeded from `seed` before training). Throws
// InputError for empty input, truth of the wrong size, fewer than 100
// samples of either class, more than kMaxTrainingSamples samples in all
// (20 times what the shipped models use), or NIR asked for without 4 bands.
inline constexpr std::size_t kMaxTrainingSamples = 2000000;
CoverageModel train_pixel_classifier(const std::vector<LabelledImage>& images, const PixelTrainOptions& options,
                                     std::uint64_t seed);

struct ModelCoverageOptions {
  BandLayout bands = BandLayout::automatic;                    // rgba: alpha 0 is no data, never vegetation
  int open_radius = 1, close_radius = 1, min_region_area = 0;  // as CoverageOptions
  int tile_size = 0;  // ONNX: run in tiles of this many pixels (0 = the whole image at once)
};

// Coverage of `raster` by the model. CoverageResult::index holds the
// probability of vegetation (w*h, [0, 1]), threshold the model's threshold,
// index_used is meaningless. Throws InputError for wrong band counts, a
// model that needs NIR on an RGB raster, or an ONNX output of the wrong shape.
CoverageResult classify(const CoverageModel& model, const Raster& raster, const ModelCoverageOptions& options);

}  // namespace gf::coverage
