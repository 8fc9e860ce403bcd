// The P-step's proximal map of ASO's regulariser norms (private header): for one row W (1 x 3),
// argmin_P phi(|P|) + r/2 |P - W|^2, with phi(t) = t (L1, the paper), t^2 / 2 (quadratic) or
// Huber's H_delta(t) = t^2 / 2 delta below delta, t - delta / 2 above. phi is radial, so P lies
// along W: L1 shrinks |W| by 1/r (0 below); quadratic scales by r / (r + 1); Huber scales by
// r delta / (r delta + 1) up to |W| = delta + 1/r and shrinks above (the two meet at |P| = delta).
#pragma once

#include <Eigen/Core>

#include "meshdenoise/aso.h"

namespace meshdenoise::detail {

class ProximalMap {
 public:
  ProximalMap(RegularizerNorm norm, double r, double huber_delta)
      : norm_(norm), r_(r), quadratic_scale_(r / (r + 1.0)), threshold_(1.0 / r),
        huber_knee_(huber_delta + 1.0 / r), huber_scale_(r * huber_delta / (r * huber_delta + 1.0)) {}

  Eigen::RowVector3d operator()(const Eigen::RowVector3d& W) const {
    if (norm_ == RegularizerNorm::Quadratic) return quadratic_scale_ * W;
    const double len = W.norm();
    if (norm_ == RegularizerNorm::Huber && len <= huber_knee_) return huber_scale_ * W;
    return len > threshold_ ? Eigen::RowVector3d((1.0 - 1.0 / (r_ * len)) * W)
                            : Eigen::RowVector3d::Zero();
  }

 private:
  RegularizerNorm norm_;
  double r_, quadratic_scale_, threshold_, huber_knee_, huber_scale_;
};

}  // namespace meshdenoise::detail
