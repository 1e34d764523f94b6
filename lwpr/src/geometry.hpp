// Centres and distance metrics of one output's receptive fields, stored for the distance pass
// that every update and prediction makes over all fields: coordinate-major, so that the pass
// reads contiguous memory and the compiler vectorises it across fields.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace alm::lwpr::detail {

class Geometry {
 public:
  /// Forgets every field; metrics are diagonal (N numbers) or full (N x N).
  void reset(int n, bool diag_only) {
    n_ = n;
    diag_ = diag_only;
    cap_ = 0;
    centres_.clear();
    metrics_.clear();
  }

  /// Field k's centre c (N) and metric D (N x N); grows the storage as needed.
  void set(std::size_t k, const Eigen::VectorXd& c, const Eigen::MatrixXd& D) {
    if (k >= cap_) grow(std::max<std::size_t>(16, std::max(2 * cap_, k + 1)));
    for (int i = 0; i < n_; ++i) centres_[row(i) + k] = c[i];
    set_metric<0>(k, D);
  }

  /// Field k's metric after an update (its centre never moves).
  template <int Nc>
  void set_metric(std::size_t k, const Eigen::MatrixXd& D) {
    const int n = Nc > 0 ? Nc : n_;
    if (diag_) {
      for (int i = 0; i < n; ++i) metrics_[row(i) + k] = D(i, i);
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
    cap_ = cap;
  }

  int n_ = 0;
  bool diag_ = true;
  std::size_t cap_ = 0;          ///< fields the arrays have room for
  std::vector<double> centres_;  ///< (N x cap) row i: coordinate i of every centre
  std::vector<double> metrics_;  ///< diag: (N x cap) like centres_; full: cap blocks of N*N (column-major)
};

}  // namespace alm::lwpr::detail
