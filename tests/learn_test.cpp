// alm::learn: the Learner interface over LWPR and SSGP gives exactly what each model gives,
// snapshots are independent, and models save and load through it in their formats.
#include <alm/learn/async_learner.hpp>
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/nmse.hpp>
#include <alm/learn/novelty_scale.hpp>
#include <alm/learn/ssgp_learner.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <array>
#include <atomic>
#include <random>
#include <thread>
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
  alm::ssgp::Params sp;
  sp.n_in = 2;
  sp.n_out = 1;
  sp.features = 100;
  sp.init_samples = 50;
  sp.refit_until = 200;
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

// The asynchronous learner learns what it is given in order (with room for
// every sample it ends as the synchronous model), accounts for every sample, and its reader never
// sees a snapshot change while predicting.
TEST(AsyncLearner, LearnsInOrderAndEndsAsTheSynchronousModel) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::array<double, 3>> samples;
  for (int i = 0; i < 3000; ++i) {
    const double a = u(g), b = u(g);
    samples.push_back({a, b, target(a, b)});
  }
  LwprLearner sync(params());
  alm::learn::AsyncLearner async(std::make_unique<LwprLearner>(params()), {.capacity = 4096, .max_lag = 4096});
  for (const auto& s : samples) {
    sync.update(Eigen::Vector2d(s[0], s[1]), Eigen::VectorXd::Constant(1, s[2]));
    ASSERT_TRUE(async.push(std::span<const double>(s.data(), 2), std::span<const double>(s.data() + 2, 1)));
  }
  async.drain();
  const auto c = async.counts();
  EXPECT_EQ(c.pushed, 3000);
  EXPECT_EQ(c.applied, 3000);
  EXPECT_EQ(c.dropped_full + c.dropped_lag + c.rejected, 0);
  EXPECT_GE(c.published, 1);
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d x(u(g), u(g));
    const auto a = async.model().predict(x), b = sync.predict(x), l = async.learned().predict(x);
    worst = std::max({worst, std::abs(a.y[0] - b.y[0]), std::abs(l.y[0] - b.y[0])});
    EXPECT_EQ(a.conf[0], b.conf[0]);
  }
  EXPECT_EQ(worst, 0.0) << "the published model after drain() is the synchronous one";
  EXPECT_FALSE(async.push(std::vector<double>(3), std::vector<double>(1)));  // wrong size: refused
}

// Once the control thread warms snapshots in its slack (warm_next), model() serves only what
// warm_next took: a snapshot published in between waits for the next warm_next, which reports
// taking it; after drain() and one warm_next the reader predicts as the learner's own model.
TEST(AsyncLearner, WarmNextTakesTheNewSnapshotsAndModelServesWhatItTook) {
  alm::learn::AsyncLearner async(std::make_unique<LwprLearner>(params()), {.capacity = 4096, .max_lag = 4096, .publish_every = 1, .min_interval = 0});
  EXPECT_FALSE(async.warm_next());  // the first snapshot was taken at the start: nothing newer
  const alm::learn::Learner* held = &async.model();
  const Eigen::Vector2d x(0.3, -0.4);
  const double before = held->predict(x).y[0];
  std::mt19937_64 g(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 500; ++i) {
    const double xy[3] = {u(g), u(g), 0};
    const double y[1] = {target(xy[0], xy[1])};
    ASSERT_TRUE(async.push(std::span<const double>(xy, 2), y));
  }
  async.drain();  // published, but not taken
  EXPECT_EQ(&async.model(), held);
  EXPECT_EQ(async.model().predict(x).y[0], before);
  EXPECT_TRUE(async.warm_next());
  EXPECT_EQ(async.model().predict(x).y[0], async.learned().predict(x).y[0]);
  EXPECT_NE(async.model().predict(x).y[0], before);
  EXPECT_FALSE(async.warm_next());  // nothing newer since
}

// A learner that only records where it was asked to predict and whether it was read whole:
// what warm_near and warm_next(near) do, seen from the learner.
class WhereAsked final : public alm::learn::Learner {
 public:
  std::string kind() const override { return "where-asked"; }
  int n_in() const override { return 2; }
  int n_out() const override { return 3; }
  Eigen::VectorXd update(const Eigen::VectorXd&, const Eigen::VectorXd&) override { return Eigen::VectorXd::Zero(3); }
  alm::learn::Prediction predict(const Eigen::VectorXd& x) const override {
    asked->push_back({x[0], x[1]});
    return {Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)};
  }
  void warm() const override { ++*whole_reads; }
  std::vector<int> size() const override { return {0, 0, 0}; }
  int total_size() const override { return 0; }
  std::string size_unit() const override { return "nothing"; }
  alm::learn::Diagnostics diagnostics() const override { return {}; }
  void save(const std::string&, const std::string&) const override {}
  std::vector<std::pair<std::string, std::string>> formats() const override { return {}; }
  std::unique_ptr<Learner> clone() const override { return std::make_unique<WhereAsked>(*this); }
  std::vector<alm::learn::InformationGain> information_gain(const std::vector<alm::learn::Samples>&, const Eigen::MatrixXd&) const override { return {}; }
  std::shared_ptr<std::vector<std::array<double, 2>>> asked = std::make_shared<std::vector<std::array<double, 2>>>();
  std::shared_ptr<int> whole_reads = std::make_shared<int>(0);
};

