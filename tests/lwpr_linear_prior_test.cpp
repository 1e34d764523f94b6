// The extrapolation term's linear prior (conf_extrapolation > 0; docs/confidence.md,
// "Extrapolation"): where no field reaches a query, LWPR predicts by one linear model of every
// sample learned, fitted by recursive least squares, with its Bayesian predictive variance as the
// bound. Checked against the batch ridge solution computed here from the same samples, with
// central differences for the Jacobians; files keep it bit for bit, a file of one ridge is read
// with the second derived, a copy for prediction predicts as the model does, switching the term
// on starts it afresh, and wide inputs leave it off. One file over 400 lines: every test here
// shares the batch references (Linear, Batch) that make the prior checkable.
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include "test_support.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;

// the prior's ridges, in the normalised inputs (linear_prior.hpp): the bound's P, the weights'
constexpr double kLambda = 1e-3, kMeanLambda = 1.0;

// No field of any output reaches x.
bool no_field(const Model& m, const Eigen::VectorXd& x) {
  std::vector<Model::Activation> act;
  for (int d = 0; d < m.n_out(); ++d) {
    m.activations(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), d, act);
    if (!act.empty()) return false;
  }
  return true;
}

using alm::test::resigned;

// Samples of y = A x + b + noise in a box, learned by a model with the term; the same samples
// kept for the batch solution.
struct Linear {
  int N, M;
  Eigen::MatrixXd X, Y;  // (S x N), (S x M)
  Model model;
  Eigen::MatrixXd A;  // (M x N) the function: y = A x + b
  Eigen::VectorXd b;
};

Linear learned(int N, int M, int S, double a, unsigned seed, const std::vector<double>& norm_in = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::MatrixXd A(M, N);
  Eigen::VectorXd b(M);
  for (int d = 0; d < M; ++d) {
    b[d] = 2.0 * u(rng);
    for (int i = 0; i < N; ++i) A(d, i) = 3.0 * u(rng);
  }
  Params p(N, M);
  p.conf_extrapolation = a;
  p.init_D = Eigen::MatrixXd::Identity(N, N) * 25.0;  // narrow fields: far queries reach none
  if (!norm_in.empty()) p.norm_in = Eigen::Map<const Eigen::VectorXd>(norm_in.data(), N);
  Linear L{N, M, Eigen::MatrixXd(S, N), Eigen::MatrixXd(S, M), Model(p), A, b};
  for (int s = 0; s < S; ++s) {
    for (int i = 0; i < N; ++i) L.X(s, i) = u(rng) * (1.0 + i);
    const Eigen::VectorXd y = A * L.X.row(s).transpose() + b + Eigen::VectorXd::NullaryExpr(M, [&] { return noise(rng); });
    L.Y.row(s) = y.transpose();
    L.model.update(L.X.row(s).transpose(), y);
  }
  return L;
}

// The batch ridge solutions with z = [x / norm_in, 1]: W = (lambda_mean I + Z^T Z)^-1 Z^T Y
// with its residuals' sums of squares, and the bound's P = (lambda I + Z^T Z)^-1, a reference
// for the recursion.
struct Batch {
  Eigen::MatrixXd W, P, Ww;  // Ww: the weak ridge's weights (lambda, P's)
  Eigen::VectorXd rss;
  double mean(const Eigen::VectorXd& z, int d) const { return W.col(d).dot(z); }
  // sigma_lin^2 = s^2 (1 + z^T P z) + (z^T (Ww - W))^2, s^2 = rss / (S - (N + 1))
  double var(const Eigen::VectorXd& z, int d, int S) const {
    const double gap = (Ww.col(d) - W.col(d)).dot(z);
    return rss[d] / (S - static_cast<double>(z.size())) * (1.0 + z.dot(P * z)) + gap * gap;
  }
};
Batch batch(const Linear& L, const Eigen::VectorXd& norm_in) {
  const int S = static_cast<int>(L.X.rows()), N1 = L.N + 1;
  Eigen::MatrixXd Z(S, N1);
  for (int s = 0; s < S; ++s) {
    for (int i = 0; i < L.N; ++i) Z(s, i) = L.X(s, i) / norm_in[i];
    Z(s, L.N) = 1.0;
  }
  const Eigen::MatrixXd ZZ = Z.transpose() * Z, I = Eigen::MatrixXd::Identity(N1, N1);
  Batch B;
  B.P = (ZZ + kLambda * I).inverse();
  B.W = (ZZ + kMeanLambda * I).ldlt().solve(Z.transpose() * L.Y);
  B.Ww = (ZZ + kLambda * I).ldlt().solve(Z.transpose() * L.Y);
  B.rss = (L.Y - Z * B.W).colwise().squaredNorm().transpose();
  return B;
}

