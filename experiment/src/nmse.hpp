// Normalised mean squared error, thesis eq. 5.2: per output, sum (y - yhat)^2 / (N var y),
// averaged over the outputs. NaN for fewer than two samples or an output without variance.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace alm::experiment {

inline double nmse(const std::vector<Eigen::VectorXd>& truth, const std::vector<Eigen::VectorXd>& pred) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (truth.size() < 2 || truth.size() != pred.size()) return nan;
  const auto n = truth.front().size();
  double total = 0;
  for (Eigen::Index d = 0; d < n; ++d) {
    double mean = 0, var = 0, sse = 0;
    for (const auto& t : truth) mean += t[d];
    mean /= static_cast<double>(truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      var += (truth[i][d] - mean) * (truth[i][d] - mean);
      sse += (truth[i][d] - pred[i][d]) * (truth[i][d] - pred[i][d]);
    }
    total += var > 0 ? sse / var : nan;
  }
  return total / static_cast<double>(n);
}

}  // namespace alm::experiment
