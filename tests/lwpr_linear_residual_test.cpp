// linear_residual (docs/confidence.md, "Extrapolation"): LWPR's fields learn what its linear prior
// leaves, y - y_lin(x) with y_lin as it stood before the sample, and the prediction is y_lin(x)
// plus theirs. Checked against a plain model fed those residuals (y_lin computed here as the
// batch ridge solution of the samples before, which the recursion equals), on a movement the
// model never saw (where a plain model's local models extrapolate the torque itself), with
// central differences for the Jacobians; files keep it, and what would change the fields' meaning
// under them is refused. One file over 400 lines: the tests share the test function, the batch
// ridge reference and the residual model's parameters.
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include "test_support.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;

constexpr double kMeanLambda = 1.0;  // the linear prior's weights' ridge (linear_prior.hpp)

Params residual_params(int N, int M) {
  Params p(N, M);
  p.conf_extrapolation = 4;
  p.linear_residual = true;
  return p;
}

// No field of output d reaches x.
bool no_field(const Model& m, const Eigen::VectorXd& x, int d) {
  std::vector<Model::Activation> act;
  m.activations(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), d, act);
  return act.empty();
}

// y = A x + b + 0.6 sin(2 x_0) x_1 + noise: linear but for one term the fields must learn.
struct Function {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = A * x + b;
    y.array() += 0.6 * std::sin(2.0 * x[0]) * x[1];
    return y;
  }
};
Function function(int N, int M, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Function f{Eigen::MatrixXd(M, N), Eigen::VectorXd(M)};
  for (int d = 0; d < M; ++d) {
    f.b[d] = 2.0 * u(rng);
    for (int i = 0; i < N; ++i) f.A(d, i) = 3.0 * u(rng);
  }
  return f;
}

// The fields of a residual model are those of a plain model fed y - y_lin(x), y_lin the ridge
// solution of the samples before: the same fields, made and pruned at the same samples, with the
// same centres, metrics, projections and sample counts. (Its predictions are not theirs plus the
// final y_lin: each field's residual is corrected for how the prior moved since; the next test.)
TEST(LwprLinearResidual, TheFieldsLearnWhatTheLinearPriorLeaves) {
  const int N = 3, M = 2, S = 2500;
  const Function fn = function(N, M, 5);
  Params pr = residual_params(N, M);
  pr.init_D = Eigen::MatrixXd::Identity(N, N) * 4.0;
  Params pp = pr;
  pp.linear_residual = false;
  pp.conf_extrapolation = 0;
  Model residual(pr), plain(pp);
  Eigen::MatrixXd G = kMeanLambda * Eigen::MatrixXd::Identity(N + 1, N + 1), Zy = Eigen::MatrixXd::Zero(N + 1, M);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  int same_count = 0;
  for (int s = 0; s < S; ++s) {
    Eigen::VectorXd x(N);
    for (int i = 0; i < N; ++i) x[i] = u(rng) * (1.0 + 0.5 * i);
    Eigen::VectorXd y = fn(x);
    for (int d = 0; d < M; ++d) y[d] += noise(rng);
    Eigen::VectorXd z(N + 1);
    z << x, 1.0;
    const Eigen::MatrixXd W = G.ldlt().solve(Zy);  // the ridge solution of the samples before
    residual.update(x, y);
    plain.update(x, Eigen::VectorXd(y - W.transpose() * z));
    same_count += residual.num_fields() == plain.num_fields();
    G += z * z.transpose();
    Zy += z * y.transpose();
  }
  EXPECT_EQ(same_count, S);
  ASSERT_EQ(residual.num_fields(), plain.num_fields());
  int fields = 0;
  for (int d = 0; d < M; ++d) {
    const int K = residual.num_fields(d);
    ASSERT_EQ(K, plain.num_fields(d));
    for (int k = 0; k < K; ++k, ++fields) {
      const auto a = residual.field(d, k), b = plain.field(d, k);
      EXPECT_LT((a.centre - b.centre).cwiseAbs().maxCoeff(), 1e-9) << "output " << d << " field " << k;
      EXPECT_LT((a.metric - b.metric).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + b.metric.cwiseAbs().maxCoeff()));
      EXPECT_EQ(a.pls_dim, b.pls_dim);
      EXPECT_NEAR(a.n_data, b.n_data, 1e-9 * b.n_data);
      EXPECT_EQ(a.trustworthy, b.trustworthy);
    }
  }
  EXPECT_GT(fields, 20);
}

