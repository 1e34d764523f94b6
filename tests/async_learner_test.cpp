// alm::learn::AsyncLearner: a learner on a thread of its own behind a control loop. It learns in
// order and ends as the synchronous model, accounts for every sample it drops, its reader never
// sees a snapshot change, and a new snapshot is warmed in the loop's slack (whole, or near the
// loop's last query) without changing a prediction.
#include "learn_support.hpp"

#include <alm/learn/async_learner.hpp>
#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/novelty_scale.hpp>
#include <alm/learn/ssgp_learner.hpp>

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <random>
#include <thread>
#include <vector>

namespace {

using alm::learn::LwprLearner;
using alm::test::params;
using alm::test::small_ssgp;
using alm::test::target;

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
  learners.push_back(std::make_unique<alm::learn::SsgpLearner>(small_ssgp(40)));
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
