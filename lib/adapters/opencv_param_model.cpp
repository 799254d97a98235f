// ParamModel over OpenCV's random trees (coverage/param_model.h).
#include "coverage/param_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "adapters/opencv_storage.h"
#include "core/error.h"
#include "core/output.h"
#include "core/rng.h"
#include "coverage/lot_features.h"
#include "coverage/synthetic.h"

namespace gf::coverage {

namespace {

constexpr int kFormatVersion = 1;
constexpr const char* kFormatName = "gestalt-forest ppm parameter model";
constexpr std::array<const char*, 6> kRegressorNodes = {"mu", "sigma", "tau", "beta", "kappa", "pi"};
constexpr int kInputs = static_cast<int>(lot_feature_count + ppm::strategy_count);

constexpr int kFeatures = static_cast<int>(lot_feature_count);

// The classifier's inputs: the features.
void fill_features(float* row, const std::vector<double>& features) {
  for (std::size_t k = 0; k < lot_feature_count; ++k) row[k] = static_cast<float>(features[k]);
}
// A regressor's inputs: the features, then the strategy one-hot.
void fill_row(float* row, const std::vector<double>& features, int strategy) {
  fill_features(row, features);
  for (std::size_t s = 0; s < ppm::strategy_count; ++s)
    row[lot_feature_count + s] = static_cast<int>(s) == strategy ? 1.0f : 0.0f;
}

cv::Ptr<cv::ml::RTrees> make_forest(int trees, int depth, int min_samples, int active_vars) {
  cv::Ptr<cv::ml::RTrees> f = cv::ml::RTrees::create();
  f->setMaxDepth(depth);
  f->setMinSampleCount(min_samples);
  f->setRegressionAccuracy(0.0f);
  f->setUseSurrogates(false);
  f->setMaxCategories(ppm::strategy_count);
  f->setCVFolds(0);
  f->setCalculateVarImportance(false);
  f->setActiveVarCount(active_vars);
  f->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, trees, 0.0));
  return f;
}

}  // namespace

struct ParamModel::Impl {
  cv::Ptr<cv::ml::RTrees> classifier;
  std::array<cv::Ptr<cv::ml::RTrees>, 6> regressors;
};

double ParamPrediction::operator[](ppm::Param p) const {
  for (std::size_t k = 0; k < model_params.size(); ++k)
    if (model_params[k] == p) return value[k];
  throw std::out_of_range("ParamPrediction: not a predicted parameter");
}

ParamModel::ParamModel() : impl_(std::make_unique<Impl>()) {}
ParamModel::~ParamModel() = default;
ParamModel::ParamModel(ParamModel&&) noexcept = default;
ParamModel& ParamModel::operator=(ParamModel&&) noexcept = default;

bool ParamModel::trained() const {
  if (!impl_->classifier || !impl_->classifier->isTrained()) return false;
  for (const auto& r : impl_->regressors)
    if (!r || !r->isTrained()) return false;
  return true;
}

void ParamModel::train(const std::vector<std::vector<double>>& features,
                       const std::vector<std::array<double, 6>>& targets, const std::vector<ppm::Strategy>& strategies,
                       std::uint64_t seed, const ParamModelOptions& options) {
  const std::size_t n = features.size();
  if (targets.size() != n || strategies.size() != n)
    throw InputError("parameter model", "features, targets and strategies differ in length");
  if (n < 12) throw InputError("parameter model", "at least 12 training pairs are needed");
  for (const auto& f : features)
    if (f.size() != lot_feature_count) throw InputError("parameter model", "a feature vector has the wrong length");

  // Random trees draw their bootstrap samples and split variables from
  // cv::RNG; seeding it per forest makes each forest depend on the seed only.
  const auto seed_rng = [&](std::uint64_t salt) { cv::theRNG().state = mix64(seed ^ mix64(salt + 1)) | 1u; };

  {
    cv::Mat x(static_cast<int>(n), kFeatures, CV_32F);
    cv::Mat labels(static_cast<int>(n), 1, CV_32S);
    for (std::size_t i = 0; i < n; ++i) {
      fill_features(x.ptr<float>(static_cast<int>(i)), features[i]);
      labels.at<int>(static_cast<int>(i)) = static_cast<int>(strategies[i]);
    }
    cv::Mat var_type(1, kFeatures + 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
    var_type.at<uchar>(kFeatures) = cv::ml::VAR_CATEGORICAL;
    auto data =
        cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, labels, cv::noArray(), cv::noArray(), cv::noArray(), var_type);
    impl_->classifier = make_forest(options.classifier_trees, options.classifier_depth, options.min_samples, 0);
    seed_rng(0);
    impl_->classifier->train(data);
  }
  for (std::size_t k = 0; k < model_params.size(); ++k) {
    std::vector<int> rows;
    for (std::size_t i = 0; i < n; ++i)
      if (strategy_uses(strategies[i], k)) rows.push_back(static_cast<int>(i));
    if (rows.size() < 4)
      throw InputError("parameter model", std::string("too few training pairs use ") + kRegressorNodes[k]);
    cv::Mat xs(static_cast<int>(rows.size()), kInputs, CV_32F), ys(static_cast<int>(rows.size()), 1, CV_32F);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      fill_row(xs.ptr<float>(static_cast<int>(r)), features[rows[r]], static_cast<int>(strategies[rows[r]]));
      ys.at<float>(static_cast<int>(r)) = static_cast<float>(targets[rows[r]][k]);
    }
    auto data = cv::ml::TrainData::create(xs, cv::ml::ROW_SAMPLE, ys);
    impl_->regressors[k] =
        make_forest(options.regressor_trees, options.regressor_depth, options.min_samples, std::max(1, kInputs / 3));
    seed_rng(k + 1);
    impl_->regressors[k]->train(data);
  }
}

