// Jacobians of the prediction and of the confidence bound against central finite differences.
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;

struct Case {
  std::string stream;
  bool diag_only;
  alm::lwpr::Kernel kernel;
  double extrapolation = 0;  ///< conf_extrapolation; > 0: checked on another trajectory, where the term is not 0
};

Model trained(const Case& c) {
  const auto s = streams::make(c.stream, 4000, 8);
  Params p(s.n_in, s.n_out);
  p.set("init_D", c.stream == "cross" ? "50" : "1");
  p.set("norm_in", c.stream == "cross" ? "1" : "1,1,2,2,8,8");
  p.diag_only = c.diag_only;
  p.kernel = c.kernel;
  p.conf_extrapolation = c.extrapolation;
  Model m(p);
  for (const auto& r : s.rows) {
    m.update(std::span<const double>(r.data(), static_cast<std::size_t>(s.n_in)),
             std::span<const double>(r.data() + s.n_in, static_cast<std::size_t>(s.n_out)));
  }
  return m;
}

class LwprJacobian : public ::testing::TestWithParam<Case> {};

TEST_P(LwprJacobian, MatchesFiniteDifferences) {
  const Case c = GetParam();
  const Model m = trained(c);
  const int N = m.n_in(), M = m.n_out();
  const double cutoff = 0.0;  // every trusted field counts, so the prediction is smooth
  const auto& rows = streams::make(c.stream, 4000, c.extrapolation > 0 ? 9 : 8).rows;
  std::vector<double> y(M), conf(M), J(M * N), Jc(M * N), J_only(M * N), yp(M), ym(M), cp(M), cm(M);
  int checked = 0, skipped = 0;
  for (int t = 0; t < 40; ++t) {
    std::vector<double> x(rows[static_cast<std::size_t>(t * 97)].begin(), rows[static_cast<std::size_t>(t * 97)].begin() + N);
    m.predict_jacobian(x, y, J, conf, Jc, cutoff);
    m.predict_jacobian(x, y, J_only, {}, {}, cutoff);
    for (std::size_t i = 0; i < J.size(); ++i) {  // same up to rounding: y_k is summed two ways
      EXPECT_NEAR(J[i], J_only[i], 1e-10 * (1 + std::abs(J[i]))) << "J must not depend on asking for conf";
    }
    std::vector<double> y_plain(M), c_plain(M);
    m.predict(x, y_plain, c_plain, {}, cutoff);
    for (int d = 0; d < M; ++d) {
      EXPECT_NEAR(y[d], y_plain[d], 1e-10 * (1 + std::abs(y[d])));
      if (std::isinf(c_plain[d]))
        EXPECT_TRUE(std::isinf(conf[d]));  // no field predicts here (a new trajectory)
      else
        EXPECT_NEAR(conf[d], c_plain[d], 1e-8 * c_plain[d]);
    }
    if (!std::isfinite(conf[0])) continue;
    for (int i = 0; i < N; ++i) {
      const double h = 1e-6 * m.params().norm_in[i];
      auto xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      m.predict(xp, yp, cp, {}, cutoff);
      m.predict(xm, ym, cm, {}, cutoff);
      for (int d = 0; d < M; ++d) {
        const double fd = (yp[d] - ym[d]) / (2 * h);
        const double fdc = (cp[d] - cm[d]) / (2 * h);
        // the extrapolation term's max(0, .) has a kink where a field's excess crosses 0: there
        // the one-sided differences disagree and no derivative exists to check
        if (c.extrapolation > 0 && std::abs((cp[d] - conf[d]) / h - (conf[d] - cm[d]) / h) > 1e-4 * (1 + std::abs(fdc))) {
          ++skipped;
          continue;
        }
        const double Jv = J[d + i * M], Jcv = Jc[d + i * M];
        EXPECT_NEAR(Jv, fd, 1e-5 * (1 + std::abs(fd))) << "dy" << d << "/dx" << i << " at row " << t;
        EXPECT_NEAR(Jcv, fdc, 1e-5 * (1 + std::abs(fdc))) << "dconf" << d << "/dx" << i << " at row " << t;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
  if (c.extrapolation > 0) {
    EXPECT_GT(checked, 4 * skipped) << "most points lie away from the term's kinks";
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, LwprJacobian,
                         ::testing::Values(Case{"cross", true, alm::lwpr::Kernel::gaussian}, Case{"cross", false, alm::lwpr::Kernel::gaussian},
                                           Case{"cross", true, alm::lwpr::Kernel::bisquare}, Case{"joints-2", true, alm::lwpr::Kernel::gaussian},
                                           Case{"joints-2", false, alm::lwpr::Kernel::gaussian},
                                           Case{"joints-2", true, alm::lwpr::Kernel::gaussian, 4.0},
                                           Case{"joints-2", false, alm::lwpr::Kernel::bisquare, 1.0}),
                         [](const auto& info) {
                           const Case& c = info.param;
                           std::string n = c.stream == "cross" ? "Cross" : "Joints2";
                           n += c.diag_only ? "Diag" : "Full";
                           n += c.kernel == alm::lwpr::Kernel::gaussian ? "Gaussian" : "BiSquare";
                           if (c.extrapolation > 0) n += "ExtrapolatingOnANewTrajectory";
                           return n;
                         });

TEST(LwprJacobianShapes, WrongSizesAreRefused) {
  Params p(2, 1);
  Model m(p);
  std::vector<double> x(2, 0.0), y(1), J(1), conf(1), Jc(2);
  EXPECT_THROW(m.predict_jacobian(x, y, J), alm::lwpr::Error);
  J.resize(2);
  EXPECT_THROW(m.predict_jacobian(x, y, J, {}, Jc), alm::lwpr::Error);  // J_conf without conf
  EXPECT_NO_THROW(m.predict_jacobian(x, y, J, conf, Jc));
  EXPECT_TRUE(std::isinf(conf[0]));
  EXPECT_EQ(J[0], 0.0);
}

}  // namespace
