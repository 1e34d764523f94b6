// The first prediction after a snapshot (lwpr_bench's and ssgp_bench's predict_after_snapshot):
// the trained model copied on another thread into the copy the reader holds, as the
// asynchronous learner publishes one, then two predictions at the same query (cold_us, warm_us);
// the same with the copy read once on this thread first (Model::warm, as
// AsyncLearner::warm_next() does in the control thread's slack: warmed_us, the read warm_pass_us);
// and with a prediction at the state a control tick earlier instead (Learner::warm_near, as
// AsyncLearner::warm_next(near) does: near_us, that prediction near_pass_us). The queries are
// states of the stream's training movement at random times; "a tick earlier" is kTick before.
// Medians over the iterations.
#pragma once

#include <alm/lwpr_streams.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <span>
#include <thread>
#include <vector>

namespace alm::bench {

/// A control loop's period: the state one tick before a query is where warm_near reads.
constexpr double kTick = 0.001;

/// Queries on a joints-J stream's movement (seed `seed`, as lwpr_streams makes it) at `count`
/// random times within its `rows` samples, each with the state kTick before it.
struct QueriesWithPrevious {
  std::vector<std::vector<double>> at, before;
};

inline QueriesWithPrevious queries_with_previous(int J, std::uint64_t seed, long rows, int count = 2000) {
  const alm::lwpr::streams::detail::Joints joints(J, seed);
  std::mt19937_64 g(seed + 7);
  QueriesWithPrevious q;
  const double T = static_cast<double>(rows) * 0.01;  // the streams' 10 ms between samples
  for (int k = 0; k < count; ++k) {
    const double t = alm::lwpr::streams::detail::uniform(g, kTick, T);
    q.at.push_back(joints.sample(t));
    q.before.push_back(joints.sample(t - kTick));
  }
  return q;
}

/// predict(copy, x): one prediction of the copy at x, into buffers of the caller's. n_in: the
/// inputs' count (the rows also hold the targets).
template <class Model, class Predict>
void time_predictions_after_snapshot(benchmark::State& state, const Model& m, const QueriesWithPrevious& queries, int n_in, Predict&& predict) {
  const auto n = static_cast<std::size_t>(n_in);
  Model snapshot = m;
  std::vector<double> cold, warm, warmed, pass, near, near_pass;
  std::size_t i = 0;
  using Clock = std::chrono::steady_clock;
  auto us = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); };
  auto copy_elsewhere = [&] {
    state.PauseTiming();
    std::thread([&] { snapshot = m; }).join();
    state.ResumeTiming();
  };
  for (auto _ : state) {
    copy_elsewhere();
    const std::span<const double> x(queries.at[i].data(), n), before(queries.before[i].data(), n);
    if (++i == queries.at.size()) i = 0;
    const auto t0 = Clock::now();
    predict(snapshot, x);
    const auto t1 = Clock::now();
    predict(snapshot, x);
    const auto t2 = Clock::now();
    copy_elsewhere();
    const auto t3 = Clock::now();
    snapshot.warm();
    const auto t4 = Clock::now();
    predict(snapshot, x);
    const auto t5 = Clock::now();
    copy_elsewhere();
    const auto t6 = Clock::now();
    predict(snapshot, before);  // Learner::warm_near's read: one prediction there
    const auto t7 = Clock::now();
    predict(snapshot, x);
    const auto t8 = Clock::now();
    cold.push_back(us(t0, t1));
    near_pass.push_back(us(t6, t7));
    near.push_back(us(t7, t8));
    warm.push_back(us(t1, t2));
    pass.push_back(us(t3, t4));
    warmed.push_back(us(t4, t5));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  state.counters["cold_us"] = median(cold);
  state.counters["warm_us"] = median(warm);
  state.counters["cold_over_warm"] = median(cold) / median(warm);
  state.counters["warmed_us"] = median(warmed);
  state.counters["warmed_over_warm"] = median(warmed) / median(warm);
  state.counters["warm_pass_us"] = median(pass);
  state.counters["near_us"] = median(near);
  state.counters["near_over_warm"] = median(near) / median(warm);
  state.counters["near_pass_us"] = median(near_pass);
}

}  // namespace alm::bench
