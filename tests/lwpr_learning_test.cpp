// Learning behaviour: accuracy on the cross benchmark, field creation and pruning, PLS
// projections, multiple outputs, normalisation and determinism.
#include <alm/io/atomic_file.hpp>
#include <alm/learn/nmse.hpp>
#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <unistd.h>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;

void train(Model& m, const streams::Stream& s) {
  for (const auto& r : s.rows) {
    m.update(std::span<const double>(r.data(), static_cast<std::size_t>(s.n_in)),
             std::span<const double>(r.data() + s.n_in, static_cast<std::size_t>(s.n_out)));
  }
}

// nMSE (thesis eq. 5.2) of output d over a test stream: ALM's one definition (alm/learn/nmse.hpp).
double nmse(const Model& m, const streams::Stream& test, int d) {
  alm::learn::Nmse score;
  std::vector<double> y(static_cast<std::size_t>(test.n_out));
  for (const auto& r : test.rows) {
    m.predict(std::span<const double>(r.data(), static_cast<std::size_t>(test.n_in)), y);
    score.add(std::span<const double>(r.data() + test.n_in, y.size()), y);
  }
  return score.output(d);
}

Params cross_params() {
  Params p(2, 1);
  p.set("init_D", "50");
  p.set("init_alpha", "250");
  p.set("w_gen", "0.2");
  return p;
}

// nMSE <= 0.03 on the noise-free grid with <= 80 fields after one pass over
// 20,000 noisy samples. Checked on several independent streams, not one lucky seed.
TEST(LwprLearning, CrossBenchmarkAccuracy) {
  const auto grid = streams::make("cross", 0, 0, true);
  ASSERT_EQ(grid.rows.size(), 41u * 41u);
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    Model m(cross_params());
    train(m, streams::make("cross", 20000, seed));
    const double e = nmse(m, grid, 0);
    EXPECT_LE(e, 0.03) << "seed " << seed;
    EXPECT_LE(m.num_fields(0), 80) << "seed " << seed;
    EXPECT_GE(m.num_fields(0), 20) << "seed " << seed;  // the cross needs many local models
    EXPECT_EQ(m.n_data(), 20000);
  }
}

// Error falls as data accumulate (it is learning, not fitting noise).
TEST(LwprLearning, ErrorFallsWithData) {
  const auto grid = streams::make("cross", 0, 0, true);
  const auto s = streams::make("cross", 20000, 7);
  Model m(cross_params());
  std::vector<double> errors;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    const auto& r = s.rows[i];
    m.update(std::span<const double>(r.data(), 2), std::span<const double>(r.data() + 2, 1));
    if ((i + 1) % 5000 == 0) errors.push_back(nmse(m, grid, 0));
  }
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_GT(errors.front(), errors.back());
  EXPECT_LT(errors.back(), 0.6 * errors.front() + 0.01);
}

TEST(LwprLearning, MetaLearningFullMetricAndBisquareAlsoLearn) {
  const auto grid = streams::make("cross", 0, 0, true);
  const auto s = streams::make("cross", 20000, 5);
  for (int variant = 0; variant < 3; ++variant) {
    Params p = cross_params();
    if (variant == 0) p.meta = true;
    if (variant == 1) p.diag_only = false;
    if (variant == 2) p.kernel = alm::lwpr::Kernel::bisquare;
    Model m(p);
    train(m, s);
    EXPECT_LE(nmse(m, grid, 0), 0.05) << "variant " << variant;
    if (variant == 1) {
      bool off_diagonal = false;
      for (int k = 0; k < m.num_fields(0); ++k) {
        const auto D = m.field(0, k).metric;
        off_diagonal |= std::abs(D(0, 1)) > 1e-6;
        EXPECT_NEAR(D(0, 1), D(1, 0), 1e-12);
      }
      EXPECT_TRUE(off_diagonal) << "full metric adaptation never left the diagonal";
    }
  }
}

TEST(LwprLearning, NewFieldsAppearOnlyWhereActivationIsBelowWGen) {
  Params p(1, 1);
  p.set("init_D", "100");
  p.update_D = false;
  Model m(p);
  m.update(Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 1.0));
  ASSERT_EQ(m.num_fields(0), 1);
  // w = exp(-0.5 * 100 * 0.05^2) = 0.88 > w_gen: no new field.
  m.update(Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_EQ(m.num_fields(0), 1);
  // w = exp(-0.5 * 100 * 0.3^2) = 0.011 <= w_gen = 0.1: a new field centred on the sample.
  m.update(Eigen::VectorXd::Constant(1, 0.3), Eigen::VectorXd::Constant(1, 1.0));
  ASSERT_EQ(m.num_fields(0), 2);
  EXPECT_DOUBLE_EQ(m.field(0, 1).centre[0], 0.3);
  EXPECT_TRUE(m.field(0, 1).metric.isApprox(p.init_D));
}

