// What a batch of samples would teach a learner (learn::Learner::information_gain), the measure
// info_gain chooses by: exact for SSGP (checked against the model actually taught the batch),
// an approximation for LWPR (checked for the properties it promises), and LWPR's activations
// that it reads (checked against the fields themselves).
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/ssgp_learner.hpp>
#include <alm/lwpr.hpp>
#include <alm/ssgp.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ssgp_support.hpp"

namespace {

using alm::learn::Samples;

// The predictive variance summed over the reference points and the outputs.
double total_variance(const alm::ssgp::Model& m, const Eigen::MatrixXd& reference) {
  double v = 0;
  for (Eigen::Index r = 0; r < reference.cols(); ++r) v += m.predict(reference.col(r)).std.squaredNorm();
  return v;
}

Eigen::MatrixXd points(Stream& s, int n) {
  Eigen::MatrixXd x(3, n);
  for (int k = 0; k < n; ++k) x.col(k) = s.x();
  return x;
}

TEST(InformationGain, SsgpsIsTheVarianceTheBatchActuallyRemoves) {
  Stream s;
  alm::ssgp::Model m(small());
  feed(m, s, 200);
  const Eigen::MatrixXd reference = points(s, 40);
  const Eigen::MatrixXd near = points(s, 12);
  Eigen::MatrixXd far = points(s, 12);
  far.array() += 4.0;  // where the model has seen nothing
  const std::vector<double> r = m.variance_reduction({{near, 1.0}, {far, 1.0}, {near, 3.0}}, reference);
  ASSERT_EQ(r.size(), 3u);
  // taught the batch (the outputs do not matter to the variance), the model's variance falls by it
  const std::vector<std::tuple<const Eigen::MatrixXd*, int, double>> cases{{&near, 1, r[0]}, {&far, 1, r[1]}, {&near, 3, r[2]}};
  for (const auto& [batch, times, expect] : cases) {
    alm::ssgp::Model taught = m;
    for (int t = 0; t < times; ++t)
      for (Eigen::Index k = 0; k < batch->cols(); ++k) taught.update(batch->col(k), Eigen::VectorXd::Constant(2, 0.3 * static_cast<double>(k)));
    const double removed = total_variance(m, reference) - total_variance(taught, reference);
    EXPECT_NEAR(expect, removed, 1e-9 * total_variance(m, reference)) << times;
  }
  EXPECT_GT(r[0], 0.0);
  EXPECT_GT(r[2], r[0]);  // three times the same samples teach more, and less than three times as much
  EXPECT_LT(r[2], 3.0 * r[0]);
  EXPECT_LT(r[1], r[0]);  // samples far from the reference teach it little
}

// The weighted reduction: each reference point's own reduction (checked on a model taught the
// batch) times its variance now over the reference's mean variance; a batch near the least-known
// reference points gains more by it than by the plain sum.
TEST(InformationGain, SsgpsWeightedReductionWeighsEachPointByItsVariance) {
  Stream s;
  alm::ssgp::Model m(small());
  feed(m, s, 200);
  Eigen::MatrixXd reference = points(s, 20);
  reference.rightCols(5).array() += 2.0;  // five reference points the model knows less
  const Eigen::MatrixXd near = points(s, 12);
  Eigen::MatrixXd off = near;
  off.array() += 2.0;
  std::vector<double> weighted;
  const std::vector<double> plain = m.variance_reduction({{near, 1.0}, {off, 1.0}}, reference, &weighted);
  ASSERT_EQ(weighted.size(), 2u);
  double mean = 0;
  for (Eigen::Index r = 0; r < reference.cols(); ++r) mean += m.predict(reference.col(r)).std.squaredNorm();
  mean /= static_cast<double>(reference.cols());
  for (const auto& [batch, expect] : std::vector<std::pair<const Eigen::MatrixXd*, double>>{{&near, weighted[0]}, {&off, weighted[1]}}) {
    alm::ssgp::Model taught = m;
    for (Eigen::Index k = 0; k < batch->cols(); ++k) taught.update(batch->col(k), Eigen::VectorXd::Constant(2, 0.1));
    double sum = 0;
    for (Eigen::Index r = 0; r < reference.cols(); ++r) {
      const double before = m.predict(reference.col(r)).std.squaredNorm(), after = taught.predict(reference.col(r)).std.squaredNorm();
      sum += (before - after) * before / mean;
    }
    EXPECT_NEAR(expect, sum, 1e-9 * mean * static_cast<double>(reference.cols()));
  }
  EXPECT_GT(weighted[1] / plain[1], weighted[0] / plain[0]);
}

TEST(InformationGain, SsgpBeforeItsStartBoundsEverythingOnceTheBatchStartsIt) {
  Stream s;
  alm::learn::SsgpLearner learner(small());  // init_samples 25
  const Eigen::MatrixXd reference = points(s, 5);
  const auto g = learner.information_gain({Samples{points(s, 10), 1.0}, Samples{points(s, 10), 3.0}}, reference);
  EXPECT_EQ(g[0].newly_bounded, 0.0);
  EXPECT_EQ(g[1].newly_bounded, 10.0);  // 30 samples start the model: 5 points x 2 outputs
  EXPECT_THROW(learner.information_gain({Samples{Eigen::MatrixXd::Zero(2, 3), 1.0}}, reference), std::invalid_argument);
}

// A 2 -> 1 LWPR model that has learned the square [-1, 1]^2 only.
alm::lwpr::Model square_model() {
  alm::lwpr::Params p(2, 1);
  p.init_D = 4.0 * Eigen::MatrixXd::Identity(2, 2);
  alm::lwpr::Model m(p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 3000; ++t) {
    Eigen::VectorXd x(2);
    x << u(rng), u(rng);
    m.update(x, Eigen::VectorXd::Constant(1, std::sin(2 * x[0]) * x[1]));
  }
  return m;
}

TEST(Activations, AreTheFieldsKernelAboveTheCutoffAndNoneIsMissed) {
  const alm::lwpr::Model m = square_model();
  std::vector<alm::lwpr::Model::Activation> act;
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.2, -0.3), Eigen::Vector2d(0.9, 0.9), Eigen::Vector2d(1.5, 0.0)}) {
    m.activations(std::span<const double>(x.data(), 2), 0, act);
    std::vector<double> w(static_cast<std::size_t>(m.num_fields(0)), 0.0);
    for (const auto& a : act) w[static_cast<std::size_t>(a.field)] = a.w;
    int active = 0;
    for (int k = 0; k < m.num_fields(0); ++k) {
      const auto f = m.field(0, k);
      const Eigen::VectorXd d = x - f.centre;  // norm_in = 1
      const double expect = std::exp(-0.5 * d.dot(f.metric * d));
      if (expect > 0.001) ++active;
      EXPECT_NEAR(w[static_cast<std::size_t>(k)], expect > 0.001 ? expect : 0.0, 1e-12) << k;
    }
    EXPECT_EQ(static_cast<int>(act.size()), active);
  }
  const double bad[1] = {0};
  EXPECT_THROW(m.activations(std::span<const double>(bad, 1), 0, act), alm::lwpr::Error);
}