Eigen::VectorXd z_of(const Eigen::VectorXd& x, const Eigen::VectorXd& norm_in) {
  Eigen::VectorXd z(x.size() + 1);
  z.head(x.size()) = x.cwiseQuotient(norm_in);
  z[x.size()] = 1.0;
  return z;
}

// Far from every sample no field predicts: the prediction is the batch solution's, and the bound
// s^2 (1 + z^T P z) + (z^T (Ww - W))^2 with s^2 = rss / (S - (N + 1)), capped by the outputs'
// spread about it.
TEST(LwprLinearPrior, WhereNoFieldPredictsItIsTheBatchRidgeSolution) {
  for (int N : {2, 6, 21}) {
    SCOPED_TRACE(N);
    const std::vector<double> norm(static_cast<std::size_t>(N), 1.0);
    std::vector<double> scaled(static_cast<std::size_t>(N));
    for (int i = 0; i < N; ++i) scaled[static_cast<std::size_t>(i)] = 1.0 + 0.5 * i;
    for (const auto& norm_in : {norm, scaled}) {
      Linear L = learned(N, 3, 3000, 4.0, 11 + static_cast<unsigned>(N), norm_in);
      const Eigen::VectorXd ni = Eigen::Map<const Eigen::VectorXd>(norm_in.data(), N);
      const Batch B = batch(L, ni);
      const auto diag = L.model.diagnostics();
      std::mt19937_64 rng(5);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      int far = 0, wider = 0;
      for (int q = 0; q < 40; ++q) {
        Eigen::VectorXd x(N);
        for (int i = 0; i < N; ++i) x[i] = (u(rng) < 0 ? -1.0 : 1.0) * (1.0 + i) * (q < 20 ? 1.5 + 0.5 * std::abs(u(rng)) : 6.0);  // outside the box, and far
        const auto pr = L.model.predict(x);
        if (!no_field(L.model, x)) continue;  // a field reaches it: not this test's case
        ++far;
        const Eigen::VectorXd z = z_of(x, ni);
        for (int d = 0; d < 3; ++d) {
          const double ylin = B.mean(z, d);
          const double sl = std::sqrt(B.var(z, d, 3000)), sy = std::sqrt(diag.var_y[d]);
          if (sl < sy) {
            EXPECT_NEAR(pr.y[d], ylin, 1e-8 * (1.0 + std::abs(ylin))) << "query " << q << " output " << d;
            EXPECT_NEAR(pr.conf[d], sl, 1e-7 * sl) << "query " << q << " output " << d;
          } else {
            EXPECT_EQ(pr.y[d], diag.mean_y[d]);
            ++wider;
          }
        }
      }
      EXPECT_GE(far, 30) << "the test needs queries no field reaches";
      EXPECT_EQ(wider, 0) << "on samples of a linear function the linear prior is the narrower everywhere";
    }
  }
}