TEST(LwprLearning, OverlappingFieldsArePrunedAtWPrune) {
  const auto s = streams::make("cross", 5000, 11);
  Params keep = cross_params();
  Params prune = cross_params();
  prune.w_prune = 0.5;
  Model a(keep), b(prune);
  train(a, s);
  train(b, s);
  EXPECT_EQ(a.n_pruned(0), 0);  // w_prune = 1 never prunes a Gaussian field
  EXPECT_GT(b.n_pruned(0), 0);
  EXPECT_LT(b.num_fields(0), a.num_fields(0));
}

TEST(LwprLearning, ProjectionsAreAddedInHigherDimensions) {
  const auto s = streams::make("joints-2", 20000, 3);
  Params p(6, 2);
  p.set("init_D", "1");
  Model m(p);
  train(m, s);
  int max_dim = 0;
  for (int d = 0; d < 2; ++d) {
    EXPECT_GT(m.num_fields(d), 0);
    for (int k = 0; k < m.num_fields(d); ++k) {
      max_dim = std::max(max_dim, m.field(d, k).pls_dim);
      EXPECT_GE(m.field(d, k).pls_dim, 2);
      EXPECT_LE(m.field(d, k).pls_dim, 6);
    }
  }
  EXPECT_GT(max_dim, 2) << "no field ever added a PLS projection beyond the initial two";
  const auto test = streams::make("joints-2", 20000, 3, true);
  EXPECT_LT(nmse(m, test, 0), 0.1);
  EXPECT_LT(nmse(m, test, 1), 0.1);
}

// Scaling inputs and outputs together with norm_in / norm_out changes nothing the learner sees.
TEST(LwprLearning, NormalisationMakesTheModelScaleInvariant) {
  const auto s = streams::make("cross", 3000, 2);
  const double sx = 1e4, sy = 1e-3;
  Model a(cross_params());
  Params pb = cross_params();
  pb.norm_in = Eigen::VectorXd::Constant(2, sx);
  pb.norm_out = Eigen::VectorXd::Constant(1, sy);
  Model b(pb);
  for (const auto& r : s.rows) {
    const double xs[2] = {r[0] * sx, r[1] * sx}, ys = r[2] * sy;
    a.update(std::span<const double>(r.data(), 2), std::span<const double>(r.data() + 2, 1));
    b.update(std::span<const double>(xs, 2), std::span<const double>(&ys, 1));
  }
  ASSERT_EQ(a.num_fields(0), b.num_fields(0));
  for (double x1 : {-0.7, 0.0, 0.4}) {
    const Eigen::Vector2d x(x1, 0.2);
    const auto pa = a.predict(x), pb2 = b.predict(x * sx);
    EXPECT_NEAR(pb2.y[0], pa.y[0] * sy, 1e-9 * sy);
    EXPECT_NEAR(pb2.conf[0], pa.conf[0] * sy, 1e-9 * sy);
  }
}

TEST(LwprLearning, UpdateReturnsThePredictionBeforeTheUpdate) {
  const auto s = streams::make("cross", 2000, 9);
  Model m(cross_params());
  for (const auto& r : s.rows) {
    const Eigen::Vector2d x(r[0], r[1]);
    const double before = m.predict(x).y[0];
    const double returned = m.update(x, Eigen::VectorXd::Constant(1, r[2]))[0];
    ASSERT_NEAR(returned, before, 1e-12);
  }
}

TEST(LwprLearning, SameStreamSameModel) {
  const auto s = streams::make("joints-2", 3000, 4);
  Params p(6, 2);
  p.set("init_D", "2");
  p.meta = true;
  Model a(p), b(p);
  train(a, s);
  train(b, s);
  ASSERT_EQ(a.num_fields(), b.num_fields());
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(s.rows[100].data(), 6);
  EXPECT_EQ(a.predict(x).y, b.predict(x).y);
  // byte for byte: the saved models are identical
  const auto dir = std::filesystem::temp_directory_path();
  const std::string pa = (dir / ("same_a." + std::to_string(::getpid()))).string();
  const std::string pb = (dir / ("same_b." + std::to_string(::getpid()))).string();
  a.save(pa);
  b.save(pb);
  EXPECT_EQ(alm::io::read_file(pa), alm::io::read_file(pb));
  std::filesystem::remove(pa);
  std::filesystem::remove(pb);
}

}  // namespace
