// What an LWPR call must do, for the arithmetic floor of bench/floor.hpp: counted from the model
// the benchmark runs on (lwpr_bench.cpp), in its own file so that the benchmark stays the
// benchmark.
#pragma once

#include "floor.hpp"

#include <alm/lwpr.hpp>
#include <alm/lwpr_streams.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <stdexcept>
#include <vector>

namespace alm::bench::lwpr_floor {

using alm::lwpr::Model;
using alm::lwpr::Params;
namespace streams = alm::lwpr::streams;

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

inline std::vector<std::vector<FieldShape>> shapes(const Model& m) {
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
inline int coordinates_needed(const FieldShape& f, const std::vector<double>& xn, double q_cut, std::vector<double>& terms, bool* inside) {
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

inline alm::bench::Work screen(int coordinates) { return {8 * 2.0 * coordinates, 3.0 * coordinates}; }

inline alm::bench::Work local_prediction(const Params& p, int R) {
  const double N = p.n_in, r = std::max(1, R - 1);
  return {8 * (N + r * (2 * N + 6)), N + r * (2 * N + 6)};
}

inline alm::bench::Work local_update(const Params& p, int R) {
  const double N = p.n_in;
  alm::bench::Work w{8 * (2 * N + R * 8 * N + 40), 3 * N + R * 8 * N};
  if (p.update_D) w += {8 * 6 * N, 8 * N};
  return w;
}

inline std::vector<double> normalised(const Params& p, const double* x) {
  std::vector<double> xn(static_cast<std::size_t>(p.n_in));
  for (int i = 0; i < p.n_in; ++i) xn[static_cast<std::size_t>(i)] = x[i] / p.norm_in[i];
  return xn;
}

inline constexpr double kCutoff = 0.001;  // predict's and the update's (Gaussian kernel: w > cutoff <=> q < -2 ln cutoff)

// What a call at x must do on the model whose fields are `sh`; n_active: the fields it reads
// beyond the screen.
inline alm::bench::Work work_at(const Params& p, const std::vector<std::vector<FieldShape>>& sh, const double* x, bool learning, double* n_active) {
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
inline alm::bench::Work floor_of_predict(const Model& m, const streams::Stream& t, double* active) {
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

// What the update must do over one pass of the training stream by the fresh model m (every 50th
// sample counted, on the model as it is before learning it); the footprint is the final model's learning state as
// counted above, read once.
inline alm::bench::Work floor_of_update(Model m, const streams::Stream& s, double* active) {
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

}  // namespace alm::bench::lwpr_floor
