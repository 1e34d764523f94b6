// Distance-metric adaptation of one receptive field: a stochastic gradient step on the
// penalised leave-one-out cross-validation cost (Vijayakumar, D'Souza & Schaal 2005, eq. 5-8
// and Appendix A), optionally with second-order incremental delta-bar-delta meta learning of the
// rates (Sutton 1992), and the reference library's safeguards (rate halving, clamping).
//
// D = M^T M with M upper triangular; only the upper triangle of M, alpha, h, b is used.
#pragma once

#include "state.hpp"

#include <algorithm>
#include <cmath>

namespace alm::lwpr::detail {

// Derivatives of the kernel w and of the penalty J2 = gamma sum D_ij^2 with respect to M, and
// their second derivatives (for meta learning). penalty2 = 2 gamma.
template <int Nc>
void dist_derivatives(const Field& f, const Eigen::VectorXd& dx, double dwdq, double ddwdqdq, double penalty2, bool diag_only, bool meta,
                      Workspace& ws) {
  const int n = Nc > 0 ? Nc : static_cast<int>(dx.size());
  const auto& M = f.M;
  const auto& D = f.D;
  if (diag_only) {
    for (int k = 0; k < n; ++k) {
      const double aux = 2.0 * M(k, k);
      const double dqdM = dx[k] * dx[k] * aux;
      ws.dwdM(k, k) = dqdM * dwdq;
      ws.dJ2dM(k, k) = penalty2 * D(k, k) * aux;
      if (meta) {
        ws.ddwdMdM(k, k) = ddwdqdq * dqdM * dqdM + 2.0 * dwdq * dx[k] * dx[k];
        ws.ddJ2dMdM(k, k) = penalty2 * (2.0 * D(k, k) + aux * aux);
      }
    }
    return;
  }
  for (int a = 0; a < n; ++a) {
    for (int m = a; m < n; ++m) {
      double dqdM = 0.0, sum_aux = 0.0, sum_aux1 = 0.0;
      for (int i = a; i < n; ++i) {
        const double M_ai = M(a, i);
        dqdM += dx[i] * M_ai;
        sum_aux += D(i, m) * M_ai;
        if (meta) sum_aux1 += (i == m ? 2.0 : 1.0) * M_ai * M_ai;
      }
      dqdM *= 2.0 * dx[m];
      ws.dwdM(a, m) = dqdM * dwdq;
      ws.dJ2dM(a, m) = 2.0 * penalty2 * sum_aux;
      if (meta) {
        ws.ddwdMdM(a, m) = ddwdqdq * dqdM * dqdM + 2.0 * dwdq * dx[m] * dx[m];
        ws.ddJ2dMdM(a, m) = 2.0 * penalty2 * (D(m, m) + sum_aux1);
      }
    }
  }
}

/// Stochastic leave-one-out gradient step on M (Vijayakumar 2005, sec. 3.2 and appendix), with
/// IDBD meta learning of alpha when p.meta. w, dwdq, ddwdqdq: the kernel and its q-derivatives
/// at the sample; ws.dx must hold x - c (normalised).
template <int Nc>
void update_distance_metric(const Params& p, Field& f, double w, double dwdq, double ddwdqdq, const RegressionResult& err, Workspace& ws) {
  const int n = Nc > 0 ? Nc : p.n_in;
  const int R = f.n_reg;
  // Gradients are only taken once the field has seen enough data for its statistics to settle.
  auto deriv_ok = [&](int i) { return f.n_data[i] * (1.0 - f.lambda[0]) > 0.1; };
  if (!deriv_ok(0)) return;

  const double e = err.e, e_cv = err.e_cv;
  const double e2 = e * e, e_cv2 = e_cv * e_cv;
  double* __restrict Ps = ws.Ps.data();    // s_r / SSs2_r
  double* __restrict Pse = ws.Pse.data();  // e s_r / SSs2_r
  const double* __restrict s = f.s.data();
  double lev = 0.0;  // leverage h = w s^T S^-1 s of the sample
  for (int i = 0; i < R; ++i) {
    if (deriv_ok(i)) {
      Ps[i] = s[i] / f.SSs2[i];
      Pse[i] = e * Ps[i];
      lev += s[i] * Ps[i];
    } else {
      Ps[i] = Pse[i] = 0.0;
    }
  }
  lev *= w;

  const double W = f.sum_w[0];  // already includes this sample
  const double inv_W = 1.0 / W;
  double E;
  if (R == 1)
    E = f.sum_e_cv2[0];
  else
    E = f.n_data[R - 1] > 2.0 * n ? f.sum_e_cv2[R - 1] : f.sum_e_cv2[R - 2];

  // Learning is slowed while the CV error is far above the fitting error: (sum_e2 / E)^4 <= 1.
  double trans_mul = f.sum_e2 / (E + 1e-10);
  trans_mul *= trans_mul;
  trans_mul *= trans_mul;
  trans_mul = std::min(trans_mul, 1.0);

  double dJ1dw = -E * inv_W + e_cv2;
  for (int i = 0; i < R; ++i) dJ1dw -= 2.0 * Pse[i] * f.H[i] + 2.0 * Ps[i] * Ps[i] * f.r[i];
  dJ1dw *= inv_W;
  const double wW = w * inv_W;

  dist_derivatives<Nc>(f, ws.dx, dwdq, ddwdqdq, 2.0 * p.penalty / n, p.diag_only, p.meta, ws);

  double ddJ1dwdw = 0.0;
  if (p.meta) {
    double sPse = 0.0;
    for (int i = 0; i < R; ++i) sPse += s[i] * Pse[i];
    ddJ1dwdw = 2.0 * (e2 * lev / w - e_cv2 * inv_W) + E * inv_W * inv_W;
    for (int i = 0; i < R; ++i) ddJ1dwdw += 4.0 * (Pse[i] * inv_W + Ps[i] * sPse) * f.H[i];
    ddJ1dwdw *= inv_W;
  }

  // Visit the upper triangle (only the diagonal when diag_only).
  auto for_each_entry = [&](auto&& fn) {
    for (int j = 0; j < n; ++j) {
      if (p.diag_only)
        fn(j, j);
      else
        for (int i = 0; i <= j; ++i) fn(i, j);
    }
  };

  double maxM = 0.0;
  for_each_entry([&](int i, int j) { maxM = std::max(maxM, std::abs(f.M(i, j))); });

  // dJ/dM = (w/W) dJ2/dM + dJ1/dw dw/dM, stored in dJ2dM.
  auto& dJdM = ws.dJ2dM;
  for_each_entry([&](int i, int j) { dJdM(i, j) = wW * dJdM(i, j) + ws.dwdM(i, j) * dJ1dw; });

  if (p.meta) {
    for_each_entry([&](int i, int j) {
      const double dw = ws.dwdM(i, j);
      const double ddJdMdM = wW * ws.ddJ2dMdM(i, j) + ws.ddwdMdM(i, j) * dJ1dw + dw * dw * ddJ1dwdw;
      const double step = std::clamp(p.meta_rate * trans_mul * dJdM(i, j) * f.h(i, j), -0.1, 0.1);
      const double b = std::clamp(f.b(i, j) - step, -10.0, 10.0);
      f.b(i, j) = b;
      const double alpha = std::exp(b);
      f.alpha(i, j) = alpha;
      // IDBD's trace decays by [1 - alpha x^2]+ (Sutton 1992), a factor in [0, 1]. Here the
      // curvature ddJ/dMdM can be negative; the reference library then lets the factor exceed
      // 1, h grows geometrically, overflows, and NaN reaches b, alpha, M and D. Clamped to 1.
      const double decay = std::clamp(1.0 - alpha * ddJdMdM * trans_mul, 0.0, 1.0);
      f.h(i, j) = f.h(i, j) * decay - alpha * trans_mul * dJdM(i, j);
    });
  }

  // Gradient step; a step larger than a tenth of M halves that rate instead (the reference's
  // safeguard). So does a step that would take a diagonal entry of M more than halfway to zero,
  // past it, or below sqrt(DBL_MIN) (ALM's): D = M^T M stays positive definite and its diagonal
  // a normal double, where the reference's M_ii can cross zero and D_ii underflow to 0 (a field
  // whose metric keeps shrinking, infinitely wide in that direction, stops at 1.5e-154).
  constexpr double kMinDiagM = 1.4916681462400413e-154;  // sqrt(DBL_MIN)
  for_each_entry([&](int i, int j) {
    const double delta = f.alpha(i, j) * trans_mul * dJdM(i, j);
    const double next = f.M(i, j) - delta;
    const bool diag_ok = i != j || (std::abs(next) >= 0.5 * std::abs(f.M(i, j)) && std::abs(next) >= kMinDiagM && next * f.M(i, j) > 0.0);
    if (delta > 0.1 * maxM || !diag_ok) {
      f.alpha(i, j) *= 0.5;
    } else {
      f.M(i, j) = next;
    }
  });

  if (p.diag_only) {
    for (int j = 0; j < n; ++j) f.D(j, j) = f.M(j, j) * f.M(j, j);
  } else {
    for (int j = 0; j < n; ++j) {
      for (int i = j; i < n; ++i) {
        double d = 0.0;
        for (int k = 0; k <= j; ++k) d += f.M(k, i) * f.M(k, j);
        f.D(i, j) = d;
      }
      for (int i = 0; i < j; ++i) f.D(i, j) = f.D(j, i);
    }
  }

  const double inv_1h = 1.0 / (1.0 - lev);
  for (int i = 0; i < R; ++i) {
    if (!deriv_ok(i)) continue;
    f.H[i] = f.lambda[i] * f.H[i] + (w * inv_1h) * s[i] * e_cv * trans_mul;
    f.r[i] = f.lambda[i] * f.r[i] + (w * w * e_cv2 * inv_1h) * s[i] * s[i] * trans_mul;
  }
}

}  // namespace alm::lwpr::detail
