// The live view paints as trusted exactly what the run trusts: the band of the learned model is
// green where the trust rule passes, with either bound (confidence = "sigma" or "interval").
#include "band.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using alm::explore::TrustRule;

std::vector<bool> painted(const std::vector<double>& conf, const TrustRule& rule) {
  std::vector<double> lo, hi;
  for (double c : conf) lo.push_back(1.0 - c), hi.push_back(1.0 + c);
  const auto band = alm::viewer::trusted_band(lo, hi, conf, rule);
  std::vector<bool> out;
  for (std::size_t i = 0; i < conf.size(); ++i) {
    const bool drawn = !std::isnan(band.lo[i]);
    EXPECT_EQ(drawn, !std::isnan(band.hi[i]));
    if (drawn) {
      EXPECT_EQ(band.lo[i], lo[i]);
      EXPECT_EQ(band.hi[i], hi[i]);
    }
    out.push_back(drawn);
  }
  return out;
}

TEST(ViewerBand, IsTrustedWhereTheRunsTrustRulePassesWithEitherBound) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> conf = {0.2, 0.5, 0.75, 1.0, 1.5, inf, NAN};
  // theta = 1: sigma < 1 is trusted; with the interval, 2 sigma < 1 (the live view used to paint
  // 0.5 and 0.75 as trusted here, which the controller did not trust)
  EXPECT_EQ(painted(conf, TrustRule{1.0, false}), (std::vector<bool>{true, true, true, false, false, false, false}));
  EXPECT_EQ(painted(conf, TrustRule{1.0, true}), (std::vector<bool>{true, false, false, false, false, false, false}));
  for (bool interval : {false, true})
    for (double c : conf) {
      const TrustRule rule{1.0, interval};
      EXPECT_EQ(painted({c}, rule).front(), rule.trusted(Eigen::VectorXd::Constant(1, c))) << c << " " << interval;
    }
}

}  // namespace
