// Synthetic training pairs for the learned parameter model (thesis 5.5: the
// regressor is trained on (coverage map, parameters) pairs that the PPMs
// themselves generate; the thesis used 21k).
//
// Pair i of a seed depends only on (seed, i): its random stream is
// gf::Rng(derive_seed(seed, i)). It draws
//   - a lot: a rectangle or an L (a corner cut away), sides 20 m to 150 m,
//     turned by any angle; half of the lots get a rectangular building
//     inside (the building envelope of ppm::Envelope keeps plants off it);
//   - a strategy, uniform over the six of Table 5.2;
//   - positional parameters uniform in sub-ranges of Table 5.1:
//     mu 1-6 m, sigma 0-1 m, tau 0.2-1, beta 1-5 m, kappa 4-20 m,
//     pi 1-5 (integer), omega 5-25 m, psi 0-0.5, eta 0-180 deg,
//     delta 2-10 m, xi 0 (no context);
// then runs the placement engine (ppm::plan_lots + ppm::place_plants, one
// layer of the strategy), renders the plants' sampling disks
// (render_plants) and computes lot_features.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "ppm/params.h"
#include "ppm/site.h"

namespace gf::coverage {

// The parameters the model predicts, in target order.
inline constexpr std::array<ppm::Param, 6> model_params = {ppm::Param::mu,   ppm::Param::sigma, ppm::Param::tau,
                                                           ppm::Param::beta, ppm::Param::kappa, ppm::Param::pi};

// Their training ranges (the sub-ranges drawn below).
inline constexpr std::array<std::array<double, 2>, 6> model_param_ranges = {
    {{1.0, 6.0}, {0.0, 1.0}, {0.2, 1.0}, {1.0, 5.0}, {4.0, 20.0}, {1.0, 5.0}}};

// Whether `strategy` uses model_params[k] (thesis Table 5.2: every strategy
// uses mu, sigma, tau; boundary adds beta; cluster adds kappa and pi).
bool strategy_uses(ppm::Strategy strategy, std::size_t k);

struct SyntheticOptions {
  double pixel = 0.5;      // raster pixel, metres
  double min_side = 20.0;  // lot side range, metres
  double max_side = 150.0;
  // Pairs whose lot got fewer plants are drawn again (lot, strategy and
  // parameters anew, from the next attempt's stream): a raster with no plant
  // or one plant carries no strategy. fit and reconstruct decide such lots
  // by rule (empty; one plant = single) without the model, so the model
  // learns only what it is asked. 0 keeps every pair.
  std::size_t min_plants = 2;
  // Also place each lot again at tau = 1 for SyntheticPair::generated
  // (held-out pairs only need it: train.h's tau bound).
  bool count_generated = false;
};

struct SyntheticLot {
  ppm::Site site;  // one lot (site.lots[0]) and its building, if any
  ppm::Strategy strategy = ppm::Strategy::random;
  ppm::Params params;  // every parameter the lot was planted with
};

struct SyntheticPair {
  ppm::Strategy strategy = ppm::Strategy::random;
  std::array<double, 6> target{};  // values of model_params
  std::vector<double> features;    // lot_features
  std::size_t plants = 0;
  // The plants the engine placed before tau thinned them (the same lot
  // placed again with tau = 1: thinning draws come after placement). Known
  // only here, not from the raster: tau_bound_r2 in train.h uses it. 0
  // unless SyntheticOptions::count_generated.
  std::size_t generated = 0;
};

// The lot, strategy and parameters of pair `index` (no placement yet).
// `attempt` > 0 gives the redraws used for min_plants.
SyntheticLot synthetic_lot(std::uint64_t seed, std::size_t index, const SyntheticOptions& options = {},
                           std::uint32_t attempt = 0);

// One pair, computed in full.
SyntheticPair synthetic_pair(std::uint64_t seed, std::size_t index, const SyntheticOptions& options = {});

// Pairs first .. first + count - 1 of `seed`, in parallel (TBB); the result
// does not depend on the thread count.
std::vector<SyntheticPair> synthetic_pairs(std::uint64_t seed, std::size_t first, std::size_t count,
                                           const SyntheticOptions& options, Progress& progress);

}  // namespace gf::coverage
