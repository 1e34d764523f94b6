// The calibrated bound's extrapolation term (conf_extrapolation, docs/confidence.md,
// "Extrapolation"): on a trajectory the model never saw, the bound widens where the fields'
// projections leave much of the query unexplained, far more than on the movement it learned;
// the term never narrows the bound below the outputs' spread, and where no field predicts the
// bound is that spread; files keep it (format 3, and 2 without it, as before); bad
// values are refused by name.
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;

// joints-J trained on one trajectory (seed 1), the settings of python/alm_new_movements.py
// offset: added to every output (joints-J is horizontal: its torques have nearly no mean)
Model trained(int J, double offset = 0.0) {
  const auto s = streams::make("joints-" + std::to_string(J), 8000, 1);
  Params p(s.n_in, s.n_out);
  p.set("init_D", "0.5");
  std::string norm;
  for (const char* scale : {"1", "3", "10"})
    for (int j = 0; j < J; ++j) norm += (norm.empty() ? "" : ",") + std::string(scale);
  p.set("norm_in", norm);
  Model m(p);
  std::vector<double> y(static_cast<std::size_t>(s.n_out));
  for (const auto& r : s.rows) {
    for (int d = 0; d < s.n_out; ++d) y[static_cast<std::size_t>(d)] = r[static_cast<std::size_t>(s.n_in + d)] + offset * (d % 2 ? -1.0 : 1.0);
    m.update(std::span<const double>(r.data(), static_cast<std::size_t>(s.n_in)), std::span<const double>(y));
  }
  return m;
}

struct Coverage {
  double within1 = 0, ratio = 0;  // share within 1 sigma; median of conf(a) / conf(0)
};