// On a linear function with Gaussian noise the prior's bound is calibrated where no field
// predicts: fresh noisy samples of the function, away from the samples learned, err by the noise
// and the weights' error, within 1 sigma about 68 % of the time and within 2 sigma about 95 %
// (over several functions and sample sizes).
TEST(LwprLinearPrior, ItsBoundIsCalibratedOnFreshSamples) {
  const int N = 4, M = 2;
  long in1 = 0, in2 = 0, n = 0;
  for (unsigned seed : {3u, 4u, 5u, 6u})
    for (int S : {60, 400}) {
      Linear L = learned(N, M, S, 4.0, seed);
      std::mt19937_64 rng(99 + seed);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      std::normal_distribution<double> noise(0.0, 0.05);
      for (int q = 0; q < 500; ++q) {
        Eigen::VectorXd x(N);
        for (int i = 0; i < N; ++i) x[i] = u(rng) * (1.0 + i) * 3.0;  // mostly outside the box: no field
        if (!no_field(L.model, x)) continue;
        const auto pr = L.model.predict(x);
        for (int d = 0; d < M; ++d) {
          const double e = std::abs(L.A.row(d).dot(x) + L.b[d] + noise(rng) - pr.y[d]);
          in1 += e <= pr.conf[d];
          in2 += e <= 2.0 * pr.conf[d];
          ++n;
        }
      }
    }
  ASSERT_GT(n, 4000);
  EXPECT_NEAR(static_cast<double>(in1) / n, 0.6827, 0.04);
  EXPECT_NEAR(static_cast<double>(in2) / n, 0.9545, 0.03);
}

// Samples along one line in the input space pin the linear prior only along it: off the line its
// bound is wider than the outputs' spread, and there the prediction and bound are the outputs'
// mean and spread, as without the linear prior; on the line, the linear prior's.
TEST(LwprLinearPrior, WhereItIsWiderThanTheOutputsSpreadTheSpreadIsUsed) {
  Params p(3, 1);
  p.conf_extrapolation = 4;
  p.init_D = Eigen::MatrixXd::Identity(3, 3) * 25.0;
  Model m(p);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Vector3d dir(1.0, 2.0, -1.0);
  for (int s = 0; s < 2000; ++s) {
    const double t = u(rng);
    m.update(Eigen::Vector3d(dir * t), Eigen::VectorXd::Constant(1, 4.0 * t + 1.0 + noise(rng)));
  }
  const auto diag = m.diagnostics();
  const Eigen::Vector3d on = dir * 5.0, off = dir * 0.3 + Eigen::Vector3d(30.0, -20.0, -10.0);
  ASSERT_TRUE(no_field(m, on) && no_field(m, off));
  const auto a = m.predict(on), b = m.predict(off);
  EXPECT_NEAR(a.y[0], 21.0, 0.05) << "along the line: the linear prior";
  EXPECT_LT(a.conf[0], 0.2);
  EXPECT_EQ(b.y[0], diag.mean_y[0]) << "off it: the outputs' mean";
  EXPECT_DOUBLE_EQ(b.conf[0], std::sqrt(diag.var_y[0]));
  std::vector<double> x(off.data(), off.data() + 3), y(1), J(3), c(1), Jc(3);
  m.predict_jacobian(x, y, J, c, Jc);
  EXPECT_EQ(y[0], b.y[0]);
  EXPECT_EQ(c[0], b.conf[0]);
  for (double v : J) EXPECT_EQ(v, 0.0);
}