// Along one movement a linear fit is poor and moves as it learns: each field's samples carry
// residuals about the prior as it stood then. The fields correct for it (model.cpp,
// residual_correction): on the movement the model is about as accurate as fields fitted to the
// residuals of the final prior (an oracle), where without the correction it was several times
// worse. Eight seeds of the movement.
TEST(LwprLinearResidual, ItsFieldsFollowThePriorAsItMoves) {
  const int N = 3;
  std::vector<double> ratios;
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.5, 1.5);
    std::normal_distribution<double> noise(0.0, 0.02);
    const double f1 = u(rng), f2 = u(rng), ph = 3.0 * u(rng);
    // a movement through the input space, its torque-like output far from linear along it
    auto at = [&](double t) { return Eigen::Vector3d(std::sin(f1 * t), std::cos(f2 * t + ph), 0.3 * std::sin(0.5 * t)); };
    auto g = [](const Eigen::Vector3d& x) { return 2.0 * std::sin(2.0 * x[0]) + x[1] * x[1] - 1.5 * x[0] * x[2]; };
    const int S = 6000;
    std::vector<Eigen::Vector3d> X;
    std::vector<double> Y;
    for (int s = 0; s < S; ++s) {
      X.push_back(at(0.004 * s));
      Y.push_back(g(X.back()) + noise(rng));
    }
    Params p = residual_params(N, 1);
    p.init_D = Eigen::MatrixXd::Identity(N, N) * 25.0;
    Model residual(p);
    for (int s = 0; s < S; ++s) residual.update(X[s], Eigen::VectorXd::Constant(1, Y[s]));
    // the oracle: the final prior's residuals (the batch ridge solution of every sample)
    Eigen::Matrix4d G = kMeanLambda * Eigen::Matrix4d::Identity();
    Eigen::Vector4d zy = Eigen::Vector4d::Zero();
    for (int s = 0; s < S; ++s) {
      const Eigen::Vector4d z(X[s][0], X[s][1], X[s][2], 1.0);
      G += z * z.transpose();
      zy += z * Y[s];
    }
    const Eigen::Vector4d w = G.ldlt().solve(zy);
    auto lin = [&](const Eigen::Vector3d& x) { return w.dot(Eigen::Vector4d(x[0], x[1], x[2], 1.0)); };
    Params pp = p;
    pp.linear_residual = false;
    pp.conf_extrapolation = 0;
    Model oracle(pp);
    for (int s = 0; s < S; ++s) oracle.update(X[s], Eigen::VectorXd::Constant(1, Y[s] - lin(X[s])));
    double se_r = 0.0, se_o = 0.0, se_l = 0.0, sum = 0.0, sq = 0.0;
    int n = 0;
    for (int s = 0; s < S; s += 7) {
      const Eigen::Vector3d x = at(0.004 * s + 0.002);
      const double y = g(x);
      se_r += std::pow(residual.predict(x).y[0] - y, 2);
      se_o += std::pow(oracle.predict(x).y[0] + lin(x) - y, 2);
      se_l += std::pow(lin(x) - y, 2);
      sum += y, sq += y * y, ++n;
    }
    const double var = sq / n - (sum / n) * (sum / n);
    const double nmse_r = se_r / n / var, nmse_o = se_o / n / var, nmse_l = se_l / n / var;
    EXPECT_GT(nmse_l, 0.05) << "seed " << seed << ": the case: a linear fit of the movement is poor";
    EXPECT_LT(nmse_r, 4.0 * nmse_o + 0.01) << "seed " << seed << ": oracle " << nmse_o << ", linear fit " << nmse_l;
    ratios.push_back(nmse_r / nmse_o);
  }
  // measured: 0.15-2.6 times the oracle's, median 1.6 (with the prior's single weak ridge 0.16-3.2,
  // median 1.6; without the correction 0.33-60, median 4.7)
  std::nth_element(ratios.begin(), ratios.begin() + 4, ratios.end());
  EXPECT_LT(ratios[4], 2.5);
}

