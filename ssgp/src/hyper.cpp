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


struct Eval {
  double nlml = std::numeric_limits<double>::infinity();
  Eigen::VectorXd grad;  // d nlml / d theta, theta = (log ell (N), log sf, log sn)
};

// The matrices of one evaluation, allocated once per fit (each is n x n: reallocating them every
// step cost more than the arithmetic).
struct Workspace {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> X;  // n x N, the inputs, a row each
  Eigen::MatrixXd Kf, K;  // the kernel matrix without and with the noise; K then holds its Cholesky factor
  Eigen::MatrixXd W;      // M K^-1 - alpha alpha^T
  Eigen::MatrixXd alpha;  // K^-1 Y
  Workspace(const std::vector<Eigen::VectorXd>& xs, Eigen::Index m) {
    const auto n = static_cast<Eigen::Index>(xs.size());
    X.resize(n, xs.front().size());
    for (Eigen::Index a = 0; a < n; ++a) X.row(a) = xs[static_cast<std::size_t>(a)].transpose();
    Kf.resize(n, n);
    K.resize(n, n);
    W.resize(n, n);
    alpha.resize(n, m);
  }
};

Eval evaluate(Workspace& w, const Eigen::MatrixXd& Y, const Eigen::VectorXd& theta) {
  const Eigen::Index n = w.X.rows(), d = w.X.cols(), m = Y.cols();
  const Eigen::VectorXd inv_ell2 = (-2.0 * theta.head(d)).array().exp();
  const double sf2 = std::exp(2.0 * theta[d]), sn2 = std::exp(2.0 * theta[d + 1]);
  for (Eigen::Index b = 0; b < n; ++b) {  // column by column (column-major), lower triangle
    w.Kf(b, b) = sf2;
    for (Eigen::Index a = b + 1; a < n; ++a) {
      double q = 0.0;
      for (Eigen::Index i = 0; i < d; ++i) {
        const double dx = w.X(a, i) - w.X(b, i);
        q += dx * dx * inv_ell2[i];
      }
      w.Kf(a, b) = sf2 * std::exp(-0.5 * q);
    }
  }
  w.K.triangularView<Eigen::Lower>() = w.Kf.triangularView<Eigen::Lower>();
  w.K.diagonal().array() += sn2 + 1e-10 * sf2;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(w.K);  // in place: K's lower triangle becomes L
  Eval e;
  if (llt.info() != Eigen::Success) return e;
  w.alpha = llt.solve(Y);
  double logdet = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) logdet += std::log(w.K(i, i));
  e.nlml = 0.5 * (Y.array() * w.alpha.array()).sum() + static_cast<double>(m) * logdet;
  if (!std::isfinite(e.nlml)) return e;
  // W = M K^-1 - alpha alpha^T; d nlml / d theta = 1/2 tr(W dK/dtheta) (both symmetric: the
  // lower triangle counted twice, the diagonal once)
  w.W.setIdentity();
  llt.solveInPlace(w.W);
  w.W *= static_cast<double>(m);
  w.W.noalias() -= w.alpha * w.alpha.transpose();
  e.grad = Eigen::VectorXd::Zero(d + 2);
  double sum_wk = 0.0;
  for (Eigen::Index b = 0; b < n; ++b) {
    sum_wk += w.W(b, b) * sf2;
    for (Eigen::Index a = b + 1; a < n; ++a) {
      const double wk = w.W(a, b) * w.Kf(a, b);
      sum_wk += 2.0 * wk;
      for (Eigen::Index i = 0; i < d; ++i) {
        const double dx = w.X(a, i) - w.X(b, i);
        e.grad[i] += wk * dx * dx;
      }
    }
  }
  for (Eigen::Index i = 0; i < d; ++i) e.grad[i] *= inv_ell2[i];  // 2 (both triangles) x 1/2
  e.grad[d] = sum_wk;                  // 1/2 tr(W 2 Kf)
  e.grad[d + 1] = sn2 * w.W.trace();   // 1/2 tr(W 2 sn^2 I)
  return e;
}

}  // namespace

Hyper fit_hyper(const std::vector<Eigen::VectorXd>& X, const Eigen::MatrixXd& Y, const Hyper& start, int iterations,
                const std::vector<double>& ell_min, double sn_min) {
  const Eigen::Index d = X.front().size();
  Eigen::VectorXd theta(d + 2), lo(d + 2), hi(d + 2);
  for (Eigen::Index i = 0; i < d; ++i) {
    theta[i] = std::log(start.ell[static_cast<std::size_t>(i)]);
    lo[i] = theta[i] - std::log(1e3);
    if (!ell_min.empty() && ell_min[static_cast<std::size_t>(i)] > 0) lo[i] = std::max(lo[i], std::log(ell_min[static_cast<std::size_t>(i)]));
    hi[i] = theta[i] + std::log(1e3);
  }
  theta[d] = std::log(start.sf);
  theta[d + 1] = std::log(start.sn);
  // sf within [0.1, 10] and sn within [sn_min, 2] of the outputs' spread: simulated samples carry
  // no noise and would take sn to zero, where the feature-space posterior amplifies rounding
  // and extrapolates wildly; 1 % (the default) keeps it well conditioned.
  lo[d] = std::log(0.1);
  hi[d] = std::log(10.0);
  lo[d + 1] = std::log(sn_min);
  hi[d + 1] = std::log(2.0);
  theta = theta.cwiseMax(lo).cwiseMin(hi);
  Workspace w(X, Y.cols());
  Eval cur = evaluate(w, Y, theta);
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
    Eval next = evaluate(w, Y, theta);
    if (!std::isfinite(next.nlml)) {  // K not positive definite there: back to the best, smaller steps
      theta = best;
      step *= 0.5;
      last.setZero();
      cur = evaluate(w, Y, theta);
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
