// alm::learn: the Learner interface over LWPR and SSGP gives exactly what each model gives,
// snapshots are independent, and models save and load through it in their formats.
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/nmse.hpp>
#include <alm/learn/ssgp_learner.hpp>

#include "learn_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using alm::learn::LwprLearner;

using alm::test::params;
using alm::test::small_ssgp;
using alm::test::target;

// nMSE (thesis eq. 5.2) against a computation by hand. Output 1: truth 1, 2, 3, 4 (mean 2.5,
// variance (2.25 + 0.25 + 0.25 + 2.25) / 4 = 1.25), predictions off by 0, 0, 0, 1: sum of squares 1,
// nMSE 1 / (4 * 1.25) = 0.2. Output 2: truth 0, 0, 10, 10 (variance 25), predictions 1, -1, 9, 12:
// 1 + 1 + 1 + 4 = 7, nMSE 7 / 100 = 0.07. Mean 0.135.
TEST(Nmse, IsThesisEquation52) {
  alm::learn::Nmse e;
  const double truth[4][2] = {{1, 0}, {2, 0}, {3, 10}, {4, 10}}, pred[4][2] = {{1, 1}, {2, -1}, {3, 9}, {5, 12}};
  EXPECT_TRUE(std::isnan(e.value()));
  for (int i = 0; i < 4; ++i) {
    e.add(std::span<const double>(truth[i], 2), std::span<const double>(pred[i], 2));
    if (i == 0) {
      EXPECT_TRUE(std::isnan(e.value()));  // one sample: no variance yet
    }
  }
  EXPECT_EQ(e.count(), 4);
  EXPECT_NEAR(e.output(0), 0.2, 1e-15);
  EXPECT_NEAR(e.output(1), 0.07, 1e-15);
  EXPECT_NEAR(e.value(), 0.135, 1e-15);
  EXPECT_EQ(e.per_output().size(), 2u);
  // the Eigen form and the batch helper agree with the span form to the last bit
  std::vector<Eigen::VectorXd> t, p;
  for (int i = 0; i < 4; ++i) t.emplace_back(Eigen::Vector2d(truth[i][0], truth[i][1])), p.emplace_back(Eigen::Vector2d(pred[i][0], pred[i][1]));
  EXPECT_EQ(alm::learn::nmse(t, p), e.value());
  // an output that does not vary has no nMSE, and neither has the mean
  alm::learn::Nmse flat;
  for (int i = 0; i < 3; ++i) flat.add(Eigen::Vector2d(i, 5.0), Eigen::Vector2d(i, 5.0 + i));
  EXPECT_EQ(flat.output(0), 0.0);
  EXPECT_TRUE(std::isnan(flat.output(1)));
  EXPECT_TRUE(std::isnan(flat.value()));
  // a sample whose sizes do not match is refused, not read past its end
  EXPECT_THROW(flat.add(Eigen::VectorXd(Eigen::Vector2d(1, 2)), Eigen::VectorXd(Eigen::Vector3d(1, 2, 3))), std::invalid_argument);
  EXPECT_THROW(flat.add(Eigen::VectorXd(Eigen::Vector3d(1, 2, 3)), Eigen::VectorXd(Eigen::Vector3d(1, 2, 3))), std::invalid_argument);
  EXPECT_EQ(flat.count(), 3);
}

// A run directory is searched for its model by learn::model_extensions(): every format any
// learner writes must be in it, or a run's model would not be found (sweeps, replay, plots).
TEST(Learn, EveryModelFormatIsAKnownModelFile) {
  alm::ssgp::Params sp;
  sp.n_in = 2;
  sp.n_out = 1;
  const LwprLearner lwpr(params());
  const alm::learn::SsgpLearner ssgp(sp);
  const auto& known = alm::learn::model_extensions();
  std::size_t formats = 0;
  for (const alm::learn::Learner* l : {static_cast<const alm::learn::Learner*>(&lwpr), static_cast<const alm::learn::Learner*>(&ssgp)})
    for (const auto& [name, extension] : l->formats()) {
      ++formats;
      EXPECT_NE(std::find(known.begin(), known.end(), extension), known.end()) << l->kind() << " writes ." << extension;
    }
  EXPECT_EQ(formats, known.size());  // and nothing in the list that no learner writes
}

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

