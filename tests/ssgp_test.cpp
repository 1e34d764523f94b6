// alm::ssgp: I-SSGPR against the exact batch posterior on the same features, the variance where
// data arrive, files, and bad input.
#include <alm/ssgp.hpp>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "ssgp_support.hpp"

namespace {

namespace fs = std::filesystem;

// The posterior of Bayesian linear regression on the model's own features (and the sn and
// output standardisation it uses), computed in one go from all samples: prior w ~ N(0, I), noise
// sn^2, sample t weighted lambda^(T - 1 - t) and the prior lambda^T (forgetting scales the
// information before each update). Returns the worst relative differences of the mean and the
// standard deviation from the model's, on the data and beyond it.
std::pair<double, double> batch_difference(const alm::ssgp::Model& model, const std::vector<Eigen::VectorXd>& xs,
                                           const std::vector<Eigen::VectorXd>& ys, Stream& s) {
  const double lambda = model.params().lambda, sn = model.noise_std();
  const Eigen::VectorXd mean = model.output_mean(), scale = model.output_scale();
  const int d = model.params().features, T = static_cast<int>(xs.size()), M = model.n_out();
  Eigen::MatrixXd A = std::pow(lambda, T) * sn * sn * Eigen::MatrixXd::Identity(d, d);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(d, M);
  for (int t = 0; t < T; ++t) {
    const Eigen::VectorXd phi = model.features(xs[static_cast<std::size_t>(t)]);
    const double w = std::pow(lambda, T - 1 - t);
    A += w * phi * phi.transpose();
    b += w * phi * ((ys[static_cast<std::size_t>(t)] - mean).cwiseQuotient(scale)).transpose();
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  const Eigen::MatrixXd weights = llt.solve(b);
  double worst_mean = 0, worst_std = 0;
  for (int k = 0; k < 60; ++k) {
    const Eigen::VectorXd x = k < 30 ? xs[static_cast<std::size_t>(k * (T / 30))] : 1.5 * s.x();  // on the data and beyond it
    const Eigen::VectorXd phi = model.features(x);
    const auto pred = model.predict(x);
    for (int m = 0; m < M; ++m) {
      const double mu = mean[m] + scale[m] * phi.dot(weights.col(m));
      const double sd = scale[m] * sn * std::sqrt(1.0 + phi.dot(llt.solve(phi)));
      worst_mean = std::max(worst_mean, std::abs(pred.y[m] - mu) / (std::abs(mu) + scale[m]));
      worst_std = std::max(worst_std, std::abs(pred.std[m] - sd) / sd);
    }
  }
  return {worst_mean, worst_std};
}

void expect_batch_posterior(double lambda) {
  alm::ssgp::Model model(small(lambda));
  Stream s;
  std::vector<Eigen::VectorXd> xs, ys;
  double worst_before = 0;
  for (int t = 0; t < 400; ++t) {
    xs.push_back(s.x());
    ys.push_back(s.y(xs.back()));
    // update returns the prediction before (out of the rotations, not a second solve)
    const Eigen::VectorXd predicted = model.predict(xs.back()).y, before = model.update(xs.back(), ys.back());
    const Eigen::VectorXd scale = model.started() ? model.output_scale() : Eigen::VectorXd::Ones(2);
    worst_before = std::max(worst_before, ((before - predicted).cwiseQuotient(scale)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_before, 1e-10) << "lambda " << lambda;
  ASSERT_TRUE(model.started());
  const auto [worst_mean, worst_std] = batch_difference(model, xs, ys, s);
  EXPECT_LT(worst_mean, 1e-10) << "lambda " << lambda;
  EXPECT_LT(worst_std, 1e-10) << "lambda " << lambda;
}
TEST(Ssgp, TheIncrementalPosteriorIsTheBatchPosterior) { expect_batch_posterior(1.0); }
TEST(Ssgp, WithForgettingTooTheIncrementalPosteriorIsTheWeightedBatchPosterior) { expect_batch_posterior(0.995); }

// With refits (init_samples 25, refit_until 100: fits at 25, 50 and 100 samples), each refit
// changes the hyper-parameters and the standardisation, draws new frequencies and rebuilds the
// posterior from every sample so far: after it, and after the samples rotated in since, the
// model is the exact batch posterior on all samples with what it now uses.
void expect_refits_exact(double lambda) {
  auto p = small(lambda);
  p.fit_hyper = true;
  p.refit_until = 100;
  alm::ssgp::Model model(p);
  Stream s;
  std::vector<Eigen::VectorXd> xs, ys;
  std::vector<std::vector<double>> scales;  // after 25, 49, 50, 99, 100, 400 samples
  for (int t = 1; t <= 400; ++t) {
    xs.push_back(s.x());
    // the first 49 samples see a quarter of the domain, then all of it
    if (t < 50) xs.back() *= 0.25;
    ys.push_back(s.y(xs.back()));
    model.update(xs.back(), ys.back());
    if (t == 25 || t == 49 || t == 50 || t == 99 || t == 100 || t == 400) scales.push_back(model.length_scales());
    if (t == 50 || t == 100 || t == 400) {
      const auto [worst_mean, worst_std] = batch_difference(model, xs, ys, s);
      EXPECT_LT(worst_mean, 1e-9) << "lambda " << lambda << ", after " << t;
      EXPECT_LT(worst_std, 1e-9) << "lambda " << lambda << ", after " << t;
    }
  }
  EXPECT_EQ(scales[0], scales[1]);  // nothing between refits
  EXPECT_NE(scales[1], scales[2]);  // the refit at 50
  EXPECT_EQ(scales[2], scales[3]);
  EXPECT_NE(scales[3], scales[4]);  // at 100, the last
  EXPECT_EQ(scales[4], scales[5]);
}

TEST(Ssgp, ARefitRebuildsTheExactPosteriorOnAllSamples) { expect_refits_exact(1.0); }
TEST(Ssgp, ARefitWithForgettingRebuildsTheWeightedPosterior) { expect_refits_exact(0.995); }

// The first samples see x0 in [-0.01, 0.01], where y = sin(3 x0) + 2 sin(2 x1) hardly varies with
// x0 against the noise: the fit at the start makes x0 irrelevant (a long length scale). Then x0
// spreads to [-2, 2]. A model fitted only at the start keeps what the first samples said and
// cannot represent sin(3 x0); one that refits as the data spread learns the length scale the
// whole range needs and predicts held-out points on it far better. The refits' posterior is a function of all samples, so the same stream in
// gives the same model out whether or not it was saved and loaded in between.
TEST(Ssgp, RefitsFollowTheDataAsTheySpread) {
  alm::ssgp::Params p;
  p.n_in = 2;
  p.n_out = 1;
  p.features = 100;
  p.init_samples = 100;
  p.refit_until = 800;
  auto once = p;
  once.refit_until = 0;
  alm::ssgp::Model refit(p), fixed(once);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<Eigen::VectorXd> xs, ys;
  for (int t = 0; t < 1200; ++t) {
    const double spread = t < 100 ? 0.01 : 2.0;
    xs.emplace_back(Eigen::Vector2d(spread * u(rng), u(rng)));
    ys.push_back(Eigen::VectorXd::Constant(1, std::sin(3 * xs.back()[0]) + 2 * std::sin(2 * xs.back()[1]) + noise(rng)));
  }
  std::string saved;
  for (std::size_t t = 0; t < xs.size(); ++t) {
    refit.update(xs[t], ys[t]);
    fixed.update(xs[t], ys[t]);
    if (t == 99) {
      EXPECT_EQ(refit.length_scales(), fixed.length_scales());  // the same fit at the start
    }
    if (t == 500) saved = refit.to_text();  // between refits: 501 samples kept
  }
  EXPECT_LT(refit.length_scales()[0], fixed.length_scales()[0])
      << refit.length_scales()[0] << " vs " << fixed.length_scales()[0];
  double err_refit = 0, err_fixed = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d x(-2.0 + 4.0 * k / 199.0, 0.0);
    const double truth = std::sin(3 * x[0]);  // x1 = 0
    err_refit += std::pow(refit.predict(x).y[0] - truth, 2);
    err_fixed += std::pow(fixed.predict(x).y[0] - truth, 2);
  }
  EXPECT_LT(err_refit, 0.25 * err_fixed) << err_refit / 200 << " vs " << err_fixed / 200;
  EXPECT_LT(err_refit / 200, 0.01);
  // From the file saved at 501 samples, the same 699 samples give the same model, bit for bit.
  alm::ssgp::Model loaded = alm::ssgp::Model::from_text(saved, "saved");
  for (std::size_t t = 501; t < xs.size(); ++t) loaded.update(xs[t], ys[t]);
  EXPECT_EQ(loaded.to_text(), refit.to_text());
}

// A fit region keeps samples outside it out of the fits, not out of the posterior: a model that
// learns 100 samples of the task and 20 of a runaway far outside the region fits exactly the
// hyper-parameters and standardisation of a model that saw the 100 alone, and still predicts
// what it learned of the runaway. Without the region the runaway, where the bowl dominates,
// stretches x0's length scale beyond the wave's.
TEST(Ssgp, AFitRegionKeepsARunawaysSamplesOutOfTheFits) {
  alm::ssgp::Params p;
  p.n_in = 2;
  p.n_out = 1;
  p.features = 80;
  p.init_samples = 120;
  p.refit_until = 0;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // a wave in a bowl: near the task the wave, far out the bowl (the fast-wave particle's surface)
  auto f = [](const Eigen::Vector2d& x) { return Eigen::VectorXd::Constant(1, std::sin(3 * x[0]) + 0.2 * x[0] * x[0] + 0.5 * x[1]); };
  std::vector<Eigen::Vector2d> task, runaway;
  for (int t = 0; t < 100; ++t) task.emplace_back(u(rng), u(rng));
  for (int t = 0; t < 20; ++t) runaway.emplace_back(15.0 + 10.0 * u(rng), u(rng));  // x0 in [5, 25]: far off
  auto region = p;
  region.set("fit_region", "-2, -2, 2, 2");
  EXPECT_EQ(region.fit_lo, (std::vector<double>{-2, -2}));
  EXPECT_EQ(region.fit_hi, (std::vector<double>{2, 2}));
  auto alone = p;
  alone.init_samples = 100;
  alm::ssgp::Model with_region(region), without(p), reference(alone);
  for (int t = 0, k = 0; t < 100; ++t) {  // a runaway sample after every fifth of the task
    with_region.update(task[static_cast<std::size_t>(t)], f(task[static_cast<std::size_t>(t)]));
    without.update(task[static_cast<std::size_t>(t)], f(task[static_cast<std::size_t>(t)]));
    reference.update(task[static_cast<std::size_t>(t)], f(task[static_cast<std::size_t>(t)]));
    if (t % 5 == 4) {
      with_region.update(runaway[static_cast<std::size_t>(k)], f(runaway[static_cast<std::size_t>(k)]));
      without.update(runaway[static_cast<std::size_t>(k)], f(runaway[static_cast<std::size_t>(k)]));
      ++k;
    }
  }
  ASSERT_TRUE(with_region.started() && reference.started() && without.started());
  EXPECT_EQ(with_region.length_scales(), reference.length_scales());
  EXPECT_EQ(with_region.signal_std(), reference.signal_std());
  EXPECT_EQ(with_region.noise_std(), reference.noise_std());
  EXPECT_EQ(with_region.output_mean(), reference.output_mean());
  EXPECT_EQ(with_region.output_scale(), reference.output_scale());
  EXPECT_GT(without.length_scales()[0], 1.5 * with_region.length_scales()[0])
      << without.length_scales()[0] << " vs " << with_region.length_scales()[0];
  // the posterior did learn the runaway: near its samples the band is narrower than the prior's
  const Eigen::Vector2d far(runaway[0]);
  EXPECT_LT(with_region.predict(far).std[0], reference.predict(far).std[0]);
  // the region survives a file; bad regions are refused
  EXPECT_EQ(alm::ssgp::Model::from_text(with_region.to_text(), "r").to_text(), with_region.to_text());
  EXPECT_NE(with_region.to_text().find("\nfit_region -2 -2 2 2\n"), std::string::npos);
  EXPECT_NE(without.to_text().find("\nfit_region -\n"), std::string::npos);
  auto refused = [&](const std::string& value, const std::string& says) {
    auto q = p;
    try {
      q.set("fit_region", value);
      ADD_FAILURE() << value << " accepted";
    } catch (const alm::ssgp::Error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused("1, 2, 3", "takes 2 n_in = 4 numbers");
  refused("1, 0, 0, 1", "input 0: the lower bound must be at most the upper");
  refused("inf, 0, inf, 1", "input 0");
  refused("0, 0, nan, 1", "input 0");
  auto open = p;
  open.set("fit_region", "-2, -inf, 2, inf");  // x1 unbounded
  alm::ssgp::Model open_model(open);
  for (int t = 0; t < 120; ++t) open_model.update(task[static_cast<std::size_t>(t % 100)], f(task[static_cast<std::size_t>(t % 100)]));
  EXPECT_NE(open_model.to_text().find("\nfit_region -2 -inf 2 inf\n"), std::string::npos);
  EXPECT_EQ(alm::ssgp::Model::from_text(open_model.to_text(), "open").to_text(), open_model.to_text());
  auto none = region;
  none.set("fit_region", "");
  EXPECT_TRUE(none.fit_lo.empty() && none.fit_hi.empty());
}

// The Jacobians of the mean and the standard deviation against central differences.
TEST(Ssgp, TheJacobianIsTheDerivativeOfThePrediction) {
  alm::ssgp::Model model(small());
  Stream s;
  std::vector<double> y(2), J(6), sd(2), Jsd(6);
  model.predict_jacobian(std::vector<double>{0.1, 0.2, 0.3}, y, J, sd, Jsd);  // before the start
  EXPECT_TRUE(std::isinf(sd[0]));
  EXPECT_EQ(J, std::vector<double>(6, 0.0));
  feed(model, s, 300);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd x = 1.2 * s.x();
    model.predict_jacobian({x.data(), 3}, y, J, sd, Jsd);
    const auto p = model.predict(x);
    EXPECT_EQ(y[0], p.y[0]);
    EXPECT_EQ(sd[1], p.std[1]);
    for (int i = 0; i < 3; ++i) {
      Eigen::VectorXd h = Eigen::VectorXd::Zero(3);
      h[i] = 1e-6;
      const auto up = model.predict(x + h), down = model.predict(x - h);
      for (int m = 0; m < 2; ++m) {
        const double fd = (up.y[m] - down.y[m]) / 2e-6, fds = (up.std[m] - down.std[m]) / 2e-6;
        EXPECT_NEAR(J[static_cast<std::size_t>(m + 2 * i)], fd, 1e-5 * (1 + std::abs(fd))) << k << " " << i << " " << m;
        EXPECT_NEAR(Jsd[static_cast<std::size_t>(m + 2 * i)], fds, 1e-5 * (1 + std::abs(fds))) << k << " " << i << " " << m;
      }
    }
  }
  std::vector<double> wrong(5);
  EXPECT_THROW(model.predict_jacobian(std::vector<double>{0, 0, 0}, y, wrong), alm::ssgp::Error);
  EXPECT_THROW(model.predict_jacobian(std::vector<double>{0, NAN, 0}, y, J), alm::ssgp::Error);
}

TEST(Ssgp, TheFeaturesApproximateTheSquaredExponentialKernel) {
  alm::ssgp::Params p;
  p.n_in = 2;
  p.features = 4000;
  p.init_samples = 1;
  p.fit_hyper = false;
  p.length_scales = {0.5, 2.0};
  p.signal_std = 1.5;
  alm::ssgp::Model model(p);
  model.update(Eigen::Vector2d(0, 0), Eigen::VectorXd::Zero(1));
  Stream s;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2d a(s.u(s.rng), s.u(s.rng)), b(s.u(s.rng), s.u(s.rng));
    const double exact = 2.25 * std::exp(-0.5 * (std::pow((a[0] - b[0]) / 0.5, 2) + std::pow((a[1] - b[1]) / 2.0, 2)));
    // Monte Carlo error of D/2 = 2000 frequencies: ~ sf^2 / sqrt(2000) = 0.05
    EXPECT_NEAR(model.features(a).dot(model.features(b)), exact, 0.2) << k;
  }
}

TEST(Ssgp, TheVarianceNarrowsWhereDataArriveAndStaysWideElsewhere) {
  alm::ssgp::Params p;
  p.n_in = 1;
  p.features = 100;
  p.init_samples = 20;
  p.noise_std = 0.1;
  p.fit_hyper = false;
  alm::ssgp::Model model(p);
  const Eigen::VectorXd here = Eigen::VectorXd::Constant(1, 0.5), far = Eigen::VectorXd::Constant(1, 40.0);
  EXPECT_TRUE(std::isinf(model.predict(here).std[0]));  // nothing known yet
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double last = INFINITY;
  for (int block = 0; block < 6; ++block) {
    for (int t = 0; t < 50; ++t) {
      const double x = u(rng);
      model.update(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Constant(1, std::sin(6 * x)));
    }
    const double sd = model.predict(here).std[0];
    EXPECT_LT(sd, last) << "block " << block;
    last = sd;
  }
  const double scale = model.output_scale()[0];
  // near the data: close to the noise; far from it: the prior, sqrt(sf^2 + sn^2), within the
  // features' approximation
  EXPECT_LT(last, 1.2 * 0.1 * scale);
  EXPECT_NEAR(model.predict(far).std[0] / scale, std::sqrt(1.0 + 0.01), 0.3);
  EXPECT_GT(model.predict(far).std[0], 5 * last);
}

TEST(Ssgp, BeforeItStartsItPredictsThePriorAndKeepsTheSamples) {
  auto p = small();
  alm::ssgp::Model model(p);
  Stream s;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(2);
  for (int t = 0; t < 10; ++t) {
    const auto x = s.x();
    const auto y = s.y(x);
    sum += y;
    model.update(x, y);
  }
  EXPECT_FALSE(model.started());
  const auto pred = model.predict(s.x());
  EXPECT_TRUE((pred.y - sum / 10).norm() < 1e-12);
  EXPECT_TRUE(std::isinf(pred.std[0]) && std::isinf(pred.std[1]));
  // saved and loaded before the start, it goes on exactly as the original
  alm::ssgp::Model copy = alm::ssgp::Model::from_text(model.to_text(), "copy");
  for (int t = 0; t < 40; ++t) {
    const auto x = s.x();
    const auto y = s.y(x);
    EXPECT_EQ(model.update(x, y), copy.update(x, y));
  }
  EXPECT_TRUE(model.started());
  EXPECT_EQ(model.to_text(), copy.to_text());
}

}  // namespace
