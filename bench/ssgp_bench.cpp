// The sparse-spectrum GP (alm/ssgp.hpp) on the benchmark streams of alm/lwpr_streams.hpp, beside
// LWPR's bench/lwpr_bench (docs/learners.md, "A second learner").
//
//   update/S/D      one pass of a fresh model with D basis functions over the 20,000-sample
//                   training stream S; per sample, the hyper-parameter fits and rebuilds at 100,
//                   200, ..., 12,800 samples included; worst_update_ms: the slowest single
//                   update (the refit at 12,800), steady_us: the median update after the last refit
//   predict_var/S/D prediction with its standard deviation on the test set of a trained model
//   predict_after_snapshot/S/D the first prediction after the model was copied on another thread
//                   (cold_us) against the next one at the same query (warm_us), and after the
//                   copy was read once on this thread (Model::warm: warmed_us; the read warm_pass_us)
//                   or after a prediction at the state a 1 kHz tick earlier (Learner::warm_near:
//                   near_us; that prediction near_pass_us)
//   update_paced/S/D/L the same pass fed as a 1 kHz control loop feeds it (each sample at the
//                   next millisecond), refit_lag L (0: each fit inside the update that makes it
//                   due; -1: hyper-parameters never fitted, the loop's own floor): worst_update_us, p999_us and over_200us (updates slower than 200 us) of
//                   the pass, median_us, nmse after it
//
// Counters: us_per_sample; nmse (mean over outputs, on the test set, after one pass);
// coverage_1sigma (the fraction of the noisy held-out samples, all outputs, within one
// predicted standard deviation: calibrated at 0.683); floor_us, the call's arithmetic floor on
// this machine (floor.hpp; what it counts: below), and x_floor — for the update, steady_us
// against the floor of an update after the last refit.
#include "floor.hpp"
#include "snapshot_timing.hpp"

#include <alm/learn/nmse.hpp>
#include <alm/lwpr_streams.hpp>
#include <alm/ssgp.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <thread>

