// Normalised mean squared error, thesis eq. 5.2: per output, sum (y - yhat)^2 / (N var y),
// averaged over the outputs. NaN for fewer than two samples or an output without variance.
// Accumulated one sample at a time (the truth's variance by Welford's update), in constant
// memory, so that a run's whole history can be scored from its file.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace alm::experiment {

class Nmse {
 public:
  void add(const Eigen::VectorXd& truth, const Eigen::VectorXd& pred) {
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
  double value() const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (n_ < 2) return nan;
    double total = 0;
    for (Eigen::Index d = 0; d < m2_.size(); ++d) total += m2_[d] > 0 ? sse_[d] / m2_[d] : nan;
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

}  // namespace alm::experiment
