// Centres and distance metrics of one output's receptive fields, stored for the distance pass
// that every update and prediction makes over all fields: coordinate-major, so that the pass
// reads contiguous memory and the compiler vectorises it across fields.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace alm::lwpr::detail {

/// Test hooks (tests/lwpr_screen_test.cpp): whether screens are chosen at all (off: every pass
/// over the fields is the plain one, as before screening existed), and how many non-empty
/// screens this process has chosen.
struct Screening {
  static std::atomic<bool> enabled;
  static std::atomic<long> chosen;
};

/// The rows the screening pass reads: for each of its m coordinates i, x_i and the fields'
/// c_i and D_ii (from the first field of the range on).
struct ScreenRows {
  static constexpr int kMax = 16;
  int m = 0;
  double x[kMax];
  const double* c[kMax];
  const double* d[kMax];
};

/// Writes base + k for every k < count whose partial sum over rows is at most lim into out
/// (in increasing k) and returns how many; partial: scratch for count numbers (screen.cpp).
std::size_t screen_pass(const ScreenRows& rows, std::size_t count, double lim, std::uint32_t base, double* partial, std::uint32_t* out);

class Geometry {
 public:
  /// Forgets every field; metrics are diagonal (N numbers) or full (N x N).
  void reset(int n, bool diag_only) {
    n_ = n;
    diag_ = diag_only;
    cap_ = 0;
    centres_.clear();
    metrics_.clear();
    pairs_.clear();
    screen_.clear();
    calls_ = 0;
    chosen_ = false;
    unscreenable_ = false;
  }

  /// Field k's centre c (N) and metric D (N x N); grows the storage as needed.
  void set(std::size_t k, const Eigen::VectorXd& c, const Eigen::MatrixXd& D) {
    if (k >= cap_) grow(std::max<std::size_t>(16, std::max(2 * cap_, k + 1)));
    for (int i = 0; i < n_; ++i) centres_[row(i) + k] = c[i];
    if (diag_)
      for (int i = 0; i < n_; ++i) pairs_[pair(k, i)] = c[i];
    set_metric<0>(k, D);
  }

  /// Field k's metric after an update (its centre never moves).
  template <int Nc>
  void set_metric(std::size_t k, const Eigen::MatrixXd& D) {
    const int n = Nc > 0 ? Nc : n_;
    if (diag_) {
      for (int i = 0; i < n; ++i) metrics_[row(i) + k] = D(i, i);
      for (int i = 0; i < n; ++i) pairs_[pair(k, i) + 1] = D(i, i);
      // The screen's bound needs every term of q to be non-negative. Updates keep D_ii > 0; a
      // model read from a file may not: then this output is never screened (until reset).
      for (int i = 0; i < n; ++i)
        if (!(D(i, i) >= 0.0)) {
          unscreenable_ = true;
          screen_.clear();
        }
    } else {
      double* out = metrics_.data() + k * static_cast<std::size_t>(n * n);
      const double* in = D.data();
      for (int i = 0; i < n * n; ++i) out[i] = in[i];
    }
  }

  /// q[k - k0] = (x - c_k)^T D_k (x - c_k) for the fields k in [k0, k1); xn is normalised.
  template <int Nc>
  void distances(const double* xn, std::size_t k0, std::size_t k1, double* q) const {
    const int n = Nc > 0 ? Nc : n_;
    const std::size_t count = k1 - k0;
    for (std::size_t k = 0; k < count; ++k) q[k] = 0.0;
    if (diag_) {
      for (int i = 0; i < n; ++i) {
        const double xi = xn[i];
        const double* c = centres_.data() + row(i) + k0;
        const double* d = metrics_.data() + row(i) + k0;
        for (std::size_t k = 0; k < count; ++k) {
          const double dx = xi - c[k];
          q[k] += dx * (d[k] * dx);
        }
      }
      return;
    }
    for (std::size_t k = 0; k < count; ++k) {
      const double* D = metrics_.data() + (k0 + k) * static_cast<std::size_t>(n * n);
      double s = 0.0;
      for (int j = 0; j < n; ++j) {
        double Ddx = 0.0;
        for (int i = 0; i < n; ++i) Ddx += D[i + j * n] * (xn[i] - centres_[row(i) + k0 + k]);
        s += (xn[j] - centres_[row(j) + k0 + k]) * Ddx;
      }
      q[k] = s;
    }
  }

