#include "coverage/train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "core/error.h"
#include "coverage/lot_features.h"

namespace gf::coverage {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// 1 - SS_res / SS_tot.
double r_squared(const std::vector<double>& truth, const std::vector<double>& predicted) {
  if (truth.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double m = 0;
  for (double t : truth) m += t;
  m /= static_cast<double>(truth.size());
  double res = 0, tot = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    res += (truth[i] - predicted[i]) * (truth[i] - predicted[i]);
    tot += (truth[i] - m) * (truth[i] - m);
  }
  return tot > 0 ? 1.0 - res / tot : std::numeric_limits<double>::quiet_NaN();
}

// E[tau | k of n samples kept], tau uniform on [lo, hi], by quadrature.
double tau_posterior_mean(std::size_t k, std::size_t n, double lo, double hi) {
  constexpr int steps = 400;
  double num = 0, den = 0, top = -std::numeric_limits<double>::infinity();
  std::vector<double> logw(steps + 1);
  for (int j = 0; j <= steps; ++j) {
    const double t = std::min(lo + (hi - lo) * j / steps, 1.0 - 1e-12);
    logw[static_cast<std::size_t>(j)] =
        static_cast<double>(k) * std::log(t) + static_cast<double>(n - k) * std::log1p(-t);
    top = std::max(top, logw[static_cast<std::size_t>(j)]);
  }
  for (int j = 0; j <= steps; ++j) {
    const double w = std::exp(logw[static_cast<std::size_t>(j)] - top);
    num += (lo + (hi - lo) * j / steps) * w;
    den += w;
  }
  return num / den;
}

}  // namespace

TrainReport evaluate_param_model(const ParamModel& model, const std::vector<SyntheticPair>& test) {
  TrainReport report;
  report.test_pairs = test.size();
  std::vector<std::vector<double>> features;
  for (const SyntheticPair& p : test) features.push_back(p.features);
  const std::vector<ParamPrediction> predicted = model.predict(features);
  std::size_t right = 0;
  for (std::size_t i = 0; i < test.size(); ++i) {
    const auto t = static_cast<std::size_t>(test[i].strategy), p = static_cast<std::size_t>(predicted[i].strategy);
    ++report.confusion[t][p];
    right += t == p;
  }
  report.accuracy = test.empty() ? 0.0 : static_cast<double>(right) / static_cast<double>(test.size());
  std::size_t multi = 0, multi_right = 0;
  for (std::size_t i = 0; i < test.size(); ++i)
    if (test[i].plants >= 2) ++multi, multi_right += test[i].strategy == predicted[i].strategy;
  report.multi_pairs = multi;
  report.accuracy_multi = multi ? static_cast<double>(multi_right) / static_cast<double>(multi) : 0.0;
  for (std::size_t k = 0; k < model_params.size(); ++k) {
    std::vector<double> truth, guess, mt, mg;
    std::array<std::vector<double>, ppm::strategy_count> st, sg;
    for (std::size_t i = 0; i < test.size(); ++i) {
      if (!strategy_uses(test[i].strategy, k)) continue;
      truth.push_back(test[i].target[k]);
      guess.push_back(predicted[i].value[k]);
      st[static_cast<std::size_t>(test[i].strategy)].push_back(test[i].target[k]);
      sg[static_cast<std::size_t>(test[i].strategy)].push_back(predicted[i].value[k]);
      if (test[i].plants >= 2) mt.push_back(test[i].target[k]), mg.push_back(predicted[i].value[k]);
    }
    report.r2_multi[k] = r_squared(mt, mg);
    report.r2[k] = r_squared(truth, guess);
    report.r2_pairs[k] = truth.size();
    for (std::size_t s = 0; s < ppm::strategy_count; ++s) report.r2_by_strategy[s][k] = r_squared(st[s], sg[s]);
  }
  {
    const std::size_t k = 2;  // tau
    std::vector<double> truth, bound;
    std::array<std::vector<double>, ppm::strategy_count> st, sb;
    for (const SyntheticPair& p : test) {
      const double b = tau_posterior_mean(p.plants, std::max(p.generated, p.plants), model_param_ranges[k][0],
                                          model_param_ranges[k][1]);
      truth.push_back(p.target[k]), bound.push_back(b);
      st[static_cast<std::size_t>(p.strategy)].push_back(p.target[k]);
      sb[static_cast<std::size_t>(p.strategy)].push_back(b);
    }
    report.tau_bound_r2 = r_squared(truth, bound);
    for (std::size_t s = 0; s < ppm::strategy_count; ++s) report.tau_bound_r2_by_strategy[s] = r_squared(st[s], sb[s]);
  }
  return report;
}

TrainReport train_param_model(const TrainOptions& options, Progress& progress, ParamModel& model) {
  if (options.test_seed == options.seed)
    throw UsageError("train", "the held-out seed must differ from the training seed");
  if (options.pairs < 12) throw UsageError("train", "at least 12 training pairs are needed");
  SyntheticOptions synthetic;
  synthetic.pixel = options.pixel;

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SyntheticPair> train = synthetic_pairs(options.seed, 0, options.pairs, synthetic, progress);
  SyntheticOptions held_out = synthetic;
  held_out.count_generated = true;  // for the tau bound
  const std::vector<SyntheticPair> test = synthetic_pairs(options.test_seed, 0, options.test_pairs, held_out, progress);
  const double generate = seconds_since(t0);

  std::vector<std::vector<double>> features;
  std::vector<std::array<double, 6>> targets;
  std::vector<ppm::Strategy> strategies;
  for (const SyntheticPair& p : train) {
    features.push_back(p.features);
    targets.push_back(p.target);
    strategies.push_back(p.strategy);
  }
  const auto t1 = std::chrono::steady_clock::now();
  progress.begin("train", 1);
  model.train(features, targets, strategies, options.seed, options.model);
  progress.finish();
  const double training = seconds_since(t1);

  TrainReport report = test.empty() ? TrainReport{} : evaluate_param_model(model, test);
  report.train_pairs = train.size();
  report.test_pairs = test.size();
  report.generate_seconds = generate;
  report.train_seconds = training;
  if (!options.model_path.empty()) {
    model.save(options.model_path);
    report.model_bytes = std::filesystem::file_size(options.model_path);
  }
  return report;
}

TrainReport train_param_model(const TrainOptions& options, Progress& progress) {
  ParamModel model;
  return train_param_model(options, progress, model);
}

InferredLot infer_lot(const ParamModel& model, const ppm::Lot& lot, const LotRaster& raster) {
  InferredLot out;
  out.features = lot_features(lot, raster);
  out.prediction = model.predict(out.features);
  out.layer.strategy = out.prediction.strategy;
  for (std::size_t k = 0; k < model_params.size(); ++k) {
    if (!out.prediction.used[k]) continue;
    double v = out.prediction.value[k];
    if (model_params[k] == ppm::Param::pi) v = std::round(v);
    out.layer.patch[model_params[k]] = v;
  }
  return out;
}

}  // namespace gf::coverage
