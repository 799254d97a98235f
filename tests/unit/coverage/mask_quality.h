// Coverage quality over a set of labelled images: mean and pooled IoU and
// vegetation-fraction errors, as the quality tests report them.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "coverage/coverage_map.h"

namespace gf_test {

struct Quality {
  double mean_iou = 0, pooled_iou = 0, mean_abs_fraction_error = 0, mean_fraction_error = 0;
};

class QualityAccumulator {
 public:
  // Adds one image; returns its score.
  gf::coverage::MaskScore add(const std::vector<std::uint8_t>& mask, const std::vector<std::uint8_t>& truth) {
    const gf::coverage::MaskScore s = gf::coverage::score_mask(mask, truth);
    q_.mean_iou += s.iou;
    q_.mean_abs_fraction_error += std::fabs(s.fraction_error());
    q_.mean_fraction_error += s.fraction_error();
    for (std::size_t i = 0; i < mask.size(); ++i) {
      inter_ += mask[i] && truth[i];
      union_ += mask[i] || truth[i];
    }
    ++n_;
    return s;
  }
  Quality result() const {
    Quality q = q_;
    const double n = static_cast<double>(n_);
    q.mean_iou /= n;
    q.mean_abs_fraction_error /= n;
    q.mean_fraction_error /= n;
    q.pooled_iou = union_ > 0 ? inter_ / union_ : 1.0;
    return q;
  }

 private:
  Quality q_;
  double inter_ = 0, union_ = 0;
  std::size_t n_ = 0;
};

}  // namespace gf_test
