// The small learners learn_test and async_learner_test share: a two-input LWPR on the cross-like
// target, and a small SSGP of the same shape.
#pragma once

#include <alm/lwpr.hpp>
#include <alm/ssgp.hpp>

#include <algorithm>
#include <cmath>

namespace alm::test {

inline alm::lwpr::Params params() {
  alm::lwpr::Params p(2, 1);
  p.init_D = Eigen::MatrixXd::Identity(2, 2) * 25.0;
  p.init_alpha = Eigen::MatrixXd::Constant(2, 2, 100.0);
  return p;
}

inline double target(double a, double b) { return std::max({std::exp(-10 * a * a), std::exp(-50 * b * b), 1.25 * std::exp(-5 * (a * a + b * b))}); }

/// Two inputs, one output, `features` basis functions, fitted at 50 samples and refitted until 200.
inline alm::ssgp::Params small_ssgp(int features) {
  alm::ssgp::Params p;
  p.n_in = 2;
  p.n_out = 1;
  p.features = features;
  p.init_samples = 50;
  p.refit_until = 200;
  return p;
}

}  // namespace alm::test
