// alm/learn/nmse.hpp — the normalised mean squared error, thesis eq. 5.2, the one definition
// every score in ALM uses (runs, sweeps, `alm lwpr fit` / `alm fit`, the benchmarks, the tests):
//
//     nMSE_d = sum_i (y_id - yhat_id)^2 / (N var_d),   var_d = (1/N) sum_i (y_id - mean_d)^2,
//
// per output d, and their mean over the outputs. NaN for fewer than two samples or an output
// whose truth does not vary. Accumulated one sample at a time (the truth's variance by Welford's
// update) in constant memory, so that a run's whole history can be scored from its file.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace alm::learn {

class Nmse {
 public:
  /// Adds one sample: the truth and the prediction, one value per output (the same outputs for
  /// every sample; std::invalid_argument otherwise).
  template <class T, class P>
  void add(const Eigen::MatrixBase<T>& truth, const Eigen::MatrixBase<P>& pred) {
    if (truth.size() != pred.size() || (n_ > 0 && truth.size() != mean_.size()))
      throw std::invalid_argument("nmse: a sample of " + std::to_string(truth.size()) + " truths and " + std::to_string(pred.size()) +
                                  " predictions, after samples of " + std::to_string(mean_.size()));
    if (n_ == 0) {
      mean_ = Eigen::VectorXd::Zero(truth.size());
      m2_ = sse_ = mean_;
    }
    ++n_;
    const Eigen::VectorXd delta = truth - mean_;
    mean_ += delta / static_cast<double>(n_);
    m2_ += delta.cwiseProduct(truth - mean_);
    sse_ += (truth - pred).cwiseAbs2();
  }
  void add(std::span<const double> truth, std::span<const double> pred) {
    add(Eigen::Map<const Eigen::VectorXd>(truth.data(), static_cast<Eigen::Index>(truth.size())),
        Eigen::Map<const Eigen::VectorXd>(pred.data(), static_cast<Eigen::Index>(pred.size())));
  }
  /// Samples added.
  long count() const { return n_; }
  /// nMSE of output d.
  double output(Eigen::Index d) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return n_ < 2 || !(m2_[d] > 0) ? nan : sse_[d] / m2_[d];
  }
  /// nMSE of every output.
  std::vector<double> per_output() const {
    std::vector<double> v;
    for (Eigen::Index d = 0; d < m2_.size(); ++d) v.push_back(output(d));
    return v;
  }
  /// The mean over the outputs (NaN if any output's is).
  double value() const {
    if (n_ < 2) return std::numeric_limits<double>::quiet_NaN();
    double total = 0;
    for (Eigen::Index d = 0; d < m2_.size(); ++d) total += output(d);
    return total / static_cast<double>(m2_.size());
  }

 private:
  long n_ = 0;
  Eigen::VectorXd mean_, m2_, sse_;  ///< per output: running mean and sum of squares of the truth, squared errors
};

inline double nmse(const std::vector<Eigen::VectorXd>& truth, const std::vector<Eigen::VectorXd>& pred) {
  if (truth.size() != pred.size()) return std::numeric_limits<double>::quiet_NaN();
  Nmse a;
  for (std::size_t i = 0; i < truth.size(); ++i) a.add(truth[i], pred[i]);
  return a.value();
}

/// The learning curve of thesis Fig. 5.3b for one output, as the live view and `alm plot` draw
/// it: element i is the mean squared error over the window of samples (i - window, i] whose
/// prediction is finite, divided by the variance of the truth over the whole series (eq. 5.2
/// with the series' variance: a window's own variance would make the curve jump wherever the
/// torque is flat); NaN for i < window, where no sample of the window has a prediction, or where
/// the truth does not vary. O(n): a running sum, summed afresh every `window` samples.
inline std::vector<double> running_nmse(std::span<const double> truth, std::span<const double> pred, std::size_t window) {
  if (truth.size() != pred.size()) throw std::invalid_argument("running nmse: " + std::to_string(truth.size()) + " truths, " + std::to_string(pred.size()) + " predictions");
  if (window < 1) throw std::invalid_argument("running nmse: the window must hold at least one sample");
  const std::size_t n = truth.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(n, nan);
  double mean = 0, m2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double delta = truth[i] - mean;
    mean += delta / static_cast<double>(i + 1);
    m2 += delta * (truth[i] - mean);
  }
  const double var = n > 0 ? m2 / static_cast<double>(n) : 0.0;
  if (!(var > 0)) return out;
  auto err = [&](std::size_t j, double& sq) {
    const double e = pred[j] - truth[j];
    if (!std::isfinite(e)) return 0;
    sq += e * e;
    return 1;
  };
  double sum = 0;
  long count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= window && i % window == 0) {  // afresh: no cancellation carried along a long run
      sum = 0;
      count = 0;
      for (std::size_t j = i - window + 1; j <= i; ++j) count += err(j, sum);
    } else {
      count += err(i, sum);
      if (i >= window) {
        double gone = 0;
        count -= err(i - window, gone);
        sum -= gone;
      }
    }
    if (i >= window && count > 0) out[i] = std::max(0.0, sum) / static_cast<double>(count) / var;
  }
  return out;
}

}  // namespace alm::learn
