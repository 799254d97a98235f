// The parameters of a procedural placement model (thesis Table 5.1) and the
// placement strategies (Table 5.2), by the thesis names.
//
// Positional: mu, sigma (plant envelope radius ~ N(mu, sigma), metres; sigma
// is used as the standard deviation), tau (density, share of samples kept),
// beta (boundary band width, m), kappa (cluster radius, m), pi (max clusters),
// omega (lattice cell, m), psi (lattice jitter, share of omega), eta (lattice
// orientation, degrees), delta (equidistant spacing, m), xi (context radius, m).
// Structural: alpha (max age, years), rho (tree share), theta (share of the
// dominant species), gamma (pruning factor), lambda (number of species).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gf::ppm {

enum class Param { mu, sigma, tau, beta, kappa, pi, omega, psi, eta, delta, xi, alpha, rho, theta, gamma, lambda };
inline constexpr std::size_t param_count = 16;

struct ParamInfo {
  const char* name;
  double lo, hi;  // Table 5.1 range, inclusive
  bool integer;
  const char* unit;
  const char* meaning;
};

const ParamInfo& param_info(Param p);
std::optional<Param> param_from_name(std::string_view name);
inline const std::array<Param, param_count>& all_params() {
  static const std::array<Param, param_count> all = {
      Param::mu,  Param::sigma, Param::tau, Param::beta,  Param::kappa, Param::pi,    Param::omega, Param::psi,
      Param::eta, Param::delta, Param::xi,  Param::alpha, Param::rho,   Param::theta, Param::gamma, Param::lambda};
  return all;
}

// A complete parameter set.
struct Params {
  std::array<double, param_count> value{};
  double& operator[](Param p) { return value[static_cast<std::size_t>(p)]; }
  double operator[](Param p) const { return value[static_cast<std::size_t>(p)]; }
};

// A partial set: what a preset, a lot or a --set changes.
struct ParamPatch {
  std::array<std::optional<double>, param_count> value{};
  std::optional<double>& operator[](Param p) { return value[static_cast<std::size_t>(p)]; }
  const std::optional<double>& operator[](Param p) const { return value[static_cast<std::size_t>(p)]; }
  void apply_to(Params& params) const;
  void merge(const ParamPatch& over);  // `over` wins
  bool empty() const;
};

// Checks `value` against the Table 5.1 range of `p`; returns "" or the reason.
std::string param_range_problem(Param p, double value);

enum class Strategy { random, boundary, cluster, equidistant, single, regular };
inline constexpr std::size_t strategy_count = 6;
const char* strategy_name(Strategy s);
std::optional<Strategy> strategy_from_name(std::string_view name);

// One layer of a lot's planting: a strategy and the parameters that differ
// for this layer from the lot's (e.g. tau of the inner random layer).
struct Layer {
  Strategy strategy = Strategy::random;
  ParamPatch patch;
};

// Clearances of the building envelope (thesis 5.4.3, Fig. 5.9), metres.
struct Envelope {
  double walls = 2.0;     // no plant closer than this to any wall
  double doors = 6.0;     // nor to a door
  double windows = 3.0;   // nor to a window
  double lot_edge = 0.0;  // nor to the lot's own edge (e.g. half a road where lots are street blocks)
};

}  // namespace gf::ppm