std::vector<ParamPrediction> ParamModel::predict(const std::vector<std::vector<double>>& features) const {
  if (!trained()) throw InputError("parameter model", "the model is not trained");
  const int n = static_cast<int>(features.size());
  std::vector<ParamPrediction> out(features.size());
  if (n == 0) return out;
  cv::Mat xf(n, kFeatures, CV_32F), x(n, kInputs, CV_32F);
  for (int i = 0; i < n; ++i) {
    if (features[i].size() != lot_feature_count)
      throw InputError("parameter model", "a feature vector has the wrong length");
    fill_features(xf.ptr<float>(i), features[i]);
  }
  // Votes: row 0 holds the class labels, then one row of counts per sample.
  cv::Mat votes;
  impl_->classifier->getVotes(xf, votes, 0);
  for (int i = 0; i < n; ++i) {
    ParamPrediction& p = out[i];
    double total = 0;
    int best = -1, best_votes = -1;
    for (int c = 0; c < votes.cols; ++c) {
      const int label = votes.at<int>(0, c), v = votes.at<int>(i + 1, c);
      if (label < 0 || label >= static_cast<int>(ppm::strategy_count)) continue;
      p.probability[label] = v;
      total += v;
      if (v > best_votes || (v == best_votes && label < best)) best = label, best_votes = v;
    }
    if (total > 0)
      for (double& q : p.probability) q /= total;
    p.strategy = static_cast<ppm::Strategy>(std::max(0, best));
    fill_row(x.ptr<float>(i), features[i], static_cast<int>(p.strategy));
  }
  for (std::size_t k = 0; k < model_params.size(); ++k) {
    cv::Mat y;
    impl_->regressors[k]->predict(x, y);
    for (int i = 0; i < n; ++i) {
      const double v = static_cast<double>(y.at<float>(i));  // a forest of a foreign file may give NaN
      out[i].value[k] = std::isfinite(v) ? std::clamp(v, model_param_ranges[k][0], model_param_ranges[k][1])
                                         : model_param_ranges[k][0];
      out[i].used[k] = strategy_uses(out[i].strategy, k);
    }
  }
  return out;
}

ParamPrediction ParamModel::predict(const std::vector<double>& features) const {
  return predict(std::vector<std::vector<double>>{features})[0];
}

void ParamModel::save(const std::string& path) const {
  if (!trained()) throw WriteError(path, "the parameter model is not trained");
  adapters::write_storage(path, "parameter model", [&](cv::FileStorage& fs) {
    fs << "format" << kFormatName << "version" << kFormatVersion;
    fs << "features"
       << "[";
    for (const char* name : lot_feature_names()) fs << name;
    fs << "]";
    fs << "strategy"
       << "{";
    impl_->classifier->write(fs);
    fs << "}";
    for (std::size_t k = 0; k < model_params.size(); ++k) {
      fs << kRegressorNodes[k] << "{";
      impl_->regressors[k]->write(fs);
      fs << "}";
    }
  });
}

ParamModel ParamModel::load(const std::string& path) {
  check_input_file(path);  // a FIFO or a device must not reach OpenCV
  ParamModel model;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw InputError(path, "not a parameter model file");
    if (fs["format"].isNone() || static_cast<std::string>(fs["format"]) != kFormatName)
      throw InputError(path, "not a parameter model file (no format header)");
    if (static_cast<int>(fs["version"]) != kFormatVersion)
      throw InputError(path, "parameter model format version " + std::to_string(static_cast<int>(fs["version"])) +
                                 " is not " + std::to_string(kFormatVersion));
    const cv::FileNode names = fs["features"];
    if (!names.isSeq() || names.size() != lot_feature_count)
      throw InputError(path, "the model was trained on another feature list");
    for (std::size_t k = 0; k < lot_feature_count; ++k)
      if (static_cast<std::string>(names[static_cast<int>(k)]) != lot_feature_names()[k])
        throw InputError(path, std::string("the model was trained on another feature list (feature ") +
                                   std::to_string(k) + " is not " + lot_feature_names()[k] + ")");
    auto read_forest = [&](const char* node, int inputs) {
      const cv::FileNode fn = fs[node];
      if (!fn.isMap()) throw InputError(path, std::string("the model has no '") + node + "' forest");
      cv::Ptr<cv::ml::RTrees> f = cv::ml::RTrees::create();
      f->read(fn);
      if (!f->isTrained() || f->getVarCount() != inputs)
        throw InputError(path, std::string("the '") + node + "' forest does not load");
      return f;
    };
    model.impl_->classifier = read_forest("strategy", kFeatures);
    for (std::size_t k = 0; k < model_params.size(); ++k)
      model.impl_->regressors[k] = read_forest(kRegressorNodes[k], kInputs);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("the parameter model does not load: ") + e.what());
  }
  return model;
}

}  // namespace gf::coverage
