// What the sparse-spectrum GP's tests share: a smooth 3 -> 2 stream with noise and a small model.
#pragma once

#include <alm/ssgp.hpp>

#include <Eigen/Core>

#include <cmath>
#include <random>

namespace {

// A smooth 3 -> 2 function with noise.
struct Stream {
  std::mt19937_64 rng{7};
  std::normal_distribution<double> noise{0.0, 0.05};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  Eigen::VectorXd x() {
    Eigen::VectorXd v(3);
    for (int i = 0; i < 3; ++i) v[i] = u(rng);
    return v;
  }
  static Eigen::VectorXd f(const Eigen::VectorXd& x) {
    Eigen::VectorXd y(2);
    y[0] = 3.0 * std::sin(2.0 * x[0]) + x[1] * x[2] + 10.0;
    y[1] = std::exp(-(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])) - 0.5 * x[2];  // (squaredNorm: a false -Warray-bounds in GCC 12)
    return y;
  }
  Eigen::VectorXd y(const Eigen::VectorXd& x) {
    Eigen::VectorXd v = f(x);
    for (int i = 0; i < 2; ++i) v[i] += noise(rng);
    return v;
  }
};

// n samples of the stream into the model.
[[maybe_unused]] void feed(alm::ssgp::Model& model, Stream& s, int n) {
  for (int t = 0; t < n; ++t) {
    const auto x = s.x();
    model.update(x, s.y(x));
  }
}

alm::ssgp::Params small(double lambda = 1.0) {
  alm::ssgp::Params p;
  p.n_in = 3;
  p.n_out = 2;
  p.features = 60;
  p.init_samples = 25;
  p.noise_std = 0.2;
  p.signal_std = 1.3;
  p.lambda = lambda;
  p.seed = 11;
  p.fit_hyper = false;  // the exact comparisons use the parameters as given
  return p;
}

}  // namespace
