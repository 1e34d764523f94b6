// Incremental partial least squares of one receptive field (Vijayakumar, D'Souza & Schaal 2005,
// Table 3 "Incremental locally weighted PLS"), with the reference library's safeguards.
//
// Written with plain loops over columns: N and R are small, and Eigen's dynamic-size
// expressions cost more in set-up than in arithmetic at these sizes.
#include "state.hpp"

#include <cmath>

namespace alm::lwpr::detail {

namespace {

inline double dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

RegressionResult update_regression(Field& f, const Eigen::VectorXd& xmz_v, double ymz, double w,
                                   Workspace& ws) {
  const int n = static_cast<int>(xmz_v.size());
  const int R = f.n_reg;
  const double* xmz = xmz_v.data();
  double* xres = ws.xres.data();  // (N x R): x_0 = x - mean_x, x_{j+1} = x_j - p_j s_j
  double* yres = ws.yres.data();
  double* e_cv = ws.e_cv.data();
  double* ytarget = ws.ytarget.data();
  double* s = f.s.data();
  double* U = f.U.data();
  double* P = f.P.data();
  double* beta = f.beta.data();
  double* lambda = f.lambda.data();

  // Projections with the statistics before this sample: leave-one-out residuals.
  for (int i = 0; i < n; ++i) xres[i] = xmz[i];
  for (int j = 0; j < R - 1; ++j) {
    const double* xj = xres + j * n;
    double* xj1 = xres + (j + 1) * n;
    const double* pj = P + j * n;
    const double sj = s[j] = dot(U + j * n, xj, n);
    for (int i = 0; i < n; ++i) xj1[i] = xj[i] - pj[i] * sj;
  }
  s[R - 1] = dot(U + (R - 1) * n, xres + (R - 1) * n, n);

  yres[0] = beta[0] * s[0];
  for (int j = 1; j < R; ++j) yres[j] = beta[j] * s[j] + yres[j - 1];
  for (int j = 0; j < R; ++j) {
    f.sum_w[j] = f.sum_w[j] * lambda[j] + w;
    e_cv[j] = ymz - yres[j];
  }
  ytarget[0] = ymz;
  for (int j = 0; j < R - 1; ++j) ytarget[j + 1] = e_cv[j];

  double ws2_SSs2 = 0.0;
  for (int j = 0; j < R; ++j) {
    const double lam = lambda[j];
    const double lambda_slow = 0.9 + 0.1 * lam;  // projection directions forget more slowly
    const double wsj = w * s[j];
    const double wyt = w * ytarget[j];
    const double* xj = xres + j * n;
    double* sxy = f.SXresYres.data() + j * n;
    double* sxx = f.SSXres.data() + j * n;
    double* uj = U + j * n;
    double* pj = P + j * n;
    double norm2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double v = sxy[i] = sxy[i] * lambda_slow + wyt * xj[i];
      norm2 += v * v;
    }
    if (norm2 > 1e-24) {  // numerical safety
      const double inv_norm = 1.0 / std::sqrt(norm2);
      for (int i = 0; i < n; ++i) uj[i] = inv_norm * sxy[i];
    }
    f.SSs2[j] = lam * f.SSs2[j] + s[j] * wsj;
    f.SSYres[j] = lam * f.SSYres[j] + ytarget[j] * wsj;
    const double inv = 1.0 / f.SSs2[j];
    beta[j] = f.SSYres[j] * inv;
    for (int i = 0; i < n; ++i) {
      sxx[i] = lam * sxx[i] + wsj * xj[i];
      pj[i] = sxx[i] * inv;
    }
    ws2_SSs2 += wsj * wsj * inv;
  }
  f.SSp = lambda[R - 1] * f.SSp + ws2_SSs2;

  // Projections with the updated statistics.
  double* xu = ws.xu.data();
  for (int i = 0; i < n; ++i) xu[i] = xmz[i];
  for (int j = 0; j < R - 1; ++j) {
    const double sj = s[j] = dot(U + j * n, xu, n);
    const double* pj = P + j * n;
    for (int i = 0; i < n; ++i) xu[i] -= pj[i] * sj;
  }
  s[R - 1] = dot(U + (R - 1) * n, xu, n);

  // The newest projection only counts once it has seen more than 2N samples.
  RegressionResult out{};
  double ypred = 0.0;
  if (f.n_data[R - 1] > 2.0 * n) {
    for (int j = 0; j < R; ++j) ypred += beta[j] * s[j];
    out.e_cv = e_cv[R - 1];
  } else {
    for (int j = 0; j < R - 1; ++j) ypred += beta[j] * s[j];
    out.e_cv = R >= 2 ? e_cv[R - 2] : ymz;  // with no trusted projection the CV residual is y
  }
  out.e = ymz - ypred;

  if (f.n_data[0] * (1.0 - lambda[0]) > 0.1) {
    f.sum_e2 = f.sum_e2 * lambda[R - 1] + w * out.e * out.e;
    for (int j = 0; j < R; ++j) f.sum_e_cv2[j] = f.sum_e_cv2[j] * lambda[j] + w * e_cv[j] * e_cv[j];
  }
  if (f.n_data[0] > 2.0 * n) f.trustworthy = true;
  return out;
}

}  // namespace alm::lwpr::detail
