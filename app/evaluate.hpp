// What `alm lwpr fit` and `alm fit` measure of a learner on a test table: nMSE (thesis eq. 5.2)
// per output, the bound's coverage, the time of one prediction with its bound. Works on any
// model with n_in(), n_out() and predict(x, y, conf) on spans (lwpr::Model, learn::Learner).
#pragma once

#include "csv.hpp"

#include <alm/learn/nmse.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <stdexcept>
#include <vector>

namespace alm::app {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Applies `--set key=value` options to a learner's parameters (LWPR's or SSGP's Params, whose
/// errors are of type E); throws std::runtime_error naming the option.
template <class E, class P>
void apply_sets(P& p, const std::vector<std::string>& sets) {
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw std::runtime_error("--set '" + kv + "': expected key=value");
    try {
      p.set(kv.substr(0, eq), kv.substr(eq + 1));
    } catch (const E& e) {
      throw std::runtime_error("--set " + kv + ": " + e.what());
    }
  }
}

inline nlohmann::ordered_json to_json(const std::vector<double>& v) {
  auto a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(x);
  return a;
}

struct Evaluation {
  std::vector<double> nmse;
  double nmse_mean = 0;
  std::vector<double> coverage_1sigma, coverage_2sigma;  ///< per output: of the rows with a finite bound, the fraction with |error| <= k sigma
  double conf_coverage = 0;                              ///< of the (row, output) pairs with a finite bound, the fraction within it
  double conf_finite = 0;                                ///< fraction of (row, output) pairs with a finite bound
  double predict_conf_us = 0;                            ///< mean time of one predict with confidence
};

// nMSE (thesis eq. 5.2) per output over a table whose rows are (x, y).
template <class M>
Evaluation evaluate(const M& m, const Table& t, bool time_it) {
  const int n = m.n_in(), M_out = m.n_out();
  const std::size_t rows = t.rows();
  Evaluation ev;
  if (rows == 0) throw std::runtime_error("test set has no rows");
  std::vector<double> y(static_cast<std::size_t>(M_out)), conf(y.size());
  learn::Nmse score;
  long finite = 0, within = 0;
  std::vector<long> finite_d(y.size(), 0), within1(y.size(), 0), within2(y.size(), 0);
  for (std::size_t i = 0; i < rows; ++i) {
    const double* r = t.row(i);
    m.predict(std::span<const double>(r, static_cast<std::size_t>(n)), y, conf);
    score.add(std::span<const double>(r + n, y.size()), y);
    for (int d = 0; d < M_out; ++d) {
      const auto k = static_cast<std::size_t>(d);
      const double err = y[k] - r[n + d];
      if (std::isfinite(conf[k])) {
        ++finite;
        ++finite_d[k];
        if (std::abs(err) <= conf[k]) ++within, ++within1[k];
        if (std::abs(err) <= 2.0 * conf[k]) ++within2[k];
      }
    }
  }
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double f = static_cast<double>(finite_d[k]);
    ev.coverage_1sigma.push_back(finite_d[k] ? static_cast<double>(within1[k]) / f : std::numeric_limits<double>::quiet_NaN());
    ev.coverage_2sigma.push_back(finite_d[k] ? static_cast<double>(within2[k]) / f : std::numeric_limits<double>::quiet_NaN());
  }
  ev.nmse = score.per_output();
  for (double v : ev.nmse) ev.nmse_mean += v / M_out;
  ev.conf_finite = static_cast<double>(finite) / static_cast<double>(rows * static_cast<std::size_t>(M_out));
  ev.conf_coverage = finite > 0 ? static_cast<double>(within) / static_cast<double>(finite) : 0.0;

  if (time_it) {
    // Repeat whole passes until the total is long enough to time reliably.
    long calls = 0;
    const auto t0 = Clock::now();
    double elapsed = 0;
    do {
      for (std::size_t i = 0; i < rows; ++i) m.predict(std::span<const double>(t.row(i), static_cast<std::size_t>(n)), y, conf);
      calls += static_cast<long>(rows);
      elapsed = seconds_since(t0);
    } while (elapsed < 0.2 && calls < 50'000'000);
    ev.predict_conf_us = 1e6 * elapsed / static_cast<double>(calls);
  }
  return ev;
}


/// The JSON line of `alm lwpr fit` and `alm fit`: the same keys, in the same order, for every
/// learner. `sizes`: the model's size per output (n_rfs); `conf_scale`: LWPR's calibration
/// scale per output, null for a learner without one.
inline nlohmann::ordered_json fit_json(const Evaluation& ev, const std::vector<int>& sizes, double update_us, long rejected,
                                       nlohmann::ordered_json conf_scale, std::size_t train_rows, std::size_t test_rows, int epochs) {
  nlohmann::ordered_json j;
  j["nmse"] = to_json(ev.nmse);
  j["nmse_mean"] = ev.nmse_mean;
  auto n = nlohmann::ordered_json::array();
  for (int k : sizes) n.push_back(k);
  j["n_rfs"] = n;
  j["update_us"] = update_us;
  j["predict_conf_us"] = ev.predict_conf_us;
  j["conf_coverage"] = ev.conf_coverage;
  j["coverage_1sigma"] = to_json(ev.coverage_1sigma);
  j["coverage_2sigma"] = to_json(ev.coverage_2sigma);
  j["conf_finite"] = ev.conf_finite;
  j["rejected_updates"] = rejected;
  j["conf_scale"] = std::move(conf_scale);
  j["train_rows"] = train_rows;
  j["test_rows"] = test_rows;
  j["epochs"] = epochs;
  return j;
}

}  // namespace alm::app