// predict_jacobian: the same prediction and bound as predict, J = dy/dx and dconf/dx by central
// differences, where no field predicts and where the linear prior's cap binds a field's bound.
TEST(LwprLinearPrior, TheJacobiansMatchCentralDifferences) {
  const int N = 3, M = 2;
  Linear L = learned(N, M, 2500, 4.0, 8);
  std::vector<Eigen::VectorXd> queries;
  for (double s : {2.0, 4.0, 1.15, 1.1}) queries.push_back(Eigen::Vector3d(0.9, -1.8, 2.7) * s);
  int far = 0, near = 0;
  for (const auto& xq : queries) {
    std::vector<double> x(xq.data(), xq.data() + N), y(M), J(M * N), c(M), Jc(M * N);
    L.model.predict_jacobian(x, y, J, c, Jc);
    std::vector<double> yp(M), cp(M);
    L.model.predict(x, yp, cp);
    const bool none = no_field(L.model, xq);
    far += none;
    near += !none;
    for (int d = 0; d < M; ++d) {
      EXPECT_NEAR(y[d], yp[d], 1e-12 * (1 + std::abs(yp[d])));
      EXPECT_NEAR(c[d], cp[d], 1e-12 * (1 + cp[d]));
      for (int i = 0; i < N; ++i) {
        const double h = 1e-5;
        std::vector<double> xp = x, xm = x, yy(M), c1(M), c2(M), y1(M), y2(M);
        xp[i] += h;
        xm[i] -= h;
        L.model.predict(xp, y1, c1);
        L.model.predict(xm, y2, c2);
        const double fy = (y1[d] - y2[d]) / (2 * h), fc = (c1[d] - c2[d]) / (2 * h);
        EXPECT_NEAR(J[d + i * M], fy, 1e-5 * (1 + std::abs(fy))) << "J, output " << d << ", input " << i << (none ? " (no field)" : "");
        EXPECT_NEAR(Jc[d + i * M], fc, 1e-5 * (1 + std::abs(fc))) << "J_conf, output " << d << ", input " << i << (none ? " (no field)" : "");
      }
    }
  }
  EXPECT_GE(far, 2);
}

