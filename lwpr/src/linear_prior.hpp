// The extrapolation term's global linear prior (docs/confidence.md, "Extrapolation"): where no
// field reaches a query, LWPR's prediction and bound come from one linear model of every sample
// learned, y = W^T z with z = [x / norm_in, 1], fitted by recursive least squares (ridge lambda
// on every weight), and its Bayesian predictive variance s^2 (1 + z^T P z) with
// P = (lambda I + sum z z^T)^-1 and s^2 the residuals' mean square. Inverse dynamics along
// movements that span the state space is nearly linear over a few trajectories (torques as
// inertia times acceleration plus slowly varying gravity): the 7-DOF stream's new movements,
// which no narrow field reaches, are predicted to nMSE 0.02-0.08 after five trajectories, where
// the outputs' mean scores 1.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <span>

namespace alm::lwpr::detail {

struct LinearPrior {
  /// Ridge on the weights, in the normalised units x / norm_in: negligible after a few samples
  /// of unit scale, and it keeps the recursion's P well conditioned (1/lambda at the start).
  static constexpr double kLambda = 1e-3;
  /// Inputs above this are not worth a dense (N+1)^2 matrix per model: the prior stays off.
  static constexpr int kMaxInputs = 64;

  std::int64_t n = 0;   ///< samples learned
  Eigen::MatrixXd P;    ///< (N+1 x N+1) (lambda I + sum z z^T)^-1, symmetric
  Eigen::MatrixXd W;    ///< (N+1 x M) the weights, outputs in the caller's units
  Eigen::VectorXd sse;  ///< (M) the ridge objective at W: the penalised sum of squared residuals

  bool on() const { return P.size() > 0; }
  /// Predicts once it has seen twice as many samples as it has weights per output.
  bool ready() const { return on() && n > 2 * P.rows(); }

  void reset(int n_in, int n_out) {
    n = 0;
    if (n_in > kMaxInputs) {
      P.resize(0, 0), W.resize(0, 0), sse.resize(0);
      return;
    }
    P = Eigen::MatrixXd::Identity(n_in + 1, n_in + 1) / kLambda;
    W = Eigen::MatrixXd::Zero(n_in + 1, n_out);
    sse = Eigen::VectorXd::Zero(n_out);
  }
  void clear() { P.resize(0, 0), W.resize(0, 0), sse.resize(0), n = 0; }

  /// Learns one sample (xn: the normalised input, N; y: M, caller units); g, e: scratch of N+1
  /// and M. Returns false, changing nothing, where the step would not be finite or P has lost
  /// its definiteness (1 + z^T P z < 1/2; never seen, and then the sample is not learned).
  bool update(const double* xn, std::span<const double> y, Eigen::VectorXd& g, Eigen::VectorXd& e) {
    const Eigen::Index N1 = P.rows(), N = N1 - 1, M = W.cols();
    // g = P z, den = 1 + z^T P z
    double den = 1.0, gmax = 0.0;
    for (Eigen::Index i = 0; i < N1; ++i) {
      double s = P(i, N);
      for (Eigen::Index j = 0; j < N; ++j) s += P(i, j) * xn[j];
      g[i] = s;
      den += s * (i < N ? xn[i] : 1.0);
      gmax = std::max(gmax, std::abs(s));
    }
    double emax = 0.0;
    for (Eigen::Index d = 0; d < M; ++d) {
      double s = W(N, d);
      for (Eigen::Index j = 0; j < N; ++j) s += W(j, d) * xn[j];
      e[d] = y[static_cast<std::size_t>(d)] - s;
      emax = std::max(emax, std::abs(e[d]));
    }
    // the checks mirror the products below: c (g_i g_j), g_i (c e_d), (c e_d) e_d
    if (!(den >= 0.5 && std::isfinite(den)) || !std::isfinite(gmax * gmax) || !std::isfinite(emax)) return false;
    const double c = 1.0 / den;
    if (!std::isfinite(gmax * (c * emax))) return false;
    for (Eigen::Index d = 0; d < M; ++d)
      if (!std::isfinite(sse[d] + (c * e[d]) * e[d])) return false;
    for (Eigen::Index d = 0; d < M; ++d) {
      const double ce = c * e[d];
      sse[d] += ce * e[d];
      for (Eigen::Index i = 0; i < N1; ++i) W(i, d) += g[i] * ce;
    }
    for (Eigen::Index j = 0; j < N1; ++j)  // c (g_i g_j): P stays symmetric bit for bit
      for (Eigen::Index i = 0; i < N1; ++i) P(i, j) -= c * (g[i] * g[j]);
    ++n;
    return true;
  }

  /// The prediction of output d at the normalised input xn.
  double mean(const double* xn, Eigen::Index d) const {
    const Eigen::Index N = P.rows() - 1;
    double s = W(N, d);
    for (Eigen::Index j = 0; j < N; ++j) s += W(j, d) * xn[j];
    return s;
  }
  /// z^T P z at xn (>= 0), with P z written into pz (N+1).
  double leverage(const double* xn, double* pz) const {
    const Eigen::Index N1 = P.rows(), N = N1 - 1;
    double lev = 0.0;
    for (Eigen::Index i = 0; i < N1; ++i) {
      double s = P(i, N);
      for (Eigen::Index j = 0; j < N; ++j) s += P(i, j) * xn[j];
      pz[i] = s;
      lev += s * (i < N ? xn[i] : 1.0);
    }
    return std::max(0.0, lev);
  }
  /// s^2 of output d: the residuals' mean square over the samples beyond the weights' number.
  double residual_variance(Eigen::Index d) const { return sse[d] / static_cast<double>(n - P.rows()); }
};

}  // namespace alm::lwpr::detail