TEST(InformationGain, LwprsApproximationTeachesWhereTheBatchIsAndBoundsTheUnknownItReaches) {
  alm::learn::LwprLearner learner(square_model());
  Eigen::MatrixXd inside(2, 4), outside(2, 4);
  inside << 0.5, 0.55, 0.6, 0.65, 0.5, 0.5, 0.5, 0.5;
  outside = inside.array() + 3.0;  // around (3.5, 3.5): no field reaches it
  // a batch at the reference teaches it more than one elsewhere in the square
  Eigen::MatrixXd elsewhere = inside;
  elsewhere.row(0).array() -= 1.2;
  auto g = learner.information_gain({Samples{inside, 5.0}, Samples{elsewhere, 5.0}}, inside);
  EXPECT_EQ(g[0].newly_bounded, 0.0);
  EXPECT_GT(g[0].variance_reduction, g[1].variance_reduction);
  EXPECT_GT(g[0].variance_reduction, 0.0);
  // where nothing is known, enough samples there bound it, too few or ones elsewhere do not
  g = learner.information_gain({Samples{outside, 5.0}, Samples{outside, 0.5}, Samples{inside, 5.0}}, outside);
  EXPECT_EQ(g[0].newly_bounded, 4.0);
  EXPECT_EQ(g[1].newly_bounded, 0.0);
  EXPECT_EQ(g[2].newly_bounded, 0.0);
  EXPECT_TRUE(g[2] < g[0]);
  EXPECT_THROW(learner.information_gain({Samples{Eigen::MatrixXd::Zero(3, 1), 1.0}}, inside), std::invalid_argument);
  // weighted: each reference point's reduction times its variance over the mean; with one point
  // the weight is 1, and a batch at the square's least-known reference point gains most by it
  const Eigen::MatrixXd one = inside.leftCols(1);
  g = learner.information_gain({Samples{inside, 5.0}}, one);
  EXPECT_NEAR(g[0].weighted_reduction, g[0].variance_reduction, 1e-12 * g[0].variance_reduction);
  Eigen::MatrixXd spread(2, 8);
  for (int k = 0; k < 8; ++k) spread.col(k) << -0.9 + 0.25 * k, 0.0;
  Eigen::VectorXd variance(8);
  for (int k = 0; k < 8; ++k) variance[k] = learner.predict(spread.col(k)).conf.squaredNorm();
  Eigen::Index most = 0, least = 0;
  variance.maxCoeff(&most);
  variance.minCoeff(&least);
  ASSERT_GT(variance[most], variance[least]);
  g = learner.information_gain({Samples{spread.col(most), 5.0}, Samples{spread.col(least), 5.0}}, spread);
  EXPECT_GT(g[0].weighted_reduction / g[0].variance_reduction, g[1].weighted_reduction / g[1].variance_reduction);
}