// The same model's bound with conf_extrapolation a against a = 0, on the test rows of `seed`.
Coverage measure(Model& m, double a, std::uint64_t seed) {
  const auto test = streams::make("joints-" + std::to_string(m.n_out()), 8000, seed, true);
  const int N = m.n_in(), M = m.n_out();
  std::vector<double> y(M), c0(M), c1(M), ratios;
  long in = 0, n = 0;
  Params p = m.params();
  const auto diag = m.diagnostics();
  for (const auto& r : test.rows) {
    const std::span<const double> x(r.data(), static_cast<std::size_t>(N));
    p.conf_extrapolation = 0;
    m.set_params(p);
    m.predict(x, y, c0);
    p.conf_extrapolation = a;
    m.set_params(p);
    m.predict(x, y, c1);
    for (int d = 0; d < M; ++d) {
      if (!std::isfinite(c0[d])) continue;
      const double e = y[d] - diag.mean_y[d], prior = std::sqrt(e * e + diag.var_y[d]);
      if (a > 0) {
        EXPECT_GE(c1[d], std::min(c0[d], prior)) << "the term only widens the bound, up to the outputs' spread";
        EXPECT_LE(c1[d], prior);
      }
      ratios.push_back(c1[d] / c0[d]);
      ++n;
      in += std::abs(y[d] - r[N + d]) <= c1[d];
    }
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return {static_cast<double>(in) / static_cast<double>(n), ratios[ratios.size() / 2]};
}

// Measured (a = 4, 8,000 samples): the median bound widens 3.3-4.5 times on a new trajectory,
// 2.0-2.7 times on the learned one (the outputs' spread caps the widest); within 1 sigma on the
// new ones 0.11-0.23 -> 0.44-0.60.
TEST(LwprExtrapolation, WidensTheBoundOnANewTrajectoryFarMoreThanOnTheLearnedOne) {
  for (int J : {2, 3}) {
    SCOPED_TRACE(J);
    Model m = trained(J);
    const Coverage off = measure(m, 0.0, 2), seen = measure(m, 4.0, 1);
    for (std::uint64_t s : {2, 7}) {
      const Coverage with = measure(m, 4.0, s), without = measure(m, 0.0, s);
      EXPECT_GT(with.ratio, 1.25 * seen.ratio) << "seed " << s;
      EXPECT_GT(with.within1, without.within1 + 0.2) << "seed " << s;
      std::printf("joints-%d, seed %d: within 1 sigma %.3f -> %.3f (median widening %.2f; %.2f on the learned trajectory)\n", J,
                  static_cast<int>(s), without.within1, with.within1, with.ratio, seen.ratio);
    }
    EXPECT_EQ(off.ratio, 1.0);
  }
}

// The term changes the bound only: where a field predicts, the prediction is the same bit for bit
// with it and without it (without it predict makes two fields' local predictions at once, with it
// one after the other, keeping what the term reads).
TEST(LwprExtrapolation, ThePredictionIsTheSameBitForBitWithAndWithoutTheTerm) {
  for (int J : {2, 5}) {
    Model m = trained(J);
    const auto test = streams::make("joints-" + std::to_string(J), 3000, 2, true);
    const int N = m.n_in(), M = m.n_out();
    std::vector<double> y0(M), c0(M), y1(M), c1(M);
    Params p = m.params();
    long compared = 0;
    for (const auto& r : test.rows) {
      const std::span<const double> x(r.data(), static_cast<std::size_t>(N));
      p.conf_extrapolation = 0;
      m.set_params(p);
      m.predict(x, y0, c0);
      p.conf_extrapolation = 4;
      m.set_params(p);
      m.predict(x, y1, c1);
      for (int d = 0; d < M; ++d)
        if (std::isfinite(c0[d])) {
          ASSERT_EQ(y0[d], y1[d]) << "joints-" << J << " output " << d;
          ++compared;
        }
    }
    EXPECT_GT(compared, 1000) << "joints-" << J;
  }
}

// Where no field predicts, the bound with the term is the outputs' own spread about the prediction
// 0, sqrt(mean_y^2 + var_y) (without it: infinite); before any sample it stays infinite.
TEST(LwprExtrapolation, WhereNoFieldPredictsThePredictionAndBoundAreTheOutputsMeanAndSpread) {
  Model m = trained(2, 3.0);
  const auto diag = m.diagnostics();
  const std::vector<double> far = {1e4, -1e4, 3e4, 3e4, -1e5, 1e5};  // no field within reach
  std::vector<double> y(2), c(2), J(12), Jc(12);
  m.predict(far, y, c);
  EXPECT_TRUE(std::isinf(c[0]) && std::isinf(c[1])) << "without the term, as before";
  EXPECT_EQ(y, std::vector<double>(2, 0.0)) << "without the term, as before";
  Params p = m.params();
  p.conf_extrapolation = 4;
  m.set_params(p);
  m.predict(far, y, c);
  for (int d = 0; d < 2; ++d) {
    EXPECT_GT(std::abs(diag.mean_y[d]), 1.0) << "the test needs outputs with a mean";
    EXPECT_EQ(y[d], diag.mean_y[d]) << d;
    EXPECT_GT(diag.var_y[d], 0.0);
    EXPECT_DOUBLE_EQ(c[d], std::sqrt(diag.var_y[d])) << d;
  }
  std::vector<double> y_only(2);
  m.predict(far, y_only);
  EXPECT_EQ(y_only, y) << "the prediction does not depend on whether the bound is asked for";
  std::vector<double> yj(2), cj(2);
  m.predict_jacobian(far, yj, J, cj, Jc);
  EXPECT_EQ(yj, y);
  EXPECT_EQ(cj, c);
  for (double v : J) EXPECT_EQ(v, 0.0);
  for (double v : Jc) EXPECT_EQ(v, 0.0);
  m.predict_jacobian(far, yj, J);
  EXPECT_EQ(yj, y);

  // Nearer, the fields extrapolate far beyond anything seen and the cap is sqrt((yhat - mean_y)^2
  // + var_y), with its gradient (central differences)
  const std::vector<double> near = {50, -50, 80, 80, -90, 90};
  m.predict_jacobian(near, y, J, cj, Jc);
  for (int d = 0; d < 2; ++d) {
    const double e = y[d] - diag.mean_y[d];
    EXPECT_DOUBLE_EQ(cj[d], std::sqrt(e * e + diag.var_y[d])) << d;
    for (int i = 0; i < 6; ++i) {
      const double h = 1e-4 * std::max(1.0, std::abs(near[i]));
      std::vector<double> xp = near, xm = near, yy(2), cp(2), cm(2);
      xp[i] += h;
      xm[i] -= h;
      m.predict(xp, yy, cp);
      m.predict(xm, yy, cm);
      const double fd = (cp[d] - cm[d]) / (2 * h);
      EXPECT_NEAR(Jc[d + 2 * i], fd, 1e-5 * (1 + std::abs(fd))) << d << ", " << i;
    }
  }

  Params q(6, 2);
  q.conf_extrapolation = 4;
  const Model empty(q);
  empty.predict(far, y, c);
  EXPECT_TRUE(std::isinf(c[0]) && std::isinf(c[1])) << "no sample, no spread to speak of";
  EXPECT_EQ(y, std::vector<double>(2, 0.0)) << "no sample, no mean";
}

TEST(LwprExtrapolation, FilesKeepItAndOldFilesReadAsBefore) {
  Model m = trained(2);
  const std::string plain = m.to_text();
  EXPECT_EQ(plain.rfind("alm-lwpr 2\n", 0), 0u) << "a model without the term is written as before";
  Params p = m.params();
  p.conf_extrapolation = 4;
  m.set_params(p);
  const std::string text = m.to_text();
  EXPECT_EQ(text.rfind("alm-lwpr 8\n", 0), 0u);
  EXPECT_NE(text.find("\nconf_extrapolation 4\n"), std::string::npos);
  const Model back = Model::from_text(text, "mem");
  EXPECT_EQ(back.params().conf_extrapolation, 4.0);
  EXPECT_EQ(back.to_text(), text);
  const std::vector<double> x = {0.5, -0.3, 1.0, 0.2, -2.0, 3.0};
  std::vector<double> y(2), c(2), yb(2), cb(2);
  m.predict(x, y, c);
  back.predict(x, yb, cb);
  EXPECT_EQ(c, cb);
  EXPECT_EQ(Model::from_text(plain, "mem").params().conf_extrapolation, 0.0);
}

TEST(LwprExtrapolation, BadValuesAreRefusedByName) {
  auto refused = [](const std::string& value, const std::string& model) -> std::string {
    Params p(2, 1);
    try {
      p.set("confidence_model", model);
      p.set("conf_extrapolation", value);
      p.validate();
    } catch (const alm::lwpr::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(refused("4", "calibrated"), "");
  EXPECT_NE(refused("-1", "calibrated").find("'conf_extrapolation' must be in [0, 1e+06]"), std::string::npos) << refused("-1", "calibrated");
  EXPECT_NE(refused("nan", "calibrated").find("conf_extrapolation"), std::string::npos);
  EXPECT_NE(refused("1", "reference").find("calibrated bound only"), std::string::npos);
  EXPECT_EQ(refused("0", "reference"), "");
}

}  // namespace
