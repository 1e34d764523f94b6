// alm::ssgp's hyper-parameter fit: what the marginal likelihood finds (the noise, an irrelevant
// input) and what the floors keep it from (a length scale shorter than the task can use).
#include <alm/ssgp.hpp>

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

// The marginal-likelihood fit at the start finds the noise level and the relevance of the inputs:
// y = sin(3 x0) + noise 0.1, x1 irrelevant. With fit_hyper off, sn stays as given.
TEST(Ssgp, TheHyperParameterFitFindsTheNoiseAndTheIrrelevantInput) {
  alm::ssgp::Params p;
  p.n_in = 2;
  p.features = 200;
  p.init_samples = 200;
  p.noise_std = 0.5;  // a poor start
  alm::ssgp::Model model(p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector2d x(u(rng), u(rng));
    model.update(x, Eigen::VectorXd::Constant(1, std::sin(3 * x[0]) + noise(rng)));
  }
  ASSERT_TRUE(model.started());
  const double sn = model.noise_std() * model.output_scale()[0];  // in the outputs' units
  EXPECT_GT(sn, 0.07);
  EXPECT_LT(sn, 0.14);
  const auto ell = model.length_scales();
  EXPECT_GT(ell[1], 3 * ell[0]) << ell[0] << " " << ell[1];  // the irrelevant input is made wide
  p.fit_hyper = false;
  alm::ssgp::Model fixed(p);
  for (int t = 0; t < 200; ++t) fixed.update(Eigen::Vector2d(0.1 * t / 200.0, 0.0), Eigen::VectorXd::Constant(1, 1.0 * t));
  EXPECT_EQ(fixed.noise_std(), 0.5);
}

// A joint the movement hardly moves, nudged by the part of the output the other inputs do not
// explain (as the high-gain PID's corrections nudge a light wrist): its spread is 1e-4, the
// exact GP's likelihood then prefers a length scale of about that size, and the model tells
// samples apart by it; a hair away (2e-3, where a new movement holds the joint) its prediction
// is hardly better than the mean. With length_scale_min the same fit cannot go there, and the model
// predicts what the smooth inputs explain.
TEST(Ssgp, AnInputThatBarelyMovesCannotTellSamplesApartBelowTheFloor) {
  const int n = 3000;
  std::vector<Eigen::VectorXd> xs, ys;
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k, g = 0.5 * (std::sin(37 * t) > 0 ? 1 : -1);
    xs.push_back(Eigen::Vector3d(std::sin(0.7 * t), std::cos(0.45 * t), 1e-4 * g + 1e-6 * std::sin(91 * t)));
    ys.push_back(Eigen::VectorXd::Constant(1, std::sin(2 * xs.back()[0]) + xs.back()[1] * xs.back()[1] + g));
  }
  auto nmse_away = [&](const alm::ssgp::Params& p, alm::ssgp::Model* out = nullptr) {
    alm::ssgp::Model m(p);
    for (int k = 0; k < n; ++k) m.update(xs[static_cast<std::size_t>(k)], ys[static_cast<std::size_t>(k)]);
    double se = 0, sum = 0, sum2 = 0;
    const int tests = 500;
    for (int k = 0; k < tests; ++k) {
      const double t = 0.01 * k;
      const Eigen::Vector3d x(std::sin(0.7 * t + 1.3), std::cos(0.45 * t + 0.4), 2e-3);
      const double y = std::sin(2 * x[0]) + x[1] * x[1];
      se += std::pow(m.predict(x).y[0] - y, 2);
      sum += y;
      sum2 += y * y;
    }
    if (out) *out = m;
    return se / tests / (sum2 / tests - std::pow(sum / tests, 2));
  };
  alm::ssgp::Params p;
  p.n_in = 3;
  p.features = 200;
  p.refit_until = 0;  // one fit, on the first 100 samples
  alm::ssgp::Model plain(p), floored(p);
  const double before = nmse_away(p, &plain);
  p.length_scale_min = {0.1, 0.1, 0.1};
  const double after = nmse_away(p, &floored);
  std::printf("ssgp: nMSE a hair away %.3f (length scale %.2g), with the floor %.3f (%.2g)\n", before, plain.length_scales()[2], after,
              floored.length_scales()[2]);
  EXPECT_LT(plain.length_scales()[2], 1e-3);
  EXPECT_GT(before, 0.5);
  for (double l : floored.length_scales()) EXPECT_GE(l, 0.1);
  EXPECT_LT(after, 0.3);
}

}  // namespace
