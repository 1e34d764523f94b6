// Incremental partial least squares of one receptive field (Vijayakumar, D'Souza & Schaal 2005,
// Table 3 "Incremental locally weighted PLS"), with the reference library's safeguards.
//
// Written with plain loops over columns: N and R are small, and Eigen's dynamic-size
// expressions cost more in set-up than in arithmetic at these sizes. Every function is a
// template on Nc, the input dimension when known at compile time (0: read it at run time), so
// that the loops of small models unroll.
#pragma once

#include "state.hpp"

#include <cmath>

namespace alm::lwpr::detail {

template <int Nc>
inline double dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

/// leverage: also compute RegressionResult::sS2_before (the calibrated bound's online scale needs
/// it for trustworthy fields only).
/// s_before (R, may be null): the sample's projections with the statistics before the update.
template <int Nc>
RegressionResult update_regression(Field& f, const Eigen::VectorXd& xmz_v, double ymz, double w, Workspace& ws, bool leverage,
                                   double* s_before = nullptr) {
  const int n = Nc > 0 ? Nc : static_cast<int>(xmz_v.size());
  const int R = f.n_reg;
  // Every array is distinct: say so, so that the compiler may keep values in registers.
  const double* __restrict xmz = xmz_v.data();
  double* __restrict xres = ws.xres.data();  // (N x R): x_0 = x - mean_x, x_{j+1} = x_j - p_j s_j
  double* __restrict yres = ws.yres.data();
  double* __restrict e_cv = ws.e_cv.data();
  double* __restrict ytarget = ws.ytarget.data();
  double* __restrict inv_norm = ws.Ps.data();  // scratch: 1/|SXresYres_j|, then 1/SSs2_j
  double* __restrict s = f.s.data();
  double* __restrict U = f.U.data();
  double* __restrict P = f.P.data();
  double* __restrict beta = f.beta.data();
  double* __restrict lambda = f.lambda.data();
  double* __restrict sum_w = f.sum_w.data();
  double* __restrict SSs2 = f.SSs2.data();
  double* __restrict SSYres = f.SSYres.data();
  double* __restrict SXresYres = f.SXresYres.data();
  double* __restrict SSXres = f.SSXres.data();

  // Projections with the statistics before this sample: leave-one-out residuals.
  for (int i = 0; i < n; ++i) xres[i] = xmz[i];
  for (int j = 0; j < R - 1; ++j) {
    const double* xj = xres + j * n;
    double* xj1 = xres + (j + 1) * n;
    const double* pj = P + j * n;
    const double sj = s[j] = dot<Nc>(U + j * n, xj, n);
    for (int i = 0; i < n; ++i) xj1[i] = xj[i] - pj[i] * sj;
  }
  s[R - 1] = dot<Nc>(U + (R - 1) * n, xres + (R - 1) * n, n);
  if (s_before)
    for (int j = 0; j < R; ++j) s_before[j] = s[j];

  yres[0] = beta[0] * s[0];
  for (int j = 1; j < R; ++j) yres[j] = beta[j] * s[j] + yres[j - 1];
  for (int j = 0; j < R; ++j) {
    sum_w[j] = sum_w[j] * lambda[j] + w;
    e_cv[j] = ymz - yres[j];
  }
  ytarget[0] = ymz;
  for (int j = 0; j < R - 1; ++j) ytarget[j + 1] = e_cv[j];
  const int n_pred = f.n_pred(n);
  const double yres_before = yres[n_pred - 1];
  double sS2_before = 0.0;  // leverage of the old statistics, for the calibrated bound
  if (leverage)
    for (int j = 0; j < n_pred; ++j) sS2_before += s[j] * s[j] / SSs2[j];

  // Sufficient statistics of all projections first, so that their divisions overlap.
  double norms = 0.0;  // sum of the |SXresYres_j|^2: finite exactly when all of them are
  for (int j = 0; j < R; ++j) {
    const double lam = lambda[j];
    const double lambda_slow = 0.9 + 0.1 * lam;  // projection directions forget more slowly
    const double wsj = w * s[j];
    const double wyt = w * ytarget[j];
    const double* xj = xres + j * n;
    double* sxy = SXresYres + j * n;
    double* sxx = SSXres + j * n;
    double norm2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double v = sxy[i] = sxy[i] * lambda_slow + wyt * xj[i];
      norm2 += v * v;
      sxx[i] = lam * sxx[i] + wsj * xj[i];
    }
    inv_norm[j] = norm2 > 1e-24 ? 1.0 / std::sqrt(norm2) : 0.0;  // 0: numerical safety, keep U
    norms += norm2;
    SSs2[j] = lam * SSs2[j] + s[j] * wsj;
    SSYres[j] = lam * SSYres[j] + ytarget[j] * wsj;
  }
  double ws2_SSs2 = 0.0;
  for (int j = 0; j < R; ++j) {
    const double inv = 1.0 / SSs2[j];
    const double wsj = w * s[j];
    beta[j] = SSYres[j] * inv;
    const double* sxy = SXresYres + j * n;
    const double* sxx = SSXres + j * n;
    double* uj = U + j * n;
    double* pj = P + j * n;
    if (inv_norm[j] != 0.0)
      for (int i = 0; i < n; ++i) uj[i] = inv_norm[j] * sxy[i];
    for (int i = 0; i < n; ++i) pj[i] = sxx[i] * inv;
    ws2_SSs2 += wsj * wsj * inv;
  }
  f.SSp = lambda[R - 1] * f.SSp + ws2_SSs2;

