// The extrapolation term's global linear prior (docs/confidence.md, "Extrapolation"): where no
// field reaches a query, LWPR's prediction and bound come from one linear model of every sample
// learned, y = W^T z with z = [x / norm_in, 1], fitted by recursive least squares, and its
// Bayesian predictive variance s^2 (1 + z^T P z) with P = (lambda I + sum z z^T)^-1 and s^2 the
// residuals' mean square. Inverse dynamics along movements that span the state space is nearly
// linear over a few trajectories (torques as inertia times acceleration plus slowly varying
// gravity): the 7-DOF stream's new movements, which no narrow field reaches, are predicted to
// nMSE 0.02-0.08 after five trajectories, where the outputs' mean scores 1.
//
// Two ridges. The prediction's weights W are the ridge solution with lambda_mean = 1 on every
// weight (one sample's worth of belief, in the normalised inputs, that a weight is 0), through
// their own recursion Pm = (lambda_mean I + sum z z^T)^-1. Along one movement the inputs are
// nearly collinear (positions, velocities and accelerations of one path in time), and the
// least-squares weights along the directions the movement barely spans are large and of either
// sign; they move by as much with every new sample, and the fields that learn what the prior
// leaves (linear_residual) then chase them. The bound keeps the weak ridge lambda = 1e-3: its
// leverage z^T P z is the uncertainty of the weights along directions the samples never spanned,
// which the unit ridge would claim to know (a unit ridge for both: 65 of 180 queries along an
// input the samples never moved within 2 sigma, against >= 162 with the weak one); and the weak
// ridge's own weights Ww give the shrinkage's bias, z^T (Ww - W), which the bound adds:
//   sigma_lin^2 = s^2 (1 + z^T P z) + (z^T (Ww - W))^2
// (without it, fresh samples of a nearly exact linear function queried far from where it was
// learned fall within 1 sigma 51 % of the time: the bias, not the noise, is the error there).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

namespace alm::lwpr::detail {

struct LinearPrior {
  /// The bound's ridge, in the normalised units x / norm_in: negligible after a few samples of
  /// unit scale, and it keeps the recursion's P well conditioned (1/lambda at the start).
  static constexpr double kLambda = 1e-3;
  /// The weights' ridge (the mean's), in the same units.
  static constexpr double kMeanLambda = 1.0;
  /// Inputs above this are not worth a dense (N+1)^2 matrix per model: the prior stays off.
  static constexpr int kMaxInputs = 64;

  std::int64_t n = 0;   ///< samples learned
  Eigen::MatrixXd P;    ///< (N+1 x N+1) (lambda I + sum z z^T)^-1, symmetric: the bound's
  Eigen::MatrixXd Pm;   ///< (N+1 x N+1) (lambda_mean I + sum z z^T)^-1, symmetric: the weights'
  Eigen::MatrixXd W;    ///< (N+1 x M) the weights (ridge lambda_mean), outputs in the caller's units
  Eigen::MatrixXd Ww;   ///< (N+1 x M) the weak ridge's weights (lambda), the same units
  Eigen::VectorXd sse;  ///< (M) the ridge objective at W: the penalised sum of squared residuals

  bool on() const { return P.size() > 0; }
  /// Predicts once it has seen twice as many samples as it has weights per output.
  bool ready() const { return on() && n > 2 * P.rows(); }

  void reset(int n_in, int n_out) {
    n = 0;
    if (n_in > kMaxInputs) {
      clear();
      return;
    }
    P = Eigen::MatrixXd::Identity(n_in + 1, n_in + 1) / kLambda;
    Pm = Eigen::MatrixXd::Identity(n_in + 1, n_in + 1) / kMeanLambda;
    W = Eigen::MatrixXd::Zero(n_in + 1, n_out);
    Ww = W;
    sse = Eigen::VectorXd::Zero(n_out);
  }
  void clear() { P.resize(0, 0), Pm.resize(0, 0), W.resize(0, 0), Ww.resize(0, 0), sse.resize(0), n = 0; }

