// The first prediction after a snapshot (lwpr_bench's and ssgp_bench's predict_after_snapshot):
// the trained model copied on another thread into the copy the reader holds, as the
// asynchronous learner publishes one, then two predictions at the same query (cold_us, warm_us);
// and the same with the copy read once on this thread first (Model::warm, as
// AsyncLearner::warm_next does in the control thread's slack: warmed_us, the read warm_pass_us).
// Medians over the iterations.
#pragma once

#include <alm/lwpr_streams.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <span>
#include <thread>
#include <vector>

namespace alm::bench {

/// predict(copy, x): one prediction of the copy at x, into buffers of the caller's.
template <class Model, class Predict>
void time_predictions_after_snapshot(benchmark::State& state, const Model& m, const alm::lwpr::streams::Stream& test, Predict&& predict) {
  const auto n = static_cast<std::size_t>(test.n_in);
  Model snapshot = m;
  std::vector<double> cold, warm, warmed, pass;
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
    const std::span<const double> x(test.rows[i].data(), n);
    if (++i == test.rows.size()) i = 0;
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
    cold.push_back(us(t0, t1));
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
}

}  // namespace alm::bench