// warm_near predicts once, at the point given, with the bound; a wrong size or a non-finite
// point reads nothing (and throws nothing: it runs in a control loop's slack). warm_next(near)
// takes a newer snapshot as warm_next() does and predicts from it at near instead of reading it
// whole; a near of another size is taken as none.
TEST(AsyncLearner, WarmNearPredictsFromTheNewSnapshotAtTheLastQuery) {
  const WhereAsked learner;
  const double x[2] = {0.25, -0.5}, wrong[3] = {0, 0, 0}, nan[2] = {0.1, std::nan("")};
  learner.warm_near(x);
  ASSERT_EQ(learner.asked->size(), 1u);
  EXPECT_EQ((*learner.asked)[0], (std::array<double, 2>{0.25, -0.5}));
  learner.warm_near(wrong);
  learner.warm_near(nan);
  EXPECT_EQ(learner.asked->size(), 1u);
  EXPECT_EQ(*learner.whole_reads, 0);

  auto owned = std::make_unique<WhereAsked>();
  const auto asked = owned->asked;
  const auto whole = owned->whole_reads;
  alm::learn::AsyncLearner async(std::move(owned), {.capacity = 64, .max_lag = 64, .publish_every = 1, .min_interval = 0});
  EXPECT_FALSE(async.warm_next(x));  // nothing newer than the start's snapshot: nothing read
  EXPECT_TRUE(asked->empty());
  auto publish = [&] {
    const double xy[2] = {0, 0}, y[3] = {0, 0, 0};
    ASSERT_TRUE(async.push(xy, y));
    async.drain();
  };
  publish();
  EXPECT_TRUE(async.warm_next(x));
  ASSERT_EQ(asked->size(), 1u);  // the snapshots share the record with the learner they copy
  EXPECT_EQ(asked->back(), (std::array<double, 2>{0.25, -0.5}));
  EXPECT_EQ(*whole, 0);
  publish();
  EXPECT_TRUE(async.warm_next(wrong));  // another size: read whole
  EXPECT_EQ(asked->size(), 1u);
  EXPECT_EQ(*whole, 1);
  publish();
  EXPECT_TRUE(async.warm_next());
  EXPECT_EQ(*whole, 2);
}

// Warming near a point changes no prediction, bit for bit, for either learner and the
// novelty-scaled one.
TEST(AsyncLearner, WarmNearChangesNothing) {
  std::vector<std::unique_ptr<alm::learn::Learner>> learners;
  learners.push_back(std::make_unique<LwprLearner>(params()));
  alm::ssgp::Params sp;
  sp.n_in = 2;
  sp.n_out = 1;
  sp.features = 40;
  sp.init_samples = 50;
  sp.refit_until = 200;
  learners.push_back(std::make_unique<alm::learn::SsgpLearner>(sp));
  alm::learn::NoveltyParams np;
  np.rate = 0.05;
  np.segment = 50;
  learners.push_back(std::make_unique<alm::learn::NoveltyScaled>(std::make_unique<LwprLearner>(params()), np));
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto& l : learners) {
    for (int i = 0; i < 400; ++i) {
      const Eigen::Vector2d x(u(g), u(g));
      l->update(x, Eigen::VectorXd::Constant(1, target(x[0], x[1])));
    }
    const Eigen::Vector2d probe(0.2, 0.1), near(0.21, 0.1);
    const auto before = l->predict(probe);
    l->warm_near(std::span<const double>(near.data(), 2));
    const auto after = l->predict(probe);
    EXPECT_EQ(before.y[0], after.y[0]) << l->kind();
    EXPECT_EQ(before.conf[0], after.conf[0]) << l->kind();
    EXPECT_TRUE(std::isfinite(after.conf[0])) << l->kind() << ": a bound to compare";
  }
}

TEST(AsyncLearner, FallingBehindDropsAndCountsAndTheReaderNeverWaits) {
  alm::learn::AsyncLearner async(std::make_unique<LwprLearner>(params()), {.capacity = 64, .max_lag = 16, .publish_every = 5, .min_interval = 0});
  std::mt19937_64 g(6);
  std::uniform_real_distribution<double> u(-1, 1);
  // a reader predicting as fast as it can while samples pour in: each snapshot it holds gives
  // the same answer twice (nothing changes it under the reader)
  std::atomic<bool> done{false};
  std::atomic<long> reads{0}, changed{0};
  long pushed = 0;
  std::thread reader([&] {
    const Eigen::Vector2d x(0.1, -0.2);
    double y1[1], c1[1], y2[1], c2[1];
    while (!done.load()) {
      const alm::learn::Learner& m = async.model();
      m.predict(std::span<const double>(x.data(), 2), y1, c1);
      m.predict(std::span<const double>(x.data(), 2), y2, c2);
      if (y1[0] != y2[0]) changed.fetch_add(1);
      reads.fetch_add(1);
    }
  });
  std::thread writer([&] {
    for (int i = 0; i < 20000; ++i) {
      const double x[2] = {u(g), u(g)}, y[1] = {target(x[0], x[1])};
      pushed += async.push(x, y);
    }
  });
  writer.join();
  async.drain();
  done.store(true);
  reader.join();
  const auto c = async.counts();
  std::printf("async: %ld pushed, %ld refused (full), %ld skipped (lag), %ld learned, %ld published; %ld reads\n", c.pushed, c.dropped_full,
              c.dropped_lag, c.applied, c.published, reads.load());
  EXPECT_EQ(c.pushed, pushed);
  EXPECT_EQ(c.pushed + c.dropped_full, 20000);
  EXPECT_EQ(c.applied + c.dropped_lag + c.rejected, c.pushed);  // every accepted sample learned or skipped
  EXPECT_GT(c.dropped_full + c.dropped_lag, 0) << "a writer without pauses outruns the learner";
  EXPECT_EQ(changed.load(), 0);
  EXPECT_GT(reads.load(), 0);
}

}  // namespace
