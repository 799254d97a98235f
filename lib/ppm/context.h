// Context-sensitive parameters (thesis 5.4.5, eq. 5.4): each lot's
// parameters become the Gaussian-weighted mean of the parameters of the lots
// whose centres lie within its context radius xi (itself included):
//   V~_L = sum_K w(d(L, K)) V_K / sum_K w(d(L, K)),  w(d) = exp(-d^2 / (2 s^2)), s = xi / 2.
// The weights are normalised so values stay inside their ranges. The result
// goes to a separate array (independent of lot order, parallel safe); sums
// run in the order of lot ids so that file order cannot change the bits.
// xi itself is not smoothed; eta is averaged as an axis (mod 180 degrees);
// a lot with xi = 0 keeps its parameters.
#pragma once

#include <string>
#include <vector>

#include "geo/polygon.h"
#include "ppm/params.h"

namespace gf::ppm {

std::vector<Params> smooth_context(const std::vector<geo::Vec2>& centres, const std::vector<Params>& params,
                                   const std::vector<std::string>& ids);

}  // namespace gf::ppm
