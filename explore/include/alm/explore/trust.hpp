// alm/explore/trust.hpp — the trust rule: when the controller may act on its learned model.
//
// Thesis section 4.1: the model is trusted at a state where its confidence bound is below the
// threshold theta. ALM's rule, used by every strategy (through the experiment's Context), the
// real-time loop and the live view:
//
//     trusted  <=>  every output's bound is finite  and  k * conf_i < theta for every output i,
//
// with k = 1 where the bound compared is the one-sigma bound (confidence = "sigma") and k = 2
// where it is the interval's width (confidence = "interval", the band +- sigma). The comparison
// is strict: a bound exactly at theta is not trusted.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace alm::explore {

/// What is compared with theta.
struct TrustRule {
  double theta = 2.0;     ///< N or N m
  bool interval = false;  ///< compare the width 2 sigma (true) or sigma (false)

  /// The factor k of conf: 2 for the interval's width, 1 for sigma.
  double factor() const { return interval ? 2.0 : 1.0; }
  /// Whether one output's bound passes: finite and k conf < theta.
  bool passes(double conf) const { return std::isfinite(conf) && factor() * conf < theta; }
  /// Whether the model is trusted: every output passes.
  bool trusted(const Eigen::VectorXd& conf) const {
    for (Eigen::Index i = 0; i < conf.size(); ++i)
      if (!passes(conf[i])) return false;
    return true;
  }
};

}  // namespace alm::explore
