#include "ppm/params.h"

#include <cmath>
#include <cstdio>

namespace gf::ppm {

namespace {
// Table 5.1. sigma starts at 0, not 0.1: Table 5.3 uses sigma = 0 for the
// regular strategy (Fig. 5.6 g-i), and a fixed radius is a natural request.
const std::array<ParamInfo, param_count> table = {{
    {"mu", 1.0, 10.0, false, "m", "plant envelope mean radius"},
    {"sigma", 0.0, 2.0, false, "m", "plant envelope radius deviation"},
    {"tau", 0.0, 1.0, false, "", "vegetation density (share of samples kept)"},
    {"beta", 0.0, 5.0, false, "m", "boundary band width"},
    {"kappa", 1.0, 20.0, false, "m", "cluster radius"},
    {"pi", 0.0, 5.0, true, "", "maximum number of clusters"},
    {"omega", 5.0, 50.0, false, "m", "regular lattice cell size"},
    {"psi", 0.0, 1.0, false, "", "regular lattice jitter (share of omega)"},
    {"eta", 0.0, 180.0, false, "deg", "regular lattice orientation"},
    {"delta", 0.0, 10.0, false, "m", "equidistant spacing along the medial axis"},
    {"xi", 0.0, 300.0, false, "m", "context radius"},
    {"alpha", 0.0, 100.0, false, "years", "maximum plant age"},
    {"rho", 0.0, 1.0, false, "", "tree share (1 = trees only, 0 = shrubs only)"},
    {"theta", 0.0, 1.0, false, "", "share of the dominant species"},
    {"gamma", 0.0, 1.0, false, "", "pruning factor (1 = unpruned)"},
    {"lambda", 1.0, 10.0, true, "", "number of species"},
}};
const std::array<const char*, strategy_count> strategy_names = {"random",      "boundary", "cluster",
                                                                "equidistant", "single",   "regular"};
}  // namespace

const ParamInfo& param_info(Param p) { return table[static_cast<std::size_t>(p)]; }

std::optional<Param> param_from_name(std::string_view name) {
  for (Param p : all_params())
    if (name == param_info(p).name) return p;
  return std::nullopt;
}

void ParamPatch::apply_to(Params& params) const {
  for (std::size_t i = 0; i < param_count; ++i)
    if (value[i]) params.value[i] = *value[i];
}

void ParamPatch::merge(const ParamPatch& over) {
  for (std::size_t i = 0; i < param_count; ++i)
    if (over.value[i]) value[i] = over.value[i];
}

bool ParamPatch::empty() const {
  for (const auto& v : value)
    if (v) return false;
  return true;
}

std::string param_range_problem(Param p, double value) {
  const ParamInfo& info = param_info(p);
  char buf[200];
  if (!std::isfinite(value)) {
    std::snprintf(buf, sizeof buf, "%s is not a finite number", info.name);
    return buf;
  }
  if (value < info.lo || value > info.hi) {
    std::snprintf(buf, sizeof buf, "%s = %g is outside its range [%g, %g]%s%s", info.name, value, info.lo, info.hi,
                  *info.unit ? " " : "", info.unit);
    return buf;
  }
  if (info.integer && value != std::floor(value)) {
    std::snprintf(buf, sizeof buf, "%s = %g must be a whole number", info.name, value);
    return buf;
  }
  return {};
}

const char* strategy_name(Strategy s) { return strategy_names[static_cast<std::size_t>(s)]; }

std::optional<Strategy> strategy_from_name(std::string_view name) {
  for (std::size_t i = 0; i < strategy_count; ++i)
    if (name == strategy_names[i]) return static_cast<Strategy>(i);
  return std::nullopt;
}

}  // namespace gf::ppm