// The SSGP adapter is the model too: the same predictions before each update, the same bound,
// its size in basis functions, a snapshot that does not learn, and its one file format.
TEST(Learn, TheSsgpLearnerIsTheModel) {
  const alm::ssgp::Params sp = small_ssgp(100);
  alm::learn::SsgpLearner learner(sp);
  alm::ssgp::Model model(sp);
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 600; ++k) {
    const Eigen::Vector2d x(u(g), u(g));
    const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, target(x[0], x[1]));
    const Eigen::VectorXd a = learner.update(x, y), b = model.update(x, y);
    ASSERT_EQ(a[0], b[0]) << k;
  }
  const Eigen::Vector2d x(0.1, -0.2);
  const auto p = learner.predict(x);
  const auto q = model.predict(x);
  EXPECT_EQ(p.y[0], q.y[0]);
  EXPECT_EQ(p.conf[0], q.std[0]);
  double y = 0, c = 0;
  learner.predict(std::span<const double>(x.data(), 2), std::span<double>(&y, 1), std::span<double>(&c, 1));
  EXPECT_EQ(y, q.y[0]);
  EXPECT_EQ(c, q.std[0]);
  EXPECT_GT(c, 0.0);
  EXPECT_LT(std::abs(y - target(x[0], x[1])), 3 * c + 0.05);
  EXPECT_EQ(learner.kind(), "ssgp");
  EXPECT_EQ(learner.size(), std::vector<int>{100});
  EXPECT_EQ(learner.total_size(), 100);
  EXPECT_EQ(learner.size_unit(), "basis functions");
  EXPECT_EQ(learner.diagnostics().rejected_updates, 0);
  EXPECT_THROW(learner.update(Eigen::Vector2d(NAN, 0), Eigen::VectorXd::Zero(1)), std::exception);
  // a snapshot does not learn what the learner learns after it
  const auto snapshot = learner.clone();
  const double before = snapshot->predict(x).y[0];
  for (int k = 0; k < 200; ++k) learner.update(x, Eigen::VectorXd::Constant(1, 5.0));
  EXPECT_EQ(snapshot->predict(x).y[0], before);
  EXPECT_GT(learner.predict(x).y[0], before + 1.0);
  // its own format, loaded back by content as the same learner
  ASSERT_EQ(learner.formats().size(), 1u);
  EXPECT_EQ(learner.formats().front().second, "ssgp");
  const fs::path dir = fs::temp_directory_path() / ("alm_learn_ssgp_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "m.ssgp").string();
  learner.save(file);
  const auto back = alm::learn::load(file);
  EXPECT_EQ(back->kind(), "ssgp");
  EXPECT_EQ(back->predict(x).y[0], learner.predict(x).y[0]);
  EXPECT_EQ(back->predict(x).conf[0], learner.predict(x).conf[0]);
  EXPECT_THROW(learner.save((dir / "m.xml").string(), "xml"), std::invalid_argument);
  fs::remove_all(dir);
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

// copy_into refreshes a snapshot in place: afterwards it is what a fresh clone is, bit for bit
// (the model's text, predictions and bounds, what information_gain says of it), however many
// fields it held before; into another kind of learner, or none, it clones.
TEST(Learn, ASnapshotRefreshedInPlaceIsAFreshClone) {
  LwprLearner learner(params());
  std::unique_ptr<alm::learn::Learner> snap;
  learner.copy_into(snap);  // none yet: a clone
  ASSERT_TRUE(snap);
  const Eigen::MatrixXd reference = (Eigen::MatrixXd(2, 3) << -1, 0, 1, 0.3, 0.3, 0.3).finished();
  for (int round = 0; round < 3; ++round) {
    for (int k = 0; k < 200; ++k)
      learner.update(Eigen::Vector2d(0.01 * k - 1.5 + round, 0.3 - 0.2 * round), Eigen::VectorXd::Constant(1, std::sin(0.01 * k + round)));
    const auto* before = snap.get();
    snap->information_gain({alm::learn::Samples{Eigen::MatrixXd::Constant(2, 4, 0.1 * round)}}, reference);  // a view to drop
    learner.copy_into(snap);
    EXPECT_EQ(snap.get(), before) << "the same object, refreshed";
    const auto fresh = learner.clone();
    const auto& a = dynamic_cast<const LwprLearner&>(*snap).model();
    const auto& b = dynamic_cast<const LwprLearner&>(*fresh).model();
    EXPECT_EQ(a.to_text(), b.to_text());
    for (double u : {-1.4, -0.2, 0.5, 1.3}) {
      const Eigen::Vector2d x(u, 0.1);
      EXPECT_EQ(snap->predict(x).y, fresh->predict(x).y);
      EXPECT_EQ(snap->predict(x).conf, fresh->predict(x).conf);
    }
    const std::vector<alm::learn::Samples> batch = {alm::learn::Samples{Eigen::MatrixXd::Constant(2, 5, -0.4 + 0.3 * round)}};
    const auto ga = snap->information_gain(batch, reference), gb = fresh->information_gain(batch, reference);
    ASSERT_EQ(ga.size(), gb.size());
    EXPECT_EQ(ga[0].variance_reduction, gb[0].variance_reduction);
    EXPECT_EQ(ga[0].newly_bounded, gb[0].newly_bounded);
  }
  std::unique_ptr<alm::learn::Learner> other = std::make_unique<alm::learn::SsgpLearner>([] {
    alm::ssgp::Params p;
    p.n_in = 2;
    p.n_out = 1;
    return p;
  }());
  learner.copy_into(other);
  EXPECT_EQ(other->kind(), "lwpr");
}

}  // namespace