  /// Learns one sample (xn: the normalised input, N; y: M, caller units); g, gm: scratch of N+1,
  /// e: of 2 M. Returns false, changing nothing, where the step would not be finite or P or Pm
  /// has lost its definiteness (1 + z^T P z < 1/2; never seen, and then the sample is not
  /// learned).
  bool update(const double* xn, std::span<const double> y, Eigen::VectorXd& g, Eigen::VectorXd& gm, Eigen::VectorXd& e) {
    const Eigen::Index N1 = P.rows(), M = W.cols();
    // g = P z, den = 1 + z^T P z; gm, den_m the same of Pm
    double gmax = 0.0, gmmax = 0.0;
    const double den = gain(P, xn, g.data(), gmax, 1.0), den_m = gain(Pm, xn, gm.data(), gmmax, 1.0);
    double emax = 0.0;
    for (Eigen::Index d = 0; d < M; ++d) {  // e: the residuals of W, then of Ww
      e[d] = y[static_cast<std::size_t>(d)] - mean(xn, d);
      e[M + d] = y[static_cast<std::size_t>(d)] - weak_mean(xn, d);
      emax = std::max({emax, std::abs(e[d]), std::abs(e[M + d])});
    }
    // the checks mirror the products below: c (g_i g_j), g_i (c e_d), (c e_d) e_d, and of Pm
    if (!(den >= 0.5 && std::isfinite(den)) || !(den_m >= 0.5 && std::isfinite(den_m))) return false;
    if (!std::isfinite(gmax * gmax) || !std::isfinite(gmmax * gmmax) || !std::isfinite(emax)) return false;
    const double c = 1.0 / den, c_m = 1.0 / den_m;
    if (!std::isfinite(gmmax * (c_m * emax)) || !std::isfinite(gmax * (c * emax))) return false;
    for (Eigen::Index d = 0; d < M; ++d)
      if (!std::isfinite(sse[d] + (c_m * e[d]) * e[d])) return false;
    for (Eigen::Index d = 0; d < M; ++d) {
      const double ce = c_m * e[d], cw = c * e[M + d];
      sse[d] += ce * e[d];
      for (Eigen::Index i = 0; i < N1; ++i) W(i, d) += gm[i] * ce;
      for (Eigen::Index i = 0; i < N1; ++i) Ww(i, d) += g[i] * cw;
    }
    for (Eigen::Index j = 0; j < N1; ++j)  // c (g_i g_j): P and Pm stay symmetric bit for bit
      for (Eigen::Index i = 0; i < N1; ++i) {
        P(i, j) -= c * (g[i] * g[j]);
        Pm(i, j) -= c_m * (gm[i] * gm[j]);
      }
    ++n;
    return true;
  }

  /// The prediction of output d at the normalised input xn.
  double mean(const double* xn, Eigen::Index d) const { return dot(W, xn, d); }
  /// The weak ridge's prediction (the bound's bias term is their difference).
  double weak_mean(const double* xn, Eigen::Index d) const { return dot(Ww, xn, d); }
  /// z^T P z at xn (>= 0), with P z written into pz (N+1).
  double leverage(const double* xn, double* pz) const {
    double unused = 0.0;
    return std::max(0.0, gain(P, xn, pz, unused, 0.0));
  }
  /// s^2 of output d: the residuals' mean square over the samples beyond the weights' number
  /// (the ridge objective less its penalty lambda_mean |W_d|^2: the residuals' own sum).
  double residual_variance(Eigen::Index d) const {
    return std::max(0.0, sse[d] - kMeanLambda * W.col(d).squaredNorm()) / static_cast<double>(n - P.rows());
  }

 private:
  static double dot(const Eigen::MatrixXd& A, const double* xn, Eigen::Index d) {
    const Eigen::Index N = A.rows() - 1;
    double s = A(N, d);
    for (Eigen::Index j = 0; j < N; ++j) s += A(j, d) * xn[j];
    return s;
  }
  // A z into az (N+1) and start + z^T A z, with the largest |(A z)_i| in amax.
  static double gain(const Eigen::MatrixXd& A, const double* xn, double* az, double& amax, double start) {
    const Eigen::Index N1 = A.rows(), N = N1 - 1;
    double den = start;
    for (Eigen::Index i = 0; i < N1; ++i) {
      double s = A(i, N);
      for (Eigen::Index j = 0; j < N; ++j) s += A(i, j) * xn[j];
      az[i] = s;
      den += s * (i < N ? xn[i] : 1.0);
      amax = std::max(amax, std::abs(s));
    }
    return den;
  }
};

}  // namespace alm::lwpr::detail
