// The learned stage 2 of thesis 5.5: from a lot's coverage features
// (lot_features.h) to its placement strategy and positional parameters
// (mu, sigma, tau, beta, kappa, pi; synthetic.h's model_params order).
//
// A random-forest classifier predicts the strategy (the thesis left this as
// future work); one random-forest regressor per parameter predicts its value.
// A regressor is trained only on the pairs whose strategy uses its parameter
// (Table 5.2) and sees the strategy as six extra one-hot inputs; at
// prediction it is given the predicted strategy. Values are clamped to the
// training ranges of synthetic.h.
//
// Implemented over OpenCV ml (cv::ml::RTrees) in adapters/opencv_param_model.cpp.
// Training is reproducible: the same inputs and seed give the same model.
// The file is one cv::FileStorage document (.yml, .yml.gz, .json, ...:
// FileStorage picks the format from the name; .gz compresses) holding a
// format version, the feature names, and every forest under its own node.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ppm/params.h"

namespace gf::coverage {

struct ParamModelOptions {
  int classifier_trees = 40;  // forest sizes (they and min_samples set the file size:
  int classifier_depth = 14;  // about 4 MB gzipped for 20k pairs)
  int regressor_trees = 25;
  int regressor_depth = 12;
  int min_samples = 30;  // a node with fewer samples is not split
};

struct ParamPrediction {
  ppm::Strategy strategy = ppm::Strategy::random;
  std::array<double, ppm::strategy_count> probability{};  // vote shares per strategy (enum order), sum 1
  std::array<double, 6> value{};                          // mu, sigma, tau, beta, kappa, pi
  std::array<bool, 6> used{};                             // whether the predicted strategy uses each value (Table 5.2)
  double operator[](ppm::Param p) const;                  // one of the six; throws std::out_of_range otherwise
};

class ParamModel {
 public:
  ParamModel();
  ~ParamModel();
  ParamModel(ParamModel&&) noexcept;
  ParamModel& operator=(ParamModel&&) noexcept;

  // features: one lot_features vector per pair; targets in model_params
  // order; strategies per pair. Throws InputError for inconsistent sizes or
  // fewer than 12 pairs.
  void train(const std::vector<std::vector<double>>& features, const std::vector<std::array<double, 6>>& targets,
             const std::vector<ppm::Strategy>& strategies, std::uint64_t seed, const ParamModelOptions& options = {});

  bool trained() const;

  // Throws InputError when untrained or the vector has the wrong length.
  ParamPrediction predict(const std::vector<double>& features) const;
  std::vector<ParamPrediction> predict(const std::vector<std::vector<double>>& features) const;

  // Writes atomically (temporary name, then rename); WriteError on failure.
  void save(const std::string& path) const;
  // InputError naming the path for a file that is missing, does not parse,
  // has another format version or feature list, or lacks a forest.
  static ParamModel load(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gf::coverage