// On a movement it never practised (joints-2: trained on one trajectory, scored on another) a
// plain LWPR extrapolates the torque with its local models; with the residual they extrapolate
// only what the linear fit misses. Both are as good on the trained movement.
TEST(LwprLinearResidual, OnANewMovementItIsFarMoreAccurateThanThePlainModel) {
  const auto train = alm::lwpr::streams::make("joints-2", 6000, 1);
  const auto same = alm::lwpr::streams::make("joints-2", 6000, 1, true);
  const auto other = alm::lwpr::streams::make("joints-2", 6000, 2, true);
  Params p(6, 2);
  p.init_D = Eigen::MatrixXd::Identity(6, 6) * 0.5;
  p.norm_in << 1, 1, 3, 3, 10, 10;
  p.conf_extrapolation = 4;
  Model plain(p);
  p.linear_residual = true;
  Model residual(p);
  for (const auto& r : train.rows) {
    const Eigen::Map<const Eigen::VectorXd> x(r.data(), 6), y(r.data() + 6, 2);
    plain.update(x, y);
    residual.update(x, y);
  }
  // nMSE (thesis eq. 5.2), the larger of the two outputs'
  auto nmse = [](const Model& m, const alm::lwpr::streams::Stream& s) {
    Eigen::Vector2d se = Eigen::Vector2d::Zero(), sum = Eigen::Vector2d::Zero(), sq = Eigen::Vector2d::Zero();
    for (const auto& r : s.rows) {
      const Eigen::Map<const Eigen::VectorXd> x(r.data(), 6), y(r.data() + 6, 2);
      se += (m.predict(x).y - y).cwiseAbs2();
      sum += y;
      sq += y.cwiseAbs2();
    }
    const double n = static_cast<double>(s.rows.size());
    const Eigen::Vector2d var = sq / n - (sum / n).cwiseAbs2();
    return (se / n).cwiseQuotient(var).maxCoeff();
  };
  const double plain_new = nmse(plain, other), residual_new = nmse(residual, other);
  EXPECT_LT(residual_new, 0.25) << "plain " << plain_new;
  EXPECT_LT(residual_new, plain_new / 5.0);
  EXPECT_LT(nmse(residual, same), 0.02) << "plain " << nmse(plain, same);
}

// The bound, on fresh samples of the training distribution, is calibrated as the fields' own.
TEST(LwprLinearResidual, ItsBoundIsCalibratedOnFreshSamples) {
  const int N = 2, M = 1;
  const Function fn = function(N, M, 3);
  Params p = residual_params(N, M);
  p.init_D = Eigen::MatrixXd::Identity(N, N) * 9.0;
  Model m(p);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.1);
  auto sample = [&] {
    Eigen::VectorXd x(N);
    for (int i = 0; i < N; ++i) x[i] = u(rng);
    return std::make_pair(x, Eigen::VectorXd(fn(x).array() + noise(rng)));
  };
  for (int s = 0; s < 20000; ++s) {
    const auto [x, y] = sample();
    m.update(x, y);
  }
  int in1 = 0, in2 = 0;
  const int T = 4000;
  for (int s = 0; s < T; ++s) {
    const auto [x, y] = sample();
    const auto pr = m.predict(x);
    const double e = std::abs(pr.y[0] - y[0]);
    in1 += e <= pr.conf[0];
    in2 += e <= 2.0 * pr.conf[0];
  }
  EXPECT_NEAR(in1 / double(T), 0.683, 0.05);
  EXPECT_GT(in2 / double(T), 0.9);
}

