// Incremental partial least squares of one receptive field (Vijayakumar, D'Souza & Schaal 2005,
// Table 3 "Incremental locally weighted PLS"), with the reference library's safeguards.
#include "state.hpp"

#include <cmath>

namespace alm::lwpr::detail {

RegressionResult update_regression(Field& f, const Eigen::VectorXd& xmz, double ymz, double w,
                                   Workspace& ws) {
  const int n = static_cast<int>(xmz.size());
  const int R = f.n_reg;
  auto& xres = ws.xres;  // (N x R): x_0 = x - mean_x, x_{j+1} = x_j - p_j s_j
  auto& yres = ws.yres;
  auto& e_cv = ws.e_cv;
  auto& ytarget = ws.ytarget;

  // Projections with the statistics before this sample: leave-one-out residuals.
  xres.col(0) = xmz;
  for (int j = 0; j < R - 1; ++j) {
    f.s[j] = f.U.col(j).dot(xres.col(j));
    xres.col(j + 1) = xres.col(j) - f.P.col(j) * f.s[j];
  }
  f.s[R - 1] = f.U.col(R - 1).dot(xres.col(R - 1));

  yres[0] = f.beta[0] * f.s[0];
  for (int j = 1; j < R; ++j) yres[j] = f.beta[j] * f.s[j] + yres[j - 1];
  for (int j = 0; j < R; ++j) {
    f.sum_w[j] = f.sum_w[j] * f.lambda[j] + w;
    e_cv[j] = ymz - yres[j];
  }
  ytarget[0] = ymz;
  for (int j = 0; j < R - 1; ++j) ytarget[j + 1] = e_cv[j];

  double ws2_SSs2 = 0.0;
  for (int j = 0; j < R; ++j) {
    const double lambda = f.lambda[j];
    const double lambda_slow = 0.9 + 0.1 * lambda;  // projection directions forget more slowly
    const double wsj = w * f.s[j];
    auto sxy = f.SXresYres.col(j);
    sxy = sxy * lambda_slow + (w * ytarget[j]) * xres.col(j);
    const double norm2 = sxy.squaredNorm();
    if (norm2 > 1e-24) f.U.col(j) = sxy / std::sqrt(norm2);  // numerical safety

    f.SSs2[j] = lambda * f.SSs2[j] + f.s[j] * wsj;
    f.SSYres[j] = lambda * f.SSYres[j] + ytarget[j] * wsj;
    f.SSXres.col(j) = lambda * f.SSXres.col(j) + wsj * xres.col(j);
    const double inv = 1.0 / f.SSs2[j];
    f.beta[j] = f.SSYres[j] * inv;
    f.P.col(j) = f.SSXres.col(j) * inv;
    ws2_SSs2 += wsj * wsj * inv;
  }
  f.SSp = f.lambda[R - 1] * f.SSp + ws2_SSs2;

  // Projections with the updated statistics.
  auto& xu = ws.xu;
  xu = xmz;
  for (int j = 0; j < R - 1; ++j) {
    f.s[j] = f.U.col(j).dot(xu);
    xu -= f.P.col(j) * f.s[j];
  }
  f.s[R - 1] = f.U.col(R - 1).dot(xu);

  // The newest projection only counts once it has seen more than 2N samples.
  RegressionResult out{};
  double ypred = 0.0;
  if (f.n_data[R - 1] > 2.0 * n) {
    for (int j = 0; j < R; ++j) ypred += f.beta[j] * f.s[j];
    out.e_cv = e_cv[R - 1];
  } else {
    for (int j = 0; j < R - 1; ++j) ypred += f.beta[j] * f.s[j];
    out.e_cv = R >= 2 ? e_cv[R - 2] : ymz;  // with no trusted projection the CV residual is y
  }
  out.e = ymz - ypred;

  if (f.n_data[0] * (1.0 - f.lambda[0]) > 0.1) {
    f.sum_e2 = f.sum_e2 * f.lambda[R - 1] + w * out.e * out.e;
    for (int j = 0; j < R; ++j) f.sum_e_cv2[j] = f.sum_e_cv2[j] * f.lambda[j] + w * e_cv[j] * e_cv[j];
  }
  if (f.n_data[0] > 2.0 * n) f.trustworthy = true;
  return out;
}

}  // namespace alm::lwpr::detail
