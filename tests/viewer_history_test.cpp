// The live window's history of a long run: bounded rows, the whole run shown evenly thinned, the
// current trial's last steps every one, and the counts of every sample exact.
#include "window_state.hpp"

#include <gtest/gtest.h>

namespace {

using alm::viewer::Shared;

alm::experiment::StepRecord step(long k, int trial) {
  alm::experiment::StepRecord r;
  const double v = static_cast<double>(k);
  for (auto* x : {&r.q, &r.qd, &r.qdd_observed, &r.tau, &r.tau_predicted, &r.conf, &r.tau_before}) *x = Eigen::Vector2d(v, -v);
  r.time = 0.001 * v;
  r.trial = trial;
  r.mode = k % 7 == 0 ? "exploring" : k % 3 == 0 ? "initial" : "controlled";
  r.rfs = static_cast<int>(k / 1000);
  return r;
}

TEST(ViewerHistory, AnHourAtOneKilohertzStaysWithinItsRowsAndShowsTheWholeRunEvenly) {
  Shared s;
  const long steps = 3'600'000, trial_length = 6'000;  // an hour of the two-joint arm's 6 s trials at 1 kHz
  long modes[3] = {0, 0, 0};
  std::size_t most = 0;
  for (long k = 0; k < steps; ++k) {
    const auto r = step(k, static_cast<int>(k / trial_length) + 1);
    ++modes[r.mode[0] == 'i' ? 0 : r.mode[0] == 'c' ? 1 : 2];
    alm::viewer::record(s, r);
    most = std::max(most, s.time.size());
  }
  EXPECT_LT(most, Shared::kRows);
  EXPECT_LE(s.q.capacity(), 2 * Shared::kRows * 2);  // the memory, not only the size, is bounded
  EXPECT_EQ(s.samples, steps);
  EXPECT_EQ(s.count.back()[0], modes[0]);
  EXPECT_EQ(s.count.back()[1], modes[1]);
  EXPECT_EQ(s.count.back()[2], modes[2]);
  const std::size_t rows = s.time.size();
  ASSERT_EQ(s.sample.back(), steps - 1);
  // every row is the step it says it is
  for (std::size_t i = 0; i < rows; i += 97) {
    EXPECT_EQ(s.q[2 * i], static_cast<double>(s.sample[i]));
    EXPECT_EQ(s.tau_before[2 * i + 1], -static_cast<double>(s.sample[i]));
    EXPECT_EQ(s.trial[i], s.sample[i] / trial_length + 1);
  }
  // the current trial's steps so far, every one
  const long current_from = (steps - 1) / trial_length * trial_length;
  std::size_t first = rows;
  while (first > 0 && s.sample[first - 1] >= current_from) --first;
  EXPECT_EQ(static_cast<long>(rows - first), steps - current_from);
  // the rows: every multiple of the stride up to where the last thinning left off, then every
  // step (what was recent then, and what came since: the current trial among them)
  EXPECT_GT(s.stride, 1);
  std::size_t tail = rows - 1;
  while (tail > 0 && s.sample[tail - 1] == s.sample[tail] - 1) --tail;
  EXPECT_LE(tail, first);
  EXPECT_LE(rows - tail, Shared::kRows / 2);
  for (std::size_t i = 0; i < tail; ++i) {
    ASSERT_EQ(s.sample[i] % s.stride, 0) << i;
    if (i + 1 < tail) {
      ASSERT_EQ(s.sample[i + 1] - s.sample[i], s.stride) << i;
    }
  }
  EXPECT_LE(s.sample[tail] - s.sample[tail - 1], s.stride);
  // every trial is there
  for (int t = 1; t <= static_cast<int>(steps / trial_length); ++t) EXPECT_NE(std::find(s.trial.begin(), s.trial.end(), t), s.trial.end()) << t;
  // a replay scrubbed back to sample S shows the rows before it
  s.shown = 1'000'000;
  const std::size_t n = s.visible();
  EXPECT_LT(s.sample[n - 1], 1'000'000);
  EXPECT_GE(s.sample[n], 1'000'000);
  EXPECT_EQ(s.samples_shown(n), s.sample[n - 1] + 1);
}

TEST(ViewerHistory, AShortRunKeepsEveryStep) {
  Shared s;
  for (long k = 0; k < 50'000; ++k) alm::viewer::record(s, step(k, 1 + static_cast<int>(k / 6000)));
  ASSERT_EQ(s.time.size(), 50'000u);
  for (std::size_t i = 0; i < s.sample.size(); ++i) ASSERT_EQ(s.sample[i], static_cast<long>(i));
  EXPECT_EQ(s.stride, 1);
}

TEST(ViewerHistory, OneTrialLongerThanTheRecentWindowKeepsItsLastStepsAndThinsTheRest) {
  Shared s;
  const long steps = 1'000'000;
  for (long k = 0; k < steps; ++k) alm::viewer::record(s, step(k, 1));
  EXPECT_LT(s.time.size(), Shared::kRows);
  const std::size_t rows = s.time.size();
  // the last rows, every step: at least those since the last thinning left the recent window whole
  std::size_t whole = 1;
  while (whole < rows && s.sample[rows - 1 - whole] == s.sample[rows - whole] - 1) ++whole;
  EXPECT_GE(whole, Shared::kRecent);
  EXPECT_EQ(s.sample.front(), 0);
}

}  // namespace