// Files (format 8) keep the prior bit for bit; a copy for prediction predicts as the model does;
// a loaded model goes on learning as the saved one.
TEST(LwprLinearPrior, FilesAndCopiesKeepItBitForBit) {
  Linear L = learned(6, 2, 1500, 4.0, 21);
  const std::string text = L.model.to_text();
  EXPECT_EQ(text.rfind("alm-lwpr 8\n", 0), 0u);
  EXPECT_NE(text.find("\nlinear_n 1500\n"), std::string::npos);
  EXPECT_NE(text.find("\nlinear_Pm "), std::string::npos);
  EXPECT_NE(text.find("\nlinear_Ww "), std::string::npos);
  Model back = Model::from_text(text, "mem");
  EXPECT_EQ(back.to_text(), text);
  Model copy(L.model.params());
  L.model.copy_for_prediction(copy);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(6, -9.0, 14.0);
  const auto a = L.model.predict(x), b = back.predict(x), c = copy.predict(x);
  EXPECT_TRUE(no_field(L.model, x));
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.conf, b.conf);
  EXPECT_EQ(a.y, c.y);
  EXPECT_EQ(a.conf, c.conf);
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(2, 0.5);
  L.model.update(x, y);
  back.update(x, y);
  EXPECT_EQ(back.to_text(), L.model.to_text());
  // a damaged prior is refused naming the key
  std::string bad = text;
  const std::string good_n = "\nlinear_n 1500\n";
  bad.replace(bad.find(good_n), good_n.size(), "\nlinear_n -3\n");
  bad = resigned(bad);
  try {
    (void)Model::from_text(bad, "m.alm");
    ADD_FAILURE() << "a negative linear_n was accepted";
  } catch (const alm::lwpr::Error& e) {
    EXPECT_NE(std::string(e.what()).find("linear_n"), std::string::npos) << e.what();
  }
  // ... and so are a negative residual sum, an asymmetric P or Pm and a weak weight that is not
  // a number: the line's k-th number replaced
  auto damaged = [&](const std::string& key, int k, const std::string& value) {
    std::string t = text;
    const std::size_t at = t.find("\n" + key + " ") + key.size() + 2;
    std::size_t b = at;
    for (int i = 0; i < k; ++i) b = t.find(' ', b) + 1;
    const std::size_t e = t.find_first_of(" \n", b);
    return resigned(t.replace(b, e - b, value));
  };
  for (const auto& [key, k, value] : {std::tuple<std::string, int, std::string>{"linear_sse", 1, "-1"}, {"linear_P", 1, "12345"}, {"linear_Pm", 1, "12345"}, {"linear_Ww", 2, "nan"}}) {
    try {
      (void)Model::from_text(damaged(key, k, value), "m.alm");
      ADD_FAILURE() << key << " damaged was accepted";
    } catch (const alm::lwpr::Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// A file of formats 4-7 has one ridge: its Pm is derived from P on load, (P^-1 + (1 - 1e-3) I)^-1.
// A model's own file with linear_Pm and linear_Ww taken out (and marked format 7) is read with the
// Pm the recursion made from the same samples, to rounding, W_w = W, and the same predictions.
TEST(LwprLinearPrior, AFileWithOneRidgeIsReadWithTheSecondDerived) {
  Linear L = learned(6, 2, 1500, 4.0, 23);
  const std::string text = L.model.to_text();
  auto line = [](const std::string& t, const std::string& key) {
    const std::size_t at = t.find("\n" + key + " ") + 1;
    return t.substr(at, t.find('\n', at) + 1 - at);
  };
  auto numbers = [&](const std::string& t, const std::string& key) {
    std::istringstream in(line(t, key).substr(key.size() + 1));
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    return v;
  };
  std::string old = text;
  for (const std::string key : {"linear_Pm", "linear_Ww"}) old.erase(old.find(line(old, key)), line(old, key).size());
  old.replace(0, std::string("alm-lwpr 8").size(), "alm-lwpr 7");
  const Model back = Model::from_text(resigned(old), "old.alm");
  const std::string again = back.to_text();
  const auto want = numbers(text, "linear_Pm"), got = numbers(again, "linear_Pm");
  ASSERT_EQ(got.size(), want.size());
  ASSERT_EQ(want.size(), 49u);
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-9 * (1.0 + std::abs(want[i]))) << "Pm entry " << i;
  EXPECT_EQ(numbers(again, "linear_Ww"), numbers(text, "linear_W"));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(6, -9.0, 14.0);
  EXPECT_TRUE(no_field(L.model, x));
  EXPECT_EQ(back.predict(x).y, L.model.predict(x).y);
}

// Switching the term on starts the prior afresh: until it has seen 2 (N + 1) samples the prediction
// where no field predicts is the outputs' mean, as before; then the linear prior's. Switching it
// off drops it (files of format 2, as before). At N > 64 it stays off.
TEST(LwprLinearPrior, SwitchingTheTermOnStartsItAfreshAndWideInputsLeaveItOff) {
  Linear L = learned(2, 1, 600, 0.0, 4);
  const Eigen::VectorXd far = Eigen::Vector2d(40.0, -70.0);
  EXPECT_EQ(L.model.predict(far).y[0], 0.0) << "without the term, as before";
  Params p = L.model.params();
  p.conf_extrapolation = 4;
  L.model.set_params(p);
  EXPECT_EQ(L.model.predict(far).y[0], L.model.diagnostics().mean_y[0]);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d G = kMeanLambda * Eigen::Matrix3d::Identity();  // the ridge solution's sums
  Eigen::Vector3d Zy = Eigen::Vector3d::Zero();
  auto learn = [&] {  // y = 2 x0 - x1 + 0.5, nearly exactly, over a wide box: the linear prior is narrow
    const Eigen::Vector2d x(10 * u(rng), 20 * u(rng));
    const double y = 2.0 * x[0] - x[1] + 0.5 + 1e-4 * u(rng);
    const Eigen::Vector3d z(x[0], x[1], 1.0);
    G += z * z.transpose(), Zy += z * y;
    L.model.update(x, Eigen::VectorXd::Constant(1, y));
  };
  // at (4, -7) no field reaches, and 7 samples pin the prior more tightly than the outputs' spread
  const Eigen::Vector2d out(4.0, -7.0);
  for (int s = 0; s < 6; ++s) learn();
  EXPECT_EQ(L.model.predict(out).y[0], L.model.diagnostics().mean_y[0]) << "6 samples after: not yet";
  learn();
  const double ridge = Eigen::Vector3d(out[0], out[1], 1.0).dot(G.ldlt().solve(Zy));
  EXPECT_NEAR(L.model.predict(out).y[0], ridge, 1e-9 * (1.0 + std::abs(ridge))) << "7 samples after: the linear prior";
  EXPECT_NEAR(ridge, 15.5, 1.0) << "the truth, less what the weights' ridge of one sample's worth holds back";
  p.conf_extrapolation = 0;
  L.model.set_params(p);
  EXPECT_EQ(L.model.to_text().rfind("alm-lwpr 2\n", 0), 0u);
  EXPECT_EQ(L.model.predict(far).y[0], 0.0);

  Params wide(65, 1);
  wide.conf_extrapolation = 4;
  Model w(wide);
  for (int s = 0; s < 300; ++s) w.update(Eigen::VectorXd::Constant(65, 0.01 * s), Eigen::VectorXd::Constant(1, 1.0 + 0.01 * s));
  EXPECT_EQ(w.predict(Eigen::VectorXd::Constant(65, 100.0)).y[0], w.diagnostics().mean_y[0]) << "N > 64: the outputs' mean";
  EXPECT_EQ(w.to_text().find("linear_P"), std::string::npos);
}

// A sample the recursion cannot take (its step would overflow) is left out and counted; the prior
// stays finite and goes on predicting.
TEST(LwprLinearPrior, ASampleItCannotTakeIsCountedAndLeftOut) {
  Linear L = learned(2, 1, 400, 4.0, 6);
  const auto before = L.model.diagnostics().rejected_updates;
  const Eigen::VectorXd far = Eigen::Vector2d(40.0, -70.0);
  const double y0 = L.model.predict(far).y[0];
  L.model.update(Eigen::Vector2d(1e160, -1e160), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_GT(L.model.diagnostics().rejected_updates, before);
  EXPECT_NE(L.model.to_text().find("\nlinear_n 400\n"), std::string::npos) << "the prior did not take it";
  const auto pr = L.model.predict(far);
  EXPECT_TRUE(std::isfinite(pr.y[0]) && std::isfinite(pr.conf[0]));
  EXPECT_NEAR(pr.y[0], y0, 1e-6 * (1 + std::abs(y0)));
  EXPECT_NO_THROW((void)Model::from_text(L.model.to_text(), "mem"));
}

}  // namespace

namespace {

// linear_blend: where fields predict, the product of their prediction and the linear prior's,
// each weighted by its inverse variance, then capped by the outputs' spread as every bound is;
// checked against the model without the blend and the batch solution, with its Jacobians by
// central differences, the prediction the same whether the bound is asked for or not, and files
// of format 5 bit for bit.
TEST(LwprLinearPrior, TheBlendIsTheProductOfTheFieldsAndTheLinearPrior) {
  const int N = 3, M = 2;
  Linear L = learned(N, M, 3000, 4.0, 13);
  Model blended = Model::from_text(L.model.to_text(), "mem");
  Params p = blended.params();
  p.linear_blend = true;
  blended.set_params(p);
  const Batch B = batch(L, Eigen::VectorXd::Ones(N));
  const auto diag = L.model.diagnostics();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, moved = 0;
  for (int q = 0; q < 200; ++q) {
    Eigen::VectorXd x(N);
    for (int i = 0; i < N; ++i) x[i] = u(rng) * (1.0 + i);
    if (no_field(L.model, x)) continue;
    const auto f = L.model.predict(x), b = blended.predict(x);
    const Eigen::VectorXd z = z_of(x, Eigen::VectorXd::Ones(N));
    for (int d = 0; d < M; ++d) {
      const double e0 = f.y[d] - diag.mean_y[d];
      if (!(f.conf[d] < std::sqrt(e0 * e0 + diag.var_y[d]) * (1 - 1e-9))) continue;  // the spread decided: not this check's case
      const double vf = f.conf[d] * f.conf[d], vl = B.var(z, d, 3000), S = vf + vl;
      const double yb = (f.y[d] * vl + B.mean(z, d) * vf) / S, e = yb - diag.mean_y[d];
      const double sb = std::min(std::sqrt(vf * vl / S), std::sqrt(e * e + diag.var_y[d]));
      EXPECT_NEAR(b.y[d], yb, 1e-9 * (1 + std::abs(yb))) << "query " << q << " output " << d;
      EXPECT_NEAR(b.conf[d], sb, 1e-9 * sb) << "query " << q << " output " << d;
      moved += std::abs(b.y[d] - f.y[d]) > 1e-6 * (1 + std::abs(f.y[d]));
      ++compared;
    }
    std::vector<double> y_only(M), xs(x.data(), x.data() + N);
    blended.predict(xs, y_only);
    EXPECT_EQ(Eigen::Map<Eigen::VectorXd>(y_only.data(), M), b.y) << "the prediction does not depend on whether the bound is asked for";
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(moved, compared / 4) << "the blend should move the fields' predictions";

  // Jacobians, inside the box (fields and the blend) and outside (the linear prior alone)
  for (const Eigen::Vector3d& xq : {Eigen::Vector3d(0.3, -0.7, 1.1), Eigen::Vector3d(-0.8, 1.5, -2.2), Eigen::Vector3d(2.0, -4.0, 6.0)}) {
    std::vector<double> x(xq.data(), xq.data() + N), y(M), J(M * N), c(M), Jc(M * N), yp(M), cp(M), y2(M), J2(M * N);
    blended.predict_jacobian(x, y, J, c, Jc);
    blended.predict(x, yp, cp);
    blended.predict_jacobian(x, y2, J2);
    for (int d = 0; d < M; ++d) {
      EXPECT_NEAR(y[d], yp[d], 1e-12 * (1 + std::abs(yp[d])));
      EXPECT_NEAR(c[d], cp[d], 1e-12 * (1 + cp[d]));
      EXPECT_EQ(y2[d], y[d]) << "the same with and without the bound";
      for (int i = 0; i < N; ++i) {
        EXPECT_EQ(J2[d + i * M], J[d + i * M]);
        const double h = 1e-5;
        std::vector<double> xp = x, xm = x, y1(M), c1(M), ym(M), cm(M);
        xp[i] += h;
        xm[i] -= h;
        blended.predict(xp, y1, c1);
        blended.predict(xm, ym, cm);
        const double fy = (y1[d] - ym[d]) / (2 * h), fc = (c1[d] - cm[d]) / (2 * h);
        EXPECT_NEAR(J[d + i * M], fy, 1e-5 * (1 + std::abs(fy))) << "J, output " << d << ", input " << i;
        EXPECT_NEAR(Jc[d + i * M], fc, 1e-5 * (1 + std::abs(fc))) << "J_conf, output " << d << ", input " << i;
      }
    }
  }

  const std::string text = blended.to_text();
  EXPECT_EQ(text.rfind("alm-lwpr 8\n", 0), 0u);
  EXPECT_NE(text.find("\nlinear_blend 1\n"), std::string::npos);
  const Model back = Model::from_text(text, "mem");
  EXPECT_TRUE(back.params().linear_blend);
  EXPECT_EQ(back.to_text(), text);
  EXPECT_NE(L.model.to_text().find("\nlinear_blend 0\n"), std::string::npos) << "without the blend";

  Params bad(2, 1);
  bad.linear_blend = true;
  try {
    bad.validate();
    ADD_FAILURE() << "linear_blend without conf_extrapolation was accepted";
  } catch (const alm::lwpr::Error& e) {
    EXPECT_NE(std::string(e.what()).find("linear_blend"), std::string::npos) << e.what();
  }
}

}  // namespace
