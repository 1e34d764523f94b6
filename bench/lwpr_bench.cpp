// LWPR throughput on the three benchmark streams of alm/lwpr_streams.hpp and dense and wide 21 -> 7
// cases (docs/learners.md, "Speed").
//
//   update       one pass of a fresh model over the 20,000-sample training stream; per sample
//   predict_conf prediction with confidence bounds on the test set of a trained model: the
//                calibrated bound (the default), and conf_reference_*: the same model, the
//                reference's bound (confidence_model = reference), so the two differ only in it
//   predict      prediction alone
//   predict_after_snapshot  the first prediction after a snapshot made on another thread,
//                against the next one (cold_us, warm_us), and after the snapshot was read once
//                on this thread (Model::warm: warmed_us, the read itself warm_pass_us), or after
//                a prediction at the state a 1 kHz tick earlier (Learner::warm_near: near_us,
//                that prediction near_pass_us)
//
// Counters: us_per_sample (wall-clock microseconds per sample), nmse (mean over outputs, on the
// test set, after one pass), rfs (receptive fields, all outputs); floor_us, the call's arithmetic
// floor on this machine (floor.hpp; what it counts: lwpr_floor.hpp),
// and x_floor = us_per_sample / floor_us; active (fields a prediction reads beyond the screen, or
// an update teaches, per sample, all outputs).
#include "floor.hpp"
#include "snapshot_timing.hpp"
#include "lwpr_floor.hpp"

#include <alm/lwpr.hpp>
#include <alm/learn/nmse.hpp>
#include <alm/lwpr_streams.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <thread>
#include <cmath>
#include <map>
#include <optional>

namespace {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;
namespace lwpr_floor = alm::bench::lwpr_floor;

constexpr long kRows = 20000;

// The stream a case runs on: "joints-7-dense" and "joints-7-wide" are the joints-7 stream with
// other parameters.
std::string stream_of(const std::string& name) { return name.rfind("joints-7-", 0) == 0 ? "joints-7" : name; }

// The parameters of each case, as in docs/learners.md: the cross benchmark's settings; for the joint
// streams init_D = 0.5 on inputs scaled by 1 (q), 3 (qdot) and 10 (qddot); and joints-7-dense,
// the reference library's defaults but init_D = 8 on unscaled inputs: narrow fields, ~4,700 of
// them after one pass; joints-7-wide, init_D = 0.05 on unscaled inputs: wide fields, a few
// percent of them active at a query.
Params params_for(const std::string& name, int n_in, int n_out) {
  Params p(n_in, n_out);
  if (name == "joints-7-dense") {
    p.set("init_D", "8");
  } else if (name == "joints-7-wide") {
    p.set("init_D", "0.05");
  } else if (name == "cross") {
    p.set("init_D", "50");
    p.set("init_alpha", "250");
    p.set("w_gen", "0.2");
  } else {
    const int J = n_out;
    p.set("init_D", "0.5");
    for (int j = 0; j < J; ++j) {
      p.norm_in[j] = 1;
      p.norm_in[J + j] = 3;
      p.norm_in[2 * J + j] = 10;
    }
  }
  return p;
}

struct Data {
  streams::Stream train, test;
};

const Data& data(const std::string& name) {
  static std::map<std::string, Data> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const std::string stream = stream_of(name);
    it = cache.emplace(name, Data{streams::make(stream, kRows, 1), streams::make(stream, kRows, 1, true)}).first;
  }
  return it->second;
}

void train(Model& m, const streams::Stream& s) {
  const auto n = static_cast<std::size_t>(s.n_in), M = static_cast<std::size_t>(s.n_out);
  for (const auto& r : s.rows) m.update(std::span<const double>(r.data(), n), std::span<const double>(r.data() + n, M));
}

double nmse(const Model& m, const streams::Stream& t) {
  alm::learn::Nmse score;  // thesis eq. 5.2, mean over the outputs
  std::vector<double> y(static_cast<std::size_t>(t.n_out));
  const auto n = static_cast<std::size_t>(t.n_in);
  for (const auto& r : t.rows) {
    m.predict(std::span<const double>(r.data(), n), y);
    score.add(std::span<const double>(r.data() + n, y.size()), y);
  }
  return score.value();
}

int total_fields(const Model& m) {
  int k = 0;
  for (int v : m.num_fields()) k += v;
  return k;
}

const Model& trained(const std::string& name) {
  static std::map<std::string, Model> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const Data& d = data(name);
    Model m(params_for(name, d.train.n_in, d.train.n_out));
    train(m, d.train);
    it = cache.emplace(name, std::move(m)).first;
  }
  return it->second;
}

struct Floor {
  double us = 0, active = 0, footprint_mb = 0;
};

Floor floor_of(const alm::bench::Work& w, double active) {
  return {1e6 * alm::bench::floor_seconds(w), active, w.footprint / 1e6};
}

const Floor& update_floor(const std::string& name) {
  static std::map<std::string, Floor> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    double active = 0;
    const auto w = lwpr_floor::floor_of_update(Model(params_for(name, data(name).train.n_in, data(name).train.n_out)), data(name).train, &active);
    it = cache.emplace(name, floor_of(w, active)).first;
  }
  return it->second;
}