// Trained where x_2 never moves, the linear fit cannot know y's slope along it: off that plane,
// near fields that predict, the error is about that slope times x_2, and the bound (the fields'
// and the uncertainty of the fit's weights, s^2 z^T P z) covers it; the fields' alone would not.
TEST(LwprLinearResidual, ItsBoundCoversWhatTheLinearFitCannotKnow) {
  const int N = 3, M = 1;
  Function fn = function(N, M, 21);
  fn.A(0, 2) = 2.0;
  Params p = residual_params(N, M);
  p.init_D = Eigen::MatrixXd::Identity(N, N) * 2.0;
  Model m(p);
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int s = 0; s < 4000; ++s) {
    const Eigen::Vector3d x(u(rng), u(rng), 0.0);
    m.update(x, Eigen::VectorXd::Constant(1, fn(x)[0] + noise(rng)));
  }
  int covered = 0, predicted = 0;
  double min_error = INFINITY;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d x(0.8 * u(rng), 0.8 * u(rng), 0.4);
    if (no_field(m, x, 0)) continue;
    const auto pr = m.predict(x);
    const double e = std::abs(pr.y[0] - fn(x)[0]);
    min_error = std::min(min_error, e);
    covered += e <= 2.0 * pr.conf[0];
    ++predicted;
  }
  EXPECT_GT(predicted, 150);
  EXPECT_GT(min_error, 0.2) << "the case: the fit's weight along x_2 is unknown, the error is large";
  EXPECT_GE(covered, 0.9 * predicted) << "within 2 sigma";
}

TEST(LwprLinearResidual, TheJacobiansMatchCentralDifferences) {
  const int N = 3, M = 2;
  const Function fn = function(N, M, 11);
  Params p = residual_params(N, M);
  p.init_D = Eigen::MatrixXd::Identity(N, N) * 16.0;
  Model m(p);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 3000; ++s) {
    Eigen::VectorXd x(N);
    for (int i = 0; i < N; ++i) x[i] = u(rng);
    m.update(x, fn(x));
  }
  int far = 0;
  for (const Eigen::Vector3d& xq : {Eigen::Vector3d(0.3, -0.4, 0.5), Eigen::Vector3d(-0.7, 0.2, 0.1), Eigen::Vector3d(0.95, 0.9, -0.9),
                                    Eigen::Vector3d(3.0, -4.0, 5.0)}) {
    std::vector<double> x(xq.data(), xq.data() + N), y(M), J(M * N), c(M), Jc(M * N), yp(M), cp(M);
    m.predict_jacobian(x, y, J, c, Jc);
    m.predict(x, yp, cp);
    for (int d = 0; d < M; ++d) {
      far += no_field(m, xq, d);
      EXPECT_NEAR(y[d], yp[d], 1e-12 * (1 + std::abs(yp[d])));
      EXPECT_NEAR(c[d], cp[d], 1e-12 * (1 + cp[d]));
      for (int i = 0; i < N; ++i) {
        const double h = 1e-5;
        std::vector<double> xp = x, xm = x, y1(M), c1(M), y2(M), c2(M);
        xp[i] += h;
        xm[i] -= h;
        m.predict(xp, y1, c1);
        m.predict(xm, y2, c2);
        const double fy = (y1[d] - y2[d]) / (2 * h), fc = (c1[d] - c2[d]) / (2 * h);
        EXPECT_NEAR(J[d + i * M], fy, 1e-5 * (1 + std::abs(fy))) << "J, output " << d << ", input " << i;
        EXPECT_NEAR(Jc[d + i * M], fc, 1e-5 * (1 + std::abs(fc))) << "J_conf, output " << d << ", input " << i;
      }
    }
  }
  EXPECT_GE(far, 2) << "the far query reaches no field";
}

