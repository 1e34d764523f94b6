// A receptive field's life: creation, mean statistics, PLS projections added, derived caches.
#include "state.hpp"

#include <cmath>

namespace alm::lwpr::detail {

namespace {

// Resizes the R-shaped members to r projections; new entries are zero.
void resize_projections(Field& f, int n_in, int r) {
  const int old = f.n_reg;
  auto grow_v = [&](Eigen::VectorXd& v) {
    v.conservativeResize(r);
    if (r > old) v.tail(r - old).setZero();
  };
  auto grow_m = [&](Eigen::MatrixXd& m) {
    m.conservativeResize(n_in, r);
    if (r > old) m.rightCols(r - old).setZero();
  };
  grow_m(f.SXresYres);
  grow_m(f.SSXres);
  grow_m(f.U);
  grow_m(f.P);
  for (auto* v : {&f.beta, &f.SSs2, &f.SSYres, &f.H, &f.r, &f.sum_w, &f.sum_e_cv2, &f.n_data, &f.lambda, &f.s}) {
    grow_v(*v);
  }
  if (f.lin_beta.size() > 0) grow_v(f.lin_beta);  // linear_residual's
  f.n_reg = r;
}

}  // namespace

Field make_field(const Model::State& m, const Field* tmpl, const Eigen::VectorXd& xc, double y) {
  const Params& p = m.params;
  const int n = p.n_in;
  Field f;
  const int n_reg = tmpl ? tmpl->n_reg : (n > 1 ? 2 : 1);
  if (tmpl) {
    f.D = tmpl->D;
    f.M = tmpl->M;
    f.alpha = tmpl->alpha;
    f.beta0 = tmpl->beta0;
  } else {
    f.D = p.init_D;
    f.M = m.init_M;
    f.alpha = p.init_alpha;
    f.beta0 = y;
  }
  f.h = Eigen::MatrixXd::Zero(n, n);
  f.b = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) f.b(i, j) = std::log(f.alpha(i, j) + 1e-10);
  f.c = xc;
  f.prior_w = p.conf_prior;
  f.mean_x = Eigen::VectorXd::Zero(n);
  f.var_x = Eigen::VectorXd::Zero(n);
  resize_projections(f, n, n_reg);
  for (int i = 0; i < n_reg; ++i) {
    f.SSs2[i] = p.init_S2;
    f.U(i, i) = 1.0;
    f.P(i, i) = 1.0;
    f.sum_w[i] = 1e-10;
    f.n_data[i] = 1e-10;
    f.lambda[i] = p.init_lambda;
  }
  return f;
}

void maybe_add_projection(const Params& p, Field& f) {
  const int R = f.n_reg;
  if (R >= p.n_in) return;  // already at full complexity
  const double mse_R = f.sum_e_cv2[R - 1] / f.sum_w[R - 1] + 1e-10;
  const double mse_R1 = f.sum_e_cv2[R - 2] / f.sum_w[R - 2] + 1e-10;
  if (mse_R < p.add_threshold * mse_R1 && f.n_data[R - 1] > 0.99 * f.n_data[0] && f.n_data[R - 1] * (1.0 - f.lambda[R - 1]) > 0.5) {
    resize_projections(f, p.n_in, R + 1);
    f.SSs2[R] = p.init_S2;
    f.U(R, R) = 1.0;
    f.P(R, R) = 1.0;
    f.sum_w[R] = 1e-10;
    f.lambda[R] = p.init_lambda;
    f.SSp = 0.0;
  }
}

double q_limit(Kernel k, double cutoff) {
  if (cutoff <= 0) return INFINITY;
  if (k == Kernel::gaussian) return -2.0 * std::log(cutoff);
  if (cutoff >= 1) return 0;
  return 4.0 * (1.0 - std::sqrt(cutoff));
}

void rebuild_geometry(Model::State& m) {
  for (auto& o : m.outputs) {
    o.geo.reset(m.params.n_in, m.params.diag_only);
    for (std::size_t k = 0; k < o.fields.size(); ++k) o.geo.set(k, o.fields[k].c, o.fields[k].D);
    o.geo.maybe_choose_screen(o.fields.size(), q_limit(m.params.kernel, 0.001));
  }
}

}  // namespace alm::lwpr::detail
