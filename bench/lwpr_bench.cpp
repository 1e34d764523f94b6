// LWPR throughput on the three benchmark streams of alm/lwpr_streams.hpp and dense and wide 21 -> 7
// cases (docs/learners.md, "Speed").
//
//   update       one pass of a fresh model over the 20,000-sample training stream; per sample
//   predict_conf prediction with confidence bounds on the test set of a trained model: the
//                calibrated bound (the default), and conf_reference_*: the same model, the
//                reference's bound (confidence_model = reference), so the two differ only in it
//   predict      prediction alone
//   predict_after_snapshot  the first prediction after a snapshot made on another thread,
//                against the next one (cold_us, warm_us)
//
// Counters: us_per_sample (wall-clock microseconds per sample), nmse (mean over outputs, on the
// test set, after one pass), rfs (receptive fields, all outputs); floor_us, the call's arithmetic
// floor on this machine (floor.hpp; what it counts: floor_of_predict and floor_of_update below),
// and x_floor = us_per_sample / floor_us; active (fields a prediction reads beyond the screen, or
// an update teaches, per sample, all outputs).
#include "floor.hpp"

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

// --- the arithmetic floor (floor.hpp) -------------------------------------------------------
//
// Per output, for N inputs, counted in doubles read or written (8 bytes each) and operations
// (the metric diagonal; diag_only, the default, the only case counted):
// * every field is looked at, without an index over the centres: a field the query leaves
//   outside the cutoff's distance q_cut needs only as many of its coordinates (the centre's and
//   the metric's, 2 doubles and 3 operations each) as it takes for the partial sum of
//   d_i (x_i - c_i)^2 to pass q_cut, taken in the best order for that query (the fewest any
//   coordinate-by-coordinate screen could read); a field inside it, all N;
// * a prediction, for every trustworthy field inside the cutoff (0.001): the local model, its
//   mean (N) and for each predicting projection (at least max(1, R - 1) of its R) u_r and p_r
//   (2N doubles), s_r = u_r^T x_res and x_res -= s_r p_r (2N operations), with a few scalars
//   (the slope, the projection's variance, the bound's statistics: 6 doubles, 6 operations);
// * an update, for every field inside the cutoff (trustworthy or not: those are the fields that
//   learn): the mean of the inputs (N read and written, 3N operations) and for each of its R
//   projections four N-vectors read and written (the PLS statistics, u_r, p_r) with 8N
//   operations; with update_D the metric's diagonal, its factor and rates (3N read and written,
//   8N operations), and 20 scalars.
// Not counted: the exponentials, divisions and square roots, making and pruning fields, the
// guard and the calibrated bound's statistics beyond the scalars above (so that the floor is
// what the reference's algorithm must do).
struct FieldShape {
  std::vector<double> c, d;  // centre and metric diagonal, normalised units
  int R = 0;
  bool trustworthy = false;
};

std::vector<std::vector<FieldShape>> shapes(const Model& m) {
  const Params& p = m.params();
  if (!p.diag_only) throw std::runtime_error("lwpr_bench: the floor counts diagonal metrics only");
  std::vector<std::vector<FieldShape>> out(static_cast<std::size_t>(m.n_out()));
  for (int d = 0; d < m.n_out(); ++d)
    for (int k = 0; k < m.num_fields(d); ++k) {
      const auto f = m.field(d, k);
      FieldShape s{std::vector<double>(static_cast<std::size_t>(p.n_in)), std::vector<double>(static_cast<std::size_t>(p.n_in)), f.pls_dim, f.trustworthy};
      for (int i = 0; i < p.n_in; ++i) {
        s.c[static_cast<std::size_t>(i)] = f.centre[i] / p.norm_in[i];
        s.d[static_cast<std::size_t>(i)] = f.metric(i, i);
      }
      out[static_cast<std::size_t>(d)].push_back(std::move(s));
    }
  return out;
}

// The screen of one field at xn (normalised): the coordinates it must read; inside: whether the
// field is within q_cut.
int coordinates_needed(const FieldShape& f, const std::vector<double>& xn, double q_cut, std::vector<double>& terms, bool* inside) {
  const std::size_t N = xn.size();
  terms.resize(N);
  double q = 0;
  for (std::size_t i = 0; i < N; ++i) q += terms[i] = f.d[i] * (xn[i] - f.c[i]) * (xn[i] - f.c[i]);
  *inside = q < q_cut;
  if (*inside) return static_cast<int>(N);
  std::sort(terms.begin(), terms.end(), std::greater<>());
  double partial = 0;
  for (std::size_t i = 0; i < N; ++i)
    if ((partial += terms[i]) >= q_cut) return static_cast<int>(i + 1);
  return static_cast<int>(N);
}

alm::bench::Work screen(int coordinates) { return {8 * 2.0 * coordinates, 3.0 * coordinates}; }

alm::bench::Work local_prediction(const Params& p, int R) {
  const double N = p.n_in, r = std::max(1, R - 1);
  return {8 * (N + r * (2 * N + 6)), N + r * (2 * N + 6)};
}