// LWPR keeps what it read of the reference points between two calls (a screened choice asks
// twice) and reads them again after an update: its answers are those of a learner that never
// asked before, before and after the update.
TEST(InformationGain, LwprReadsTheReferenceAgainAfterAnUpdate) {
  alm::learn::LwprLearner learner(square_model());
  Eigen::MatrixXd reference(2, 3), batch(2, 2);
  reference << 0.5, 0.9, 1.4, 0.5, 0.9, 1.4;
  batch << 0.95, 1.3, 0.95, 1.3;
  auto same = [](const std::vector<alm::learn::InformationGain>& a, const std::vector<alm::learn::InformationGain>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].newly_bounded, b[k].newly_bounded);
      EXPECT_EQ(a[k].variance_reduction, b[k].variance_reduction);
      EXPECT_EQ(a[k].weighted_reduction, b[k].weighted_reduction);
    }
  };
  const auto before = learner.information_gain({Samples{batch, 5.0}}, reference);
  same(learner.information_gain({Samples{batch, 5.0}}, reference), before);
  Eigen::MatrixXd other = reference;
  other(0, 0) = -0.5;  // another reference: read afresh
  same(learner.information_gain({Samples{batch, 5.0}}, other), alm::learn::LwprLearner(square_model()).information_gain({Samples{batch, 5.0}}, other));
  for (int t = 0; t < 400; ++t) {  // teach it around (1.2, 1.2), where the square ends
    const double a = 1.0 + 0.4 * (t % 20) / 20.0, b = 1.0 + 0.4 * (t / 20) / 20.0;
    learner.update(Eigen::Vector2d(a, b), Eigen::VectorXd::Constant(1, std::sin(2 * a) * b));
  }
  const auto after = learner.information_gain({Samples{batch, 5.0}}, reference);
  const auto fresh = learner.clone()->information_gain({Samples{batch, 5.0}}, reference);
  same(after, fresh);
  EXPECT_NE(after[0].variance_reduction + after[0].newly_bounded, before[0].variance_reduction + before[0].newly_bounded);
}

}  // namespace