namespace {

namespace streams = alm::lwpr::streams;
using alm::ssgp::Model;

constexpr long kRows = 20000;

struct Data {
  streams::Stream train, test, held_out;
};

const Data& data(const std::string& name) {
  static std::map<std::string, Data> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache
             .emplace(name, Data{streams::make(name, kRows, 1, streams::Part::train), streams::make(name, kRows, 1, streams::Part::test),
                                 streams::make(name, kRows, 1, streams::Part::held_out)})
             .first;
  return it->second;
}

alm::ssgp::Params params_for(const streams::Stream& s, int features) {
  alm::ssgp::Params p;
  p.n_in = s.n_in;
  p.n_out = s.n_out;
  p.features = features;
  return p;
}

// One pass; with `times`, each update's seconds.
// One pass; with `times`, each update's seconds; with `paced`, each sample at the next millisecond.
void train(Model& m, const streams::Stream& s, std::vector<double>* times = nullptr, bool paced = false) {
  Eigen::VectorXd x(s.n_in), y(s.n_out);
  auto tick = std::chrono::steady_clock::now();
  for (const auto& r : s.rows) {
    for (int i = 0; i < s.n_in; ++i) x[i] = r[static_cast<std::size_t>(i)];
    for (int i = 0; i < s.n_out; ++i) y[i] = r[static_cast<std::size_t>(s.n_in + i)];
    if (paced) {
      tick += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(tick);
    }
    if (times) {
      const auto t0 = std::chrono::steady_clock::now();
      m.update(x, y);
      times->push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    } else {
      m.update(x, y);
    }
  }
}

double nmse(const Model& m, const streams::Stream& t) {
  alm::learn::Nmse score;  // thesis eq. 5.2, mean over the outputs
  std::vector<double> y(static_cast<std::size_t>(t.n_out));
  const auto n = static_cast<std::size_t>(t.n_in);
  for (const auto& r : t.rows) {
    m.predict(std::span<const double>(r.data(), n), y, {});
    score.add(std::span<const double>(r.data() + n, y.size()), y);
  }
  return score.value();
}

double coverage(const Model& m, const streams::Stream& t) {
  const auto n = static_cast<std::size_t>(t.n_in), M = static_cast<std::size_t>(t.n_out);
  std::vector<double> y(M), sd(M);
  long within = 0, all = 0;
  for (const auto& r : t.rows) {
    m.predict(std::span<const double>(r.data(), n), y, sd);
    for (std::size_t k = 0; k < M; ++k) {
      ++all;
      within += std::abs(y[k] - r[n + k]) <= sd[k];
    }
  }
  return all ? static_cast<double>(within) / static_cast<double>(all) : NAN;
}

// --- the arithmetic floor (floor.hpp) -------------------------------------------------------
//
// For N inputs, M outputs and D features (D/2 frequencies), in doubles read or written (8 bytes
// each) and operations (the sines and cosines not counted):
// * the features: D/2 products w_j^T x, reading the frequencies (D N / 2 doubles and operations);
// * a prediction: z = R^-T phi, a triangular solve over R's D(D+1)/2 entries (one multiply-add
//   each), the means z^T u_m (D M) and |z|^2 (D);
// * an update after the last refit: D Givens rotations of the row [phi^T, y^T] into R and u,
//   each entry of R's upper triangle and of u read and written once with four operations
//   (with forgetting, lambda < 1, one more operation each for the scale).
// Footprint: the frequencies, R and u.
alm::bench::Work features_work(const alm::ssgp::Params& p) {
  const double N = p.n_in, D = p.features;
  return {8 * D * N / 2, D * N / 2 + D};
}

double footprint(const alm::ssgp::Params& p) {
  const double N = p.n_in, M = p.n_out, D = p.features;
  return 8 * (D * N / 2 + D * (D + 1) / 2 + D * M);
}

alm::bench::Work predict_work(const alm::ssgp::Params& p) {
  const double M = p.n_out, D = p.features;
  alm::bench::Work w = features_work(p);
  w += {8 * (D * (D + 1) / 2 + D * M), D * (D + 1) / 2 + D * M + D};
  w.footprint = footprint(p);
  return w;
}

alm::bench::Work update_work(const alm::ssgp::Params& p) {
  const double M = p.n_out, D = p.features;
  const double entries = D * (D + 1) / 2 + D * M;
  alm::bench::Work w = features_work(p);
  w += {16 * entries, (p.lambda < 1.0 ? 5 : 4) * entries};
  w.footprint = footprint(p);
  return w;
}

void report_floor(benchmark::State& state, double us, const alm::bench::Work& w) {
  const double floor_us = 1e6 * alm::bench::floor_seconds(w);
  state.counters["floor_us"] = floor_us;
  state.counters["x_floor"] = us / floor_us;
  state.counters["footprint_MB"] = w.footprint / 1e6;
  state.counters["peak_Gops"] = alm::bench::peak_ops() / 1e9;
  state.counters["read_GBps"] = alm::bench::bandwidth(w.footprint) / 1e9;
}

const Model& trained(const std::string& name, int features) {
  static std::map<std::pair<std::string, int>, Model> cache;
  auto it = cache.find({name, features});
  if (it == cache.end()) {
    Model m(params_for(data(name).train, features));
    train(m, data(name).train);
    it = cache.emplace(std::make_pair(name, features), std::move(m)).first;
  }
  return it->second;
}

void update(benchmark::State& state, const std::string& name) {
  const int features = static_cast<int>(state.range(0));
  const Data& d = data(name);
  std::optional<Model> last;
  std::vector<double> times;
  for (auto _ : state) {
    Model m(params_for(d.train, features));
    times.clear();
    train(m, d.train, &times);
    benchmark::DoNotOptimize(m.n_data());
    state.PauseTiming();
    last = std::move(m);
    state.ResumeTiming();
  }
  state.counters["us_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kRows) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["nmse"] = nmse(*last, d.test);
  state.counters["coverage_1sigma"] = coverage(*last, d.held_out);
  state.counters["worst_update_ms"] = 1e3 * *std::max_element(times.begin(), times.end());
  std::int64_t after = last->params().init_samples;  // the last refit in the pass
  while (after * 2 <= std::min<std::int64_t>(last->params().refit_until, kRows - 1)) after *= 2;
  std::vector<double> steady(times.begin() + static_cast<std::ptrdiff_t>(after), times.end());
  std::nth_element(steady.begin(), steady.begin() + static_cast<std::ptrdiff_t>(steady.size() / 2), steady.end());
  state.counters["steady_us"] = 1e6 * steady[steady.size() / 2];
  report_floor(state, 1e6 * steady[steady.size() / 2], update_work(last->params()));
}

void update_paced(benchmark::State& state, const std::string& name) {
  const Data& d = data(name);
  alm::ssgp::Params p = params_for(d.train, static_cast<int>(state.range(0)));
  if (state.range(1) < 0)
    p.fit_hyper = false;  // never fitted: the same updates without any fit (the loop's own floor)
  else
    p.refit_lag = state.range(1);
  std::optional<Model> last;
  std::vector<double> times;
  for (auto _ : state) {
    Model m(p);
    times.clear();
    train(m, d.train, &times, true);
    last = std::move(m);
  }
  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  state.counters["worst_update_us"] = 1e6 * sorted.back();
  state.counters["p999_us"] = 1e6 * sorted[sorted.size() * 999 / 1000];
  state.counters["median_us"] = 1e6 * sorted[sorted.size() / 2];
  state.counters["over_200us"] = static_cast<double>(std::count_if(sorted.begin(), sorted.end(), [](double t) { return t > 200e-6; }));
  state.counters["nmse"] = nmse(*last, d.test);
}

void predict_var(benchmark::State& state, const std::string& name) {
  const int features = static_cast<int>(state.range(0));
  const Model& m = trained(name, features);
  const Data& d = data(name);
  const auto n = static_cast<std::size_t>(d.test.n_in), M = static_cast<std::size_t>(d.test.n_out);
  std::vector<double> y(M), sd(M);
  std::size_t i = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    m.predict(std::span<const double>(d.test.rows[i].data(), n), y, sd);
    benchmark::DoNotOptimize(y.data());
    if (++i == d.test.rows.size()) i = 0;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  state.counters["us_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  report_floor(state, 1e6 * seconds / static_cast<double>(state.iterations()), predict_work(m.params()));
}

void predict_after_snapshot(benchmark::State& state, const std::string& name) {
  const Model& m = trained(name, static_cast<int>(state.range(0)));
  const Data& d = data(name);
  std::vector<double> y(static_cast<std::size_t>(d.test.n_out)), sd(y.size());
  static const auto queries = alm::bench::queries_with_previous(d.test.n_out, 1, kRows);
  alm::bench::time_predictions_after_snapshot(state, m, queries, d.test.n_in, [&](const Model& s, std::span<const double> x) {
    s.predict(x, y, sd);
    benchmark::DoNotOptimize(y.data());
  });
}

}  // namespace

BENCHMARK_CAPTURE(update, cross_2to1, std::string("cross"))->Arg(500)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(update, joints_6to2, std::string("joints-2"))->Arg(500)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(update, joints_21to7, std::string("joints-7"))->Arg(200)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(update_paced, joints_21to7, std::string("joints-7"))
    ->Args({500, -1})
    ->Args({500, 0})
    ->Args({500, 2000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(predict_var, cross_2to1, std::string("cross"))->Arg(500);
BENCHMARK_CAPTURE(predict_var, joints_6to2, std::string("joints-2"))->Arg(500);
BENCHMARK_CAPTURE(predict_var, joints_21to7, std::string("joints-7"))->Arg(200)->Arg(500)->Arg(1000);
BENCHMARK_CAPTURE(predict_after_snapshot, joints_21to7, std::string("joints-7"))->Arg(500)->Arg(1000)->Iterations(200);

BENCHMARK_MAIN();