alm::bench::Work local_update(const Params& p, int R) {
  const double N = p.n_in;
  alm::bench::Work w{8 * (2 * N + R * 8 * N + 40), 3 * N + R * 8 * N};
  if (p.update_D) w += {8 * 6 * N, 8 * N};
  return w;
}

std::vector<double> normalised(const Params& p, const double* x) {
  std::vector<double> xn(static_cast<std::size_t>(p.n_in));
  for (int i = 0; i < p.n_in; ++i) xn[static_cast<std::size_t>(i)] = x[i] / p.norm_in[i];
  return xn;
}

constexpr double kCutoff = 0.001;  // predict's and the update's (Gaussian kernel: w > cutoff <=> q < -2 ln cutoff)

// What a call at x must do on the model whose fields are `sh`; n_active: the fields it reads
// beyond the screen.
alm::bench::Work work_at(const Params& p, const std::vector<std::vector<FieldShape>>& sh, const double* x, bool learning, double* n_active) {
  if (p.kernel != alm::lwpr::Kernel::gaussian) throw std::runtime_error("lwpr_bench: the floor counts the Gaussian kernel only");
  const double q_cut = -2.0 * std::log(kCutoff);
  const auto xn = normalised(p, x);
  std::vector<double> terms;
  alm::bench::Work w;
  for (const auto& fields : sh)
    for (const auto& f : fields) {
      bool inside = false;
      w += screen(coordinates_needed(f, xn, q_cut, terms, &inside));
      if (!inside) continue;
      if (learning) {
        w += local_update(p, f.R);
        ++*n_active;
      } else if (f.trustworthy) {
        w += local_prediction(p, f.R);
        ++*n_active;
      }
    }
  return w;
}

// What predict must do on the test set (the mean over its first 500 rows), and its footprint:
// every field's screen data and every trustworthy field's prediction data, all outputs.
alm::bench::Work floor_of_predict(const Model& m, const streams::Stream& t, double* active) {
  const Params& p = m.params();
  const auto sh = shapes(m);
  const std::size_t rows = std::min<std::size_t>(500, t.rows.size());
  alm::bench::Work w;
  double n_active = 0;
  for (std::size_t i = 0; i < rows; ++i) w += work_at(p, sh, t.rows[i].data(), false, &n_active);
  w.bytes /= static_cast<double>(rows);
  w.ops /= static_cast<double>(rows);
  *active = n_active / static_cast<double>(rows);
  for (const auto& fields : sh)
    for (const auto& f : fields) w.footprint += screen(p.n_in).bytes + (f.trustworthy ? local_prediction(p, f.R).bytes : 0.0);
  return w;
}

// What the update must do over one pass of the training stream (every 50th sample counted, on
// the model as it is before learning it); the footprint is the final model's learning state as
// counted above, read once.
alm::bench::Work floor_of_update(const std::string& name, const streams::Stream& s, double* active) {
  Model m(params_for(name, s.n_in, s.n_out));
  const Params& p = m.params();
  const auto n = static_cast<std::size_t>(s.n_in), M = static_cast<std::size_t>(s.n_out);
  alm::bench::Work w;
  double counted = 0, n_active = 0;
  for (std::size_t i = 0; i < s.rows.size(); ++i) {
    if (i % 50 == 0) {
      ++counted;
      w += work_at(p, shapes(m), s.rows[i].data(), true, &n_active);
    }
    m.update(std::span<const double>(s.rows[i].data(), n), std::span<const double>(s.rows[i].data() + n, M));
  }
  w.bytes /= counted;
  w.ops /= counted;
  *active = n_active / counted;
  for (const auto& fields : shapes(m))
    for (const auto& f : fields) w.footprint += screen(p.n_in).bytes + local_update(p, f.R).bytes / 2;
  return w;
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
    const auto w = floor_of_update(name, data(name).train, &active);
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
    const auto w = floor_of_predict(trained(name), data(name).test, &active);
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
// next one at the same query: cold_us and warm_us, medians over the iterations, and their ratio.
void predict_after_snapshot(benchmark::State& state, const std::string& name) {
  const Model& m = trained(name);
  const Data& d = data(name);
  const auto n = static_cast<std::size_t>(d.test.n_in), M = static_cast<std::size_t>(d.test.n_out);
  Model snapshot = m;
  std::vector<double> y(M), conf(M), cold, warm;
  std::size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::thread([&] { snapshot = m; }).join();
    const std::span<const double> x(d.test.rows[i].data(), n);
    if (++i == d.test.rows.size()) i = 0;
    state.ResumeTiming();
    auto t0 = std::chrono::steady_clock::now();
    snapshot.predict(x, y, conf);
    auto t1 = std::chrono::steady_clock::now();
    snapshot.predict(x, y, conf);
    auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(y.data());
    cold.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    warm.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  state.counters["cold_us"] = median(cold);
  state.counters["warm_us"] = median(warm);
  state.counters["cold_over_warm"] = median(cold) / median(warm);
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