  // Projections with the updated statistics, and the prediction they make. The newest
  // projection only counts once it has seen more than 2N samples.
  double* __restrict xu = ws.xu.data();
  for (int i = 0; i < n; ++i) xu[i] = xmz[i];
  double ypred = 0.0;  // accumulated as the projections come, not reloaded from s
  for (int j = 0; j < R - 1; ++j) {
    const double sj = s[j] = dot<Nc>(U + j * n, xu, n);
    ypred += beta[j] * sj;
    const double* pj = P + j * n;
    for (int i = 0; i < n; ++i) xu[i] -= pj[i] * sj;
  }
  const double s_last = s[R - 1] = dot<Nc>(U + (R - 1) * n, xu, n);

  RegressionResult out{};
  out.yres_before = yres_before;
  out.sS2_before = sS2_before;
  out.sxy_finite = std::isfinite(norms);
  if (f.n_data[R - 1] > 2.0 * n) {
    ypred += beta[R - 1] * s_last;
    out.e_cv = e_cv[R - 1];
  } else {
    out.e_cv = R >= 2 ? e_cv[R - 2] : ymz;  // with no trusted projection the CV residual is y
  }
  out.e = ymz - ypred;

  if (f.n_data[0] * (1.0 - lambda[0]) > 0.1) {
    f.sum_e2 = f.sum_e2 * lambda[R - 1] + w * out.e * out.e;
    double* __restrict sum_e_cv2 = f.sum_e_cv2.data();
    for (int j = 0; j < R; ++j) sum_e_cv2[j] = sum_e_cv2[j] * lambda[j] + w * e_cv[j] * e_cv[j];
  }
  if (f.n_data[0] > 2.0 * n) f.trustworthy = true;
  return out;
}

/// Mean, variance and beta0 update; returns y - beta0 and writes x - mean_x into xmz.
template <int Nc>
double update_means(Field& f, const Eigen::VectorXd& xn, double yn, double w, Eigen::VectorXd& xmz) {
  const int n = Nc > 0 ? Nc : static_cast<int>(xn.size());
  const double swl = f.sum_w[0] * f.lambda[0];
  const double inv = 1.0 / (swl + w);
  for (int i = 0; i < n; ++i) {
    const double mx = f.mean_x[i] = (swl * f.mean_x[i] + w * xn[i]) * inv;
    const double d = xmz[i] = xn[i] - mx;
    f.var_x[i] = (swl * f.var_x[i] + w * d * d) * inv;
  }
  f.beta0 = (swl * f.beta0 + w * yn) * inv;
  return yn - f.beta0;
}

}  // namespace alm::lwpr::detail
