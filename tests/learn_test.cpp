// alm::learn: the Learner interface over LWPR gives exactly what the model gives, snapshots are
// independent, and models save and load through it in either format.
#include <alm/learn/lwpr_learner.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using alm::learn::LwprLearner;

alm::lwpr::Params params() {
  alm::lwpr::Params p(2, 1);
  p.init_D = Eigen::MatrixXd::Identity(2, 2) * 25.0;
  p.init_alpha = Eigen::MatrixXd::Constant(2, 2, 100.0);
  return p;
}

double target(double a, double b) { return std::max({std::exp(-10 * a * a), std::exp(-50 * b * b), 1.25 * std::exp(-5 * (a * a + b * b))}); }

TEST(Learn, TheLwprLearnerIsTheModel) {
  LwprLearner learner(params());
  alm::lwpr::Model model(params());
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector2d x(u(g), u(g));
    const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, target(x[0], x[1]));
    const Eigen::VectorXd a = learner.update(x, y), b = model.update(x, y);
    ASSERT_EQ(a[0], b[0]) << k;  // the prediction before the update, bit for bit
  }
  const Eigen::Vector2d x(0.1, -0.2);
  const auto p = learner.predict(x);
  const auto q = model.predict(x);
  EXPECT_EQ(p.y[0], q.y[0]);
  EXPECT_EQ(p.conf[0], q.conf[0]);
  EXPECT_EQ(learner.size(), model.num_fields());
  EXPECT_EQ(learner.total_size(), model.num_fields(0));
  EXPECT_GT(learner.total_size(), 1);
  EXPECT_EQ(learner.kind(), "lwpr");
  EXPECT_EQ(learner.n_in(), 2);
  EXPECT_EQ(learner.diagnostics().rejected_updates, 0);
  // far from the data nothing is known
  EXPECT_TRUE(std::isinf(learner.predict(Eigen::Vector2d(40, 40)).conf[0]));
  EXPECT_THROW(learner.update(Eigen::Vector2d(NAN, 0), Eigen::VectorXd::Zero(1)), std::exception);
}

TEST(Learn, ASnapshotIsIndependentAndFilesLoadInEitherFormat) {
  LwprLearner learner(params());
  for (int k = 0; k < 300; ++k) learner.update(Eigen::Vector2d(0.01 * k - 1.5, 0.3), Eigen::VectorXd::Constant(1, std::sin(0.01 * k)));
  const auto snapshot = learner.clone();
  const Eigen::Vector2d x(0.0, 0.3);
  const double before = snapshot->predict(x).y[0];
  for (int k = 0; k < 300; ++k) learner.update(x, Eigen::VectorXd::Constant(1, 5.0));
  EXPECT_EQ(snapshot->predict(x).y[0], before);  // the copy did not learn
  EXPECT_GT(learner.predict(x).y[0], before + 1.0);

  const fs::path dir = fs::temp_directory_path() / ("alm_learn_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ASSERT_EQ(learner.formats().front().first, "alm");
  for (const auto& [format, extension] : learner.formats()) {
    const std::string file = (dir / ("m." + extension)).string();
    learner.save(file, format);
    const auto back = alm::learn::load(file);
    EXPECT_EQ(back->kind(), "lwpr");
    EXPECT_NEAR(back->predict(x).y[0], learner.predict(x).y[0], format == "alm" ? 0.0 : 1e-9) << format;
  }
  EXPECT_THROW(learner.save((dir / "m.bin").string(), "bin"), std::invalid_argument);
  EXPECT_THROW(alm::learn::load((dir / "missing.alm").string()), std::exception);
  fs::remove_all(dir);
}

}  // namespace