  /// The fields k in [k0, k1) that may have q_k < q_cut, in increasing k, into idx, with their
  /// q_k into q (both indexed by position in the list; q_k exactly as distances() computes it,
  /// some may be >= q_cut); returns how many. Every field left out has q_k >= q_cut as
  /// distances() computes it. With a screen (screens()), a first pass reads only the screen's
  /// coordinates of every field: a partial sum of the non-negative terms of q_k bounds it from
  /// below, and only the fields it does not rule out are completed, in the full pass's order
  /// (so their q_k are bit-identical to it). Without one, every field is listed. partial:
  /// scratch for k1 - k0 numbers.
  template <int Nc>
  std::size_t candidates(const double* xn, std::size_t k0, std::size_t k1, double q_cut, std::uint32_t* idx, double* q, double* partial) const {
    const std::size_t count = k1 - k0;
    if (screen_.empty()) {
      distances<Nc>(xn, k0, k1, q);
      for (std::size_t k = 0; k < count; ++k) idx[k] = static_cast<std::uint32_t>(k0 + k);
      return count;
    }
    const int n = Nc > 0 ? Nc : n_;
    ScreenRows rows;
    rows.m = static_cast<int>(screen_.size());
    for (int s = 0; s < rows.m; ++s) {
      const int i = screen_[static_cast<std::size_t>(s)];
      rows.x[s] = xn[i];
      rows.c[s] = centres_.data() + row(i) + k0;
      rows.d[s] = metrics_.data() + row(i) + k0;
    }
    // Both sums are of at most n non-negative terms, each rounded: the computed full sum is at
    // least the computed partial one times (1 - 2 n eps); a relative margin of 1e-9 covers that
    // for any n below 10^6.
    const std::size_t m = screen_pass(rows, count, q_cut * (1.0 + 1e-9), static_cast<std::uint32_t>(k0), partial, idx);
    // The survivors' full distances, in the full pass's order, from the field-major copy: four
    // fields at a time, so that their sums (each a chain of n dependent additions) overlap.
    std::size_t j = 0;
    for (; j + 4 <= m; j += 4) {
      const double* c0 = pairs_.data() + pair(idx[j], 0);
      const double* c1 = pairs_.data() + pair(idx[j + 1], 0);
      const double* c2 = pairs_.data() + pair(idx[j + 2], 0);
      const double* c3 = pairs_.data() + pair(idx[j + 3], 0);
      double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
      for (int i = 0; i < n; ++i) {
        const double x = xn[i];
        const double d0 = x - c0[2 * i], d1 = x - c1[2 * i], d2 = x - c2[2 * i], d3 = x - c3[2 * i];
        s0 += d0 * (c0[2 * i + 1] * d0);
        s1 += d1 * (c1[2 * i + 1] * d1);
        s2 += d2 * (c2[2 * i + 1] * d2);
        s3 += d3 * (c3[2 * i + 1] * d3);
      }
      q[j] = s0, q[j + 1] = s1, q[j + 2] = s2, q[j + 3] = s3;
    }
    for (; j < m; ++j) {
      const double* cd = pairs_.data() + pair(idx[j], 0);
      double s = 0.0;
      for (int i = 0; i < n; ++i) {
        const double dx = xn[i] - cd[2 * i];
        s += dx * (cd[2 * i + 1] * dx);
      }
      q[j] = s;
    }
    return m;
  }

  /// The sum of every number of the distance pass's arrays (to read them into the caches).
  double touch() const {
    double s = 0.0;
    for (const auto* v : {&centres_, &metrics_, &pairs_})
      for (double x : *v) s += x;
    return s;
  }

  /// The sum of the numbers the screening pass reads first (the screen's rows of the centres and
  /// metrics; with no screen, every row): read last, they are what the caches hold.
  double touch_screen() const {
    double s = 0.0;
    auto rows = [&](int i) {
      for (std::size_t k = 0; k < cap_; ++k) s += centres_[row(i) + k] + (diag_ ? metrics_[row(i) + k] : 0.0);
    };
    if (screen_.empty())
      for (int i = 0; i < n_; ++i) rows(i);
    else
      for (int i : screen_) rows(i);
    return s;
  }