// Format 6 keeps it bit for bit; a copy for prediction predicts as the model does; the
// reference's XML format cannot hold it and nothing is written.
TEST(LwprLinearResidual, FilesKeepItAndTheReferenceFormatRefusesIt) {
  const int N = 2, M = 1;
  const Function fn = function(N, M, 7);
  Model m(residual_params(N, M));
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 800; ++s) {
    const Eigen::Vector2d x(u(rng), u(rng));
    m.update(x, fn(x));
  }
  const std::string text = m.to_text();
  EXPECT_EQ(text.rfind("alm-lwpr 8\n", 0), 0u);
  EXPECT_NE(text.find("\nlinear_residual 1\n"), std::string::npos);
  EXPECT_NE(text.find("\nlin_beta "), std::string::npos);
  {  // a damaged lin_beta is refused naming the key
    std::string bad = text;
    const std::size_t at = bad.find("\nlin_beta ") + 10;
    bad.replace(at, bad.find_first_of(" \n", at) - at, "nan");
    const std::string why = alm::test::error_of([&] { (void)Model::from_text(alm::test::resigned(bad), "m.alm"); });
    EXPECT_NE(why.find("lin_beta"), std::string::npos) << why;
  }
  Model back = Model::from_text(text, "mem");
  EXPECT_TRUE(back.params().linear_residual);
  EXPECT_EQ(back.to_text(), text);
  Model copy(m.params());
  m.copy_for_prediction(copy);
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(9.0, -7.0)}) {
    EXPECT_EQ(back.predict(x).y, m.predict(x).y);
    EXPECT_EQ(copy.predict(x).y, m.predict(x).y);
    EXPECT_EQ(copy.predict(x).conf, m.predict(x).conf);
  }
  const Eigen::Vector2d x(0.3, -0.3);
  m.update(x, fn(x));
  back.update(x, fn(x));
  EXPECT_EQ(back.to_text(), m.to_text());

  const auto path = std::filesystem::temp_directory_path() / "alm-linear-residual-test.xml";
  std::filesystem::remove(path);
  try {
    m.save_xml(path.string());
    ADD_FAILURE() << "a linear_residual model was written in the reference's format";
  } catch (const alm::lwpr::Error& e) {
    EXPECT_NE(std::string(e.what()).find("linear_residual"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

// What it needs is checked by name; what would change what the fields hold under them is refused
// once the model has learned, and allowed before.
TEST(LwprLinearResidual, WhatWouldChangeTheFieldsMeaningIsRefused) {
  auto refused = [](const Params& p, const char* why) {
    try {
      p.validate();
      ADD_FAILURE() << "accepted: " << why;
    } catch (const alm::lwpr::Error& e) {
      EXPECT_NE(std::string(e.what()).find("linear_residual"), std::string::npos) << e.what();
    }
  };
  Params p = residual_params(2, 1);
  p.conf_extrapolation = 0;
  refused(p, "without conf_extrapolation");
  p = residual_params(2, 1);
  p.linear_blend = true;
  refused(p, "with linear_blend");
  refused(residual_params(65, 1), "at n_in = 65");
  Params ok = residual_params(64, 1);
  EXPECT_NO_THROW(ok.validate());

  Params plain(2, 1);
  plain.conf_extrapolation = 4;
  Model m(plain);
  EXPECT_NO_THROW(m.set_params(residual_params(2, 1))) << "before any sample";
  m.set_params(plain);
  m.update(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Constant(1, 1.0));
  auto set_refused = [&](Model& model, const Params& q, const char* why) {
    const std::string before = model.to_text();
    try {
      model.set_params(q);
      ADD_FAILURE() << "set_params accepted: " << why;
    } catch (const alm::lwpr::Error& e) {
      EXPECT_NE(std::string(e.what()).find("linear_residual"), std::string::npos) << e.what();
    }
    EXPECT_EQ(model.to_text(), before) << "a refused set_params changes nothing";
  };
  set_refused(m, residual_params(2, 1), "switching it on after a sample");
  Model r(residual_params(2, 1));
  r.update(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Constant(1, 1.0));
  set_refused(r, plain, "switching it off after a sample");
  Params wider = residual_params(2, 1);
  wider.norm_in << 2.0, 1.0;
  set_refused(r, wider, "changing norm_in under it");
  Params gentler = residual_params(2, 1);
  gentler.w_gen = 0.3;
  EXPECT_NO_THROW(r.set_params(gentler)) << "what leaves the linear prior as it is may change";
}

}  // namespace
