// The hyper-parameters' fit at the start: the exact GP's log marginal likelihood (Rasmussen &
// Williams 2006, eq. 5.8-5.9) on the buffered samples, maximised over log length scales, log sf
// and log sn by iRprop- (Igel & Hüsken 2003: sign-based steps, no line search, robust to the
// likelihood's scale). All outputs share K, so their likelihoods add.
#include "state.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace alm::ssgp::detail {

namespace {

constexpr double kMinNoise = 0.01;

struct Eval {
  double nlml = std::numeric_limits<double>::infinity();
  Eigen::VectorXd grad;  // d nlml / d theta, theta = (log ell (N), log sf, log sn)
};

Eval evaluate(const std::vector<Eigen::VectorXd>& X, const Eigen::MatrixXd& Y, const Eigen::VectorXd& theta) {
  const auto n = static_cast<Eigen::Index>(X.size());
  const Eigen::Index d = X.front().size(), m = Y.cols();
  const Eigen::VectorXd inv_ell2 = (-2.0 * theta.head(d)).array().exp();
  const double sf2 = std::exp(2.0 * theta[d]), sn2 = std::exp(2.0 * theta[d + 1]);
  Eigen::MatrixXd Kf(n, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    Kf(a, a) = sf2;
    for (Eigen::Index b = 0; b < a; ++b) {
      const double q = ((X[static_cast<std::size_t>(a)] - X[static_cast<std::size_t>(b)]).array().square() * inv_ell2.array()).sum();
      Kf(a, b) = Kf(b, a) = sf2 * std::exp(-0.5 * q);
    }
  }
  Eigen::MatrixXd K = Kf;
  K.diagonal().array() += sn2 + 1e-10 * sf2;
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  Eval e;
  if (llt.info() != Eigen::Success) return e;
  const Eigen::MatrixXd alpha = llt.solve(Y);
  double logdet = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) logdet += std::log(llt.matrixL()(i, i));
  e.nlml = 0.5 * (Y.array() * alpha.array()).sum() + static_cast<double>(m) * logdet;
  if (!std::isfinite(e.nlml)) return e;
  // W = M K^-1 - alpha alpha^T; d nlml / d theta = 1/2 tr(W dK/dtheta)
  const Eigen::MatrixXd W = static_cast<double>(m) * llt.solve(Eigen::MatrixXd::Identity(n, n)) - alpha * alpha.transpose();
  const Eigen::MatrixXd WK = W.cwiseProduct(Kf);
  e.grad.resize(d + 2);
  for (Eigen::Index i = 0; i < d; ++i) {
    double g = 0.0;
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < a; ++b) {
        const double dx = X[static_cast<std::size_t>(a)][i] - X[static_cast<std::size_t>(b)][i];
        g += WK(a, b) * dx * dx;
      }
    e.grad[i] = g * inv_ell2[i];  // both triangles: 2 x 1/2
  }
  e.grad[d] = WK.sum();            // 1/2 tr(W 2 Kf)
  e.grad[d + 1] = sn2 * W.trace();  // 1/2 tr(W 2 sn^2 I)
  return e;
}

}  // namespace

Hyper fit_hyper(const std::vector<Eigen::VectorXd>& X, const Eigen::MatrixXd& Y, const Hyper& start, int iterations) {
  const Eigen::Index d = X.front().size();
  Eigen::VectorXd theta(d + 2), lo(d + 2), hi(d + 2);
  for (Eigen::Index i = 0; i < d; ++i) {
    theta[i] = std::log(start.ell[static_cast<std::size_t>(i)]);
    lo[i] = theta[i] - std::log(1e3);
    hi[i] = theta[i] + std::log(1e3);
  }
  theta[d] = std::log(start.sf);
  theta[d + 1] = std::log(start.sn);
  // sf within [0.1, 10] and sn within [0.01, 2] of the outputs' spread: simulated samples carry
  // no noise and would take sn to zero, where the feature-space posterior amplifies rounding
  // and extrapolates wildly; 1 % keeps it well conditioned.
  lo[d] = std::log(0.1);
  hi[d] = std::log(10.0);
  lo[d + 1] = std::log(kMinNoise);
  hi[d + 1] = std::log(2.0);
  theta = theta.cwiseMax(lo).cwiseMin(hi);
  Eval cur = evaluate(X, Y, theta);
  Eigen::VectorXd best = theta;
  double best_nlml = cur.nlml;
  if (!std::isfinite(cur.nlml)) return start;
  Eigen::VectorXd step = Eigen::VectorXd::Constant(d + 2, 0.1), last = Eigen::VectorXd::Zero(d + 2);
  for (int it = 0; it < iterations; ++it) {
    Eigen::VectorXd g = cur.grad;
    for (Eigen::Index k = 0; k < d + 2; ++k) {
      if (g[k] * last[k] > 0)
        step[k] = std::min(step[k] * 1.2, 1.0);
      else if (g[k] * last[k] < 0) {
        step[k] = std::max(step[k] * 0.5, 1e-6);
        g[k] = 0.0;  // iRprop-: no step after a change of sign
      }
      if (g[k] > 0)
        theta[k] -= step[k];
      else if (g[k] < 0)
        theta[k] += step[k];
    }
    theta = theta.cwiseMax(lo).cwiseMin(hi);
    last = g;
    Eval next = evaluate(X, Y, theta);
    if (!std::isfinite(next.nlml)) {  // K not positive definite there: back to the best, smaller steps
      theta = best;
      step *= 0.5;
      last.setZero();
      cur = evaluate(X, Y, theta);
      continue;
    }
    cur = std::move(next);
    if (cur.nlml < best_nlml) {
      best_nlml = cur.nlml;
      best = theta;
    }
    if (step.maxCoeff() < 1e-4) break;
  }
  Hyper h;
  for (Eigen::Index i = 0; i < d; ++i) h.ell.push_back(std::exp(best[i]));
  h.sf = std::exp(best[d]);
  h.sn = std::exp(best[d + 1]);
  h.nlml = best_nlml;
  return h;
}

}  // namespace alm::ssgp::detail