  /// Whether candidates() screens (it then may leave fields out).
  bool screens() const { return !screen_.empty(); }

  /// Chooses the screen of candidates() for the first K fields and cutoff q_cut, at the first
  /// call with 64 fields or more and every 1024th call after it: the coordinates are ranked by
  /// how far apart the centres lie along them on the scale of the metrics (mean D_ii times the
  /// variance of c_i), and the screen takes as many of the first (up to 8) as minimises the
  /// estimated cost per call, K (m + 1) for the pass plus 2 N per survivor, the survivors counted
  /// at 8 of the fields' own centres; none when a plain pass is cheaper. Diagonal metrics and N >= 6 only.
  /// Only the speed of an update or prediction depends on the choice, never its result.
  void maybe_choose_screen(std::size_t K, double q_cut) {
    if (!diag_ || n_ < 6 || K < 64 || unscreenable_) return;
    if (!Screening::enabled.load(std::memory_order_relaxed)) {
      screen_.clear();
      return;
    }
    if (chosen_ && ++calls_ < 1024) return;
    calls_ = 0;
    chosen_ = true;
    choose_screen(K, q_cut);
  }

  /// out = x - c_k, (N), from the copy the distance pass has just read.
  template <int Nc>
  void offset(std::size_t k, const double* xn, double* out) const {
    const int n = Nc > 0 ? Nc : n_;
    for (int i = 0; i < n; ++i) out[i] = xn[i] - centres_[row(i) + k];
  }

  /// out = D_k (x - c_k), (N).
  void metric_times(std::size_t k, const double* xn, double* out) const {
    if (diag_) {
      for (int i = 0; i < n_; ++i) out[i] = metrics_[row(i) + k] * (xn[i] - centres_[row(i) + k]);
      return;
    }
    const double* D = metrics_.data() + k * static_cast<std::size_t>(n_ * n_);
    for (int j = 0; j < n_; ++j) {
      double s = 0.0;
      for (int i = 0; i < n_; ++i) s += D[i + j * n_] * (xn[i] - centres_[row(i) + k]);
      out[j] = s;
    }
  }

 private:
  std::size_t row(int i) const { return static_cast<std::size_t>(i) * cap_; }
  std::size_t pair(std::size_t k, int i) const { return 2 * (k * static_cast<std::size_t>(n_) + static_cast<std::size_t>(i)); }

  void grow(std::size_t cap) {
    std::vector<double> c(static_cast<std::size_t>(n_) * cap, 0.0);
    for (int i = 0; i < n_; ++i)
      std::copy_n(centres_.begin() + static_cast<std::ptrdiff_t>(row(i)), cap_, c.begin() + static_cast<std::ptrdiff_t>(i * cap));
    std::vector<double> m;
    if (diag_) {
      m.assign(static_cast<std::size_t>(n_) * cap, 0.0);
      for (int i = 0; i < n_; ++i)
        std::copy_n(metrics_.begin() + static_cast<std::ptrdiff_t>(row(i)), cap_, m.begin() + static_cast<std::ptrdiff_t>(i * cap));
    } else {
      m = metrics_;
      m.resize(static_cast<std::size_t>(n_ * n_) * cap, 0.0);
    }
    centres_.swap(c);
    metrics_.swap(m);
    if (diag_) pairs_.resize(2 * static_cast<std::size_t>(n_) * cap, 0.0);
    cap_ = cap;
  }

  int n_ = 0;
  bool diag_ = true;
  std::size_t cap_ = 0;          ///< fields the arrays have room for
  std::vector<double> centres_;  ///< (N x cap) row i: coordinate i of every centre
  std::vector<double> metrics_;  ///< diag: (N x cap) like centres_; full: cap blocks of N*N (column-major)
  std::vector<double> pairs_;    ///< diag: (2 N x cap) field-major (c_0, D_00, c_1, D_11, ...) per field
  std::vector<int> screen_;      ///< coordinates candidates() screens on (empty: none)
  int calls_ = 0;                ///< maybe_choose_screen calls since the last choice
  bool chosen_ = false;          ///< a choice was made since reset()
  bool unscreenable_ = false;    ///< a metric had a negative (or NaN) diagonal entry since reset()

  void choose_screen(std::size_t K, double q_cut);  // screen.cpp
};

}  // namespace alm::lwpr::detail