void report_floor(benchmark::State& state, double us_per_sample, const Floor& f) {
  state.counters["floor_us"] = f.us;
  state.counters["x_floor"] = us_per_sample / f.us;
  state.counters["active"] = f.active;
  state.counters["footprint_MB"] = f.footprint_mb;
  state.counters["peak_Gops"] = alm::bench::peak_ops() / 1e9;
  state.counters["read_GBps"] = alm::bench::bandwidth(f.footprint_mb * 1e6) / 1e9;
}

void update(benchmark::State& state, const std::string& name) {
  const Data& d = data(name);
  const Floor& fl = update_floor(name);
  std::optional<Model> last;
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Model m(params_for(name, d.train.n_in, d.train.n_out));
    train(m, d.train);
    benchmark::DoNotOptimize(m.n_data());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.PauseTiming();
    last = std::move(m);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * kRows);
  state.counters["us_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kRows) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["nmse"] = nmse(*last, d.test);
  state.counters["rfs"] = total_fields(*last);
  report_floor(state, 1e6 * seconds / static_cast<double>(state.iterations() * kRows), fl);
}

const Model& trained_reference(const std::string& name) {
  static std::map<std::string, Model> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Model m = trained(name);
    Params p = m.params();
    p.confidence_model = alm::lwpr::ConfidenceModel::reference;
    m.set_params(p);
    it = cache.emplace(name, std::move(m)).first;
  }
  return it->second;
}

const Floor& predict_floor(const std::string& name) {
  static std::map<std::string, Floor> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    double active = 0;
    const auto w = lwpr_floor::floor_of_predict(trained(name), data(name).test, &active);
    it = cache.emplace(name, floor_of(w, active)).first;
  }
  return it->second;
}

void predict(benchmark::State& state, const std::string& name, bool with_conf, bool reference = false) {
  const Model& m = reference ? trained_reference(name) : trained(name);
  const Data& d = data(name);
  const Floor& fl = predict_floor(name);
  const auto n = static_cast<std::size_t>(d.test.n_in), M = static_cast<std::size_t>(d.test.n_out);
  std::vector<double> y(M), conf(M);
  std::size_t i = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const auto& r = d.test.rows[i];
    if (with_conf)
      m.predict(std::span<const double>(r.data(), n), y, conf);
    else
      m.predict(std::span<const double>(r.data(), n), y);
    benchmark::DoNotOptimize(y.data());
    if (++i == d.test.rows.size()) i = 0;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  state.SetItemsProcessed(state.iterations());
  state.counters["us_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rfs"] = total_fields(m);
  report_floor(state, 1e6 * seconds / static_cast<double>(state.iterations()), fl);
}

// The first prediction after a snapshot (a copy of the trained model assigned into the one the
// reader holds, made on another thread, as the asynchronous learner's publish does) against the
// next one at the same query: cold_us and warm_us, medians over the iterations, and their ratio;
// warmed_us and near_us after the two ways of warming it (snapshot_timing.hpp).
void predict_after_snapshot(benchmark::State& state, const std::string& name) {
  const Model& m = trained(name);
  const Data& d = data(name);
  std::vector<double> y(static_cast<std::size_t>(d.test.n_out)), conf(y.size());
  static const auto queries = alm::bench::queries_with_previous(d.test.n_out, 1, kRows);
  alm::bench::time_predictions_after_snapshot(state, m, queries, d.test.n_in, [&](const Model& s, std::span<const double> x) {
    s.predict(x, y, conf);
    benchmark::DoNotOptimize(y.data());
  });
  state.counters["rfs"] = total_fields(m);
}

}  // namespace

BENCHMARK_CAPTURE(update, cross_2to1, std::string("cross"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(update, joints_6to2, std::string("joints-2"))->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(update, joints_21to7, std::string("joints-7"))->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(update, joints_21to7_dense, std::string("joints-7-dense"))->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(update, joints_21to7_wide, std::string("joints-7-wide"))->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(predict, conf_cross_2to1, std::string("cross"), true);
BENCHMARK_CAPTURE(predict, conf_joints_6to2, std::string("joints-2"), true);
BENCHMARK_CAPTURE(predict, conf_joints_21to7, std::string("joints-7"), true);
BENCHMARK_CAPTURE(predict, conf_joints_21to7_dense, std::string("joints-7-dense"), true);
BENCHMARK_CAPTURE(predict, conf_joints_21to7_wide, std::string("joints-7-wide"), true);
BENCHMARK_CAPTURE(predict, conf_reference_cross_2to1, std::string("cross"), true, true);
BENCHMARK_CAPTURE(predict, conf_reference_joints_6to2, std::string("joints-2"), true, true);
BENCHMARK_CAPTURE(predict, conf_reference_joints_21to7, std::string("joints-7"), true, true);
BENCHMARK_CAPTURE(predict, cross_2to1, std::string("cross"), false);
BENCHMARK_CAPTURE(predict, joints_6to2, std::string("joints-2"), false);
BENCHMARK_CAPTURE(predict, joints_21to7, std::string("joints-7"), false);
BENCHMARK_CAPTURE(predict, joints_21to7_dense, std::string("joints-7-dense"), false);
BENCHMARK_CAPTURE(predict, joints_21to7_wide, std::string("joints-7-wide"), false);
BENCHMARK_CAPTURE(predict_after_snapshot, joints_21to7, std::string("joints-7"))->Iterations(200);
BENCHMARK_CAPTURE(predict_after_snapshot, joints_21to7_dense, std::string("joints-7-dense"))->Iterations(200);

BENCHMARK_MAIN();
