// Training and use of the learned parameter model (thesis 5.5, stage 2):
// generate synthetic pairs (synthetic.h), train ParamModel, measure it on
// held-out pairs of another seed, write it; and infer one lot's strategy and
// parameters from its coverage raster.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/progress.h"
#include "coverage/lot_raster.h"
#include "coverage/param_model.h"
#include "coverage/synthetic.h"
#include "ppm/params.h"
#include "ppm/site.h"

namespace gf::coverage {

struct TrainOptions {
  std::uint64_t seed = 1;         // training pairs and forests
  std::size_t pairs = 20000;      // training pairs (the thesis used 21k)
  std::size_t test_pairs = 2000;  // held-out pairs
  std::uint64_t test_seed = 2;    // held-out pairs come from this seed (must differ from seed)
  std::string model_path;         // where to write the model ("" = do not write)
  double pixel = 0.5;             // raster pixel, metres
  ParamModelOptions model;        // forest sizes
};

struct TrainReport {
  std::size_t train_pairs = 0, test_pairs = 0;
  // Coefficient of determination per model_params entry over the held-out
  // pairs whose (true) strategy uses it (Table 5.2), with the model's own
  // strategy prediction feeding the regressors; r2_pairs counts them.
  std::array<double, 6> r2{};
  std::array<std::size_t, 6> r2_pairs{};
  // The same per true strategy (NaN where a strategy does not use a parameter or has < 2 pairs).
  std::array<std::array<double, 6>, ppm::strategy_count> r2_by_strategy{};
  double accuracy = 0.0;  // share of held-out pairs whose strategy is predicted right
  // The same over the held-out pairs with at least two plants: a raster with
  // no plant or one plant looks the same whichever strategy made it (single;
  // equidistant on a square lot; one small cluster; tau thinning), so these
  // figures show what the features can tell apart.
  std::size_t multi_pairs = 0;
  std::array<double, 6> r2_multi{};
  double accuracy_multi = 0.0;
  std::array<std::array<std::size_t, ppm::strategy_count>, ppm::strategy_count> confusion{};  // [true][predicted]
  // What any estimator of tau could reach: the R^2 of the posterior mean of
  // tau (uniform prior on its training range) given the kept and generated
  // plant counts (SyntheticPair::generated), which no raster shows. tau thins
  // the samples at random, so a lot of few samples cannot tell its tau
  // precisely; pooled and per true strategy (NaN as in r2_by_strategy).
  double tau_bound_r2 = 0.0;
  std::array<double, ppm::strategy_count> tau_bound_r2_by_strategy{};
  double generate_seconds = 0.0, train_seconds = 0.0;
  std::uintmax_t model_bytes = 0;  // size of the written file (0 when not written)
};

// Measures `model` on `test` pairs (no training). tau_bound_r2 needs pairs
// made with SyntheticOptions::count_generated.
TrainReport evaluate_param_model(const ParamModel& model, const std::vector<SyntheticPair>& test);

// Generates, trains, evaluates and (with model_path) writes. Throws
// UsageError when test_seed == seed or pairs < 12, WriteError when the model
// cannot be written.
TrainReport train_param_model(const TrainOptions& options, Progress& progress);
// The same, also handing back the trained model.
TrainReport train_param_model(const TrainOptions& options, Progress& progress, ParamModel& model);

struct InferredLot {
  ParamPrediction prediction;
  ppm::Layer layer;              // the predicted strategy with the parameters it uses (pi rounded)
  std::vector<double> features;  // lot_features of the raster
};

// Strategy and parameters of one lot from its raster (render_plants,
// render_points for a tree inventory, or stencil for a coverage map); the
// lot gives the medial axis the features need.
InferredLot infer_lot(const ParamModel& model, const ppm::Lot& lot, const LotRaster& raster);

}  // namespace gf::coverage
