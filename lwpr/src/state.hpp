// Learned state of an LWPR model: receptive fields per output, model statistics, and the
// caches that keep prediction cheap. Private to the library.
//
// Shapes: N = n_in, R = number of PLS projections of a field, K = number of fields of an
// output. Matrices are column-major (Eigen's default), as in the reference library.
#pragma once

#include "alm/lwpr.hpp"
#include "geometry.hpp"
#include "linear_prior.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace alm::lwpr::detail {

/// One receptive field: a local linear model fitted by incremental PLS (Vijayakumar et al.
/// 2005, Table 1 and Table 3), with its own adaptive distance metric.
struct Field {
  int n_reg = 0;             ///< R
  bool trustworthy = false;  ///< seen more than 2N samples (n_data(0) > 2N)
  double w = 0;              ///< activation when last updated, at sample w_at (files store it as the
                             ///< activation of the last update: w if w_at is the last sample, else 0)
  std::int64_t w_at = -1;    ///< Model::State::n_data when w was set
  double sum_e2 = 0;         ///< forgetting-weighted sum of w e^2 (e: error after the update)
  double beta0 = 0;          ///< weighted mean of the (normalised) output
  double SSp = 0;            ///< sufficient statistic of the confidence bound, sum of w^2 s'S^-1 s
  double err_s2 = 0;         ///< E_k: sum of w r^2 over the model's residuals r = y - y_before at the
                             ///< samples this field learned, forgetting conf_lambda (normalised units)
  double err_w = 0;          ///< W_k: sum of w over the same samples, same forgetting
  double prior_w = 0;        ///< weight left of the prior on the error variance: conf_prior, forgotten
                             ///< like E_k and W_k (conf_prior conf_lambda^n after n residuals)
  double lin0 = 0;           ///< linear_residual: weighted mean, like beta0, of the linear prior's
                             ///< (normalised) prediction y_lin(x) as it stood at each sample learned
                             ///< (linear_residual.hpp)

  // What a prediction reads comes first, so that it shares the field's first cache lines.
  Eigen::VectorXd mean_x;     ///< (N) weighted mean of the inputs
  Eigen::MatrixXd U;          ///< (N x R) PLS projection directions (unit columns)
  Eigen::MatrixXd P;          ///< (N x R) PLS input reductions
  Eigen::VectorXd beta;       ///< (R) PLS regression coefficients
  Eigen::VectorXd SSs2;       ///< (R) sum of w s^2
  Eigen::VectorXd n_data;     ///< (R) forgetting-weighted number of samples
  Eigen::VectorXd sum_w;      ///< (R) forgetting-weighted sum of activations
  Eigen::VectorXd sum_e_cv2;  ///< (R) forgetting-weighted sum of w e_cv^2 (leave-one-out errors)
  Eigen::VectorXd lin_beta;   ///< (R; empty without linear_residual) PLS regression coefficients,
                              ///< like beta, of the linear prior's prediction at each sample learned

  Eigen::MatrixXd D;       ///< (N x N) distance metric, D = M^T M
  Eigen::MatrixXd M;       ///< (N x N) upper-triangular Cholesky factor of D
  Eigen::MatrixXd alpha;   ///< (N x N) learning rates of M (upper triangle)
  Eigen::MatrixXd h;       ///< (N x N) IDBD memory traces (upper triangle)
  Eigen::MatrixXd b;       ///< (N x N) IDBD log learning rates, alpha = exp(b)
  Eigen::VectorXd c;       ///< (N) centre (normalised input units)
  Eigen::VectorXd var_x;   ///< (N) weighted variance of the inputs
  Eigen::MatrixXd SXresYres;  ///< (N x R) sufficient statistics of the projection directions U
  Eigen::MatrixXd SSXres;     ///< (N x R) sufficient statistics of the input reductions P
  Eigen::VectorXd SSYres;     ///< (R) sum of w s yres
  Eigen::VectorXd H;          ///< (R) sufficient statistics of the metric gradient
  Eigen::VectorXd r;          ///< (R) sufficient statistics of the metric gradient
  Eigen::VectorXd lambda;     ///< (R) forgetting factors
  Eigen::VectorXd s;          ///< (R) projections of the last sample

  /// Projections used to predict: the newest is left out until it has seen more than 2N samples.
  int n_pred(int n_in) const { return n_reg > 1 && n_data[n_reg - 1] <= 2.0 * n_in ? n_reg - 1 : n_reg; }

  /// The field's prediction at the normalised input xn: y_k = beta0 + sum_r beta_r s_r with the
  /// PLS projections s_r = u_r^T x_r, x_0 = xn - mean_x, x_{r+1} = x_r - p_r s_r, over the
  /// predicting projections. Also sS2 = sum_r s_r^2 / SSs2_r, and the s_r into s (may be null).
  /// xu: scratch (N).
  struct Local {
    double y, sS2;
    int R;
  };
  Local predict_local(const double* xn, int n, double* xu, double* s) const {
    const int R = n_pred(n);
    for (int i = 0; i < n; ++i) xu[i] = xn[i] - mean_x[i];
    Local l{beta0, 0.0, R};
    project(0, n, xu, s, l);
    return l;
  }

  /// Projections r0, ..., l.R - 1 of predict_local, from the residual x_r0 in xu, into l.y and
  /// l.sS2 (and the s_r into s, if not null).
  void project(int r0, int n, double* xu, double* s, Local& l) const {
    const int R = l.R;
    double y = l.y, sS2 = l.sS2;  // in registers: xu's stores cannot touch them
    for (int r = r0; r < R; ++r) {
      const double* u = U.col(r).data();
      const double* pr = P.col(r).data();
      double sr = 0.0;
      for (int i = 0; i < n; ++i) sr += u[i] * xu[i];
      if (r + 1 < R)
        for (int i = 0; i < n; ++i) xu[i] -= pr[i] * sr;
      if (s) s[r] = sr;
      y += beta[r] * sr;
      sS2 += sr * sr / SSs2[r];
    }
    l.y = y, l.sS2 = sS2;
  }

  /// predict_local of two fields at once, a's into la and b's into lb (no projections kept): each
  /// field's arithmetic in the same order as predict_local's, so bit for bit the same results, with
  /// the two fields' chains of dependent additions interleaved so that they overlap. xa, xb:
  /// scratch (N) each.
  static void predict_local_pair(const Field& a, const Field& b, const double* xn, int n, double* xa, double* xb, Local& la, Local& lb) {
    la = {a.beta0, 0.0, a.n_pred(n)};
    lb = {b.beta0, 0.0, b.n_pred(n)};
    const int Ra = la.R, Rb = lb.R;
    for (int i = 0; i < n; ++i) xa[i] = xn[i] - a.mean_x[i], xb[i] = xn[i] - b.mean_x[i];
    const int both = std::min(Ra, Rb);
    for (int r = 0; r < both; ++r) {
      const double *ua = a.U.col(r).data(), *ub = b.U.col(r).data();
      double sa = 0.0, sb = 0.0;
      for (int i = 0; i < n; ++i) sa += ua[i] * xa[i], sb += ub[i] * xb[i];
      const double *pa = a.P.col(r).data(), *pb = b.P.col(r).data();
      if (r + 1 < Ra)
        for (int i = 0; i < n; ++i) xa[i] -= pa[i] * sa;
      if (r + 1 < Rb)
        for (int i = 0; i < n; ++i) xb[i] -= pb[i] * sb;
      la.y += a.beta[r] * sa, lb.y += b.beta[r] * sb;
      la.sS2 += sa * sa / a.SSs2[r], lb.sS2 += sb * sb / b.SSs2[r];
    }
    // the longer one's remaining projections, one field at a time
    a.project(both, n, xa, nullptr, la);
    b.project(both, n, xb, nullptr, lb);
  }

  /// After predict_local(xn, n, xu, s) over R projections, x_R = x_{R-1} - p_{R-1} s_{R-1} into xu:
  /// the part of x that the predicting projections leave unexplained. Returns |x_R|^2.
  double deflate_last(int n, int R, double* xu, const double* s) const {
    const double* pr = P.col(R - 1).data();
    double q = 0.0;
    for (int i = 0; i < n; ++i) {
      xu[i] -= pr[i] * s[R - 1];
      q += xu[i] * xu[i];
    }
    return q;
  }

  /// V_k, the mean of |x_R|^2 over the field's samples: the inputs' weighted variance less what
  /// the R predicting projections carry (PLS: Var x = sum_r p_r p_r^T Var s_r + Var x_R).
  double unexplained_variance(int R) const {
    double v = var_x.sum();
    for (int r = 0; r < R; ++r) v -= P.col(r).squaredNorm() * SSs2[r] / sum_w[r];
    return std::max(v, 0.0);
  }

  /// tau_k^2, the mean squared slope of the R predicting projections (normalised units).
  double mean_slope_sq(int R) const {
    double b = 0.0;
    for (int r = 0; r < R; ++r) b += beta[r] * beta[r];
    return b / R;
  }

  /// Gamma = sum_e_cv2 / (sum_w - SSp) of the last predicting projection, so that the field's
  /// predictive variance is sigma_k^2 = Gamma (1 + w sS2) (the reference library's sigma_k).
  double cv_variance(int R) const { return sum_e_cv2[R - 1] / (sum_w[R - 1] - SSp); }

  /// The calibrated bound's Gamma = t^2 s_k^2 with s_k^2 = (p_k s_0^2 + E_k) / (p_k + W_k),
  /// p_k = prior_w, and t the factor that turns the scale of a Student-t with p_k + W_k degrees
  /// of freedom into the half-width of its central 68.3 % interval (docs/confidence.md).
  double calibrated_variance(double s0_sq) const {
    const double u = 1.0 / (prior_w + err_w);
    const double t = 1.0 + u * (0.5 + u * (0.25 + 0.0625 * u));  // Cornish-Fisher, z = 1
    return t * t * (prior_w * s0_sq + err_s2) * u;
  }
};

/// Cache hints for the memory Field::predict_local reads: the field itself, then (once that has
/// arrived) the arrays its members point to.
inline void prefetch_lines(const void* p, std::size_t bytes) {
  const char* c = static_cast<const char*>(p);
  for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(c + b);
}
inline void prefetch_struct(const Field& f) {
  // the members up to D: those a prediction reads
  prefetch_lines(&f, static_cast<std::size_t>(reinterpret_cast<const char*>(&f.D) - reinterpret_cast<const char*>(&f)));
}
inline void prefetch_prediction(const Field& f, int n) {
  const auto N = static_cast<std::size_t>(n), R = static_cast<std::size_t>(f.n_reg);
  prefetch_lines(f.mean_x.data(), 8 * N);
  prefetch_lines(f.U.data(), 8 * N * R);
  prefetch_lines(f.P.data(), 8 * N * R);
  prefetch_lines(f.beta.data(), 8 * R);
  prefetch_lines(f.SSs2.data(), 8 * R);
  prefetch_lines(f.n_data.data(), 8 * R);
}

/// The fields of one output dimension, with a copy of their centres and metrics laid out for
/// the distance pass over all fields (geo.set(k, ...) after any change of field k's c or D).
struct Output {
  std::vector<Field> fields;
  int n_pruned = 0;
  double kappa = 1;  ///< the online scale of the calibrated bound, in [1/1000, 1000]
  Geometry geo;
};

/// Room for a copy of what one update may change in a field (guard.hpp).
struct FieldSnapshot {
  std::vector<double> buf;  ///< sized for N at construction
  bool trustworthy = false;
};

/// Scratch for update(); sized once at construction (N) and grown with K.
struct Workspace {
  Eigen::VectorXd xn, yn;                          ///< (N), (M) normalised sample
  Eigen::VectorXd xmz;                             ///< (N) x - mean_x
  Eigen::MatrixXd xres;                            ///< (N x N) PLS input residuals
  Eigen::VectorXd xu;                              ///< (N)
  Eigen::VectorXd dx;                              ///< (N) x - c
  Eigen::VectorXd yres, ytarget, e_cv, Ps, Pse;    ///< (N) per projection
  Eigen::MatrixXd dwdM, dJ2dM, ddwdMdM, ddJ2dMdM;  ///< (N x N) metric derivatives
  std::vector<double> q;                           ///< (K) squared Mahalanobis distances of the candidates
  std::vector<std::uint32_t> cand;                 ///< (K) the candidates (Geometry::candidates)
  std::vector<double> partial;                     ///< (K) scratch of Geometry::candidates
  std::vector<int> learned;                        ///< (<= K) fields that learned the sample
  std::vector<double> learned_w;                   ///< their activations
  FieldSnapshot snapshot;                          ///< the field being updated, as it was (guard.hpp)
  Eigen::VectorXd lin_g, lin_gm, lin_e;            ///< (N+1), (N+1), (2 M) scratch of the linear prior's update
  Eigen::VectorXd lin_y;                           ///< (M) linear_residual: y_lin(x) before the update
  Eigen::VectorXd lin_s;                           ///< (N) linear_residual: a field's correction's scratch
  Eigen::VectorXd s_before;                        ///< (N) linear_residual: a field's projections before its update
};

}  // namespace alm::lwpr::detail

namespace alm::lwpr {

struct Model::State {
  Params params;
  Eigen::MatrixXd init_M;  ///< (N x N) upper Cholesky factor of init_D
  std::string name;
  std::int64_t n_data = 0;              ///< samples learned
  Eigen::VectorXd mean_x;               ///< (N) mean of all inputs (caller units)
  Eigen::VectorXd var_x;                ///< (N) variance of all inputs
  Eigen::VectorXd mean_y;               ///< (M) mean of all outputs (caller units)
  Eigen::VectorXd var_y;                ///< (M) variance of all outputs
  std::int64_t rejected_updates = 0;    ///< see Diagnostics
  std::vector<detail::Output> outputs;  ///< (M)
  detail::LinearPrior lin;              ///< on while conf_extrapolation > 0 and N <= 64 (linear_prior.hpp)
  detail::Workspace ws;
  double kappa_up = 1, kappa_down = 1;  ///< exp(eta (1 - 0.3173)), exp(-eta 0.3173): kappa's steps
  double q_rank = 0;                    ///< beyond it a field is activated at most 0.1 w_gen and w_prune
  bool predicts_only = false;           ///< made by copy_for_prediction: what only learning reads is absent

  explicit State(const Params& p);
  /// Recomputes what follows from the parameters (kappa's steps); after any change of them.
  void derive();
  /// Starts the linear prior afresh where conf_extrapolation > 0 (and N <= 64), drops it where not.
  void reset_linear_prior();
};

}  // namespace alm::lwpr

namespace alm::lwpr::detail {

/// A new field centred at xc (normalised), copying shape and learning rates from a template
/// field when given (reference: lwpr_aux_init_rf).
Field make_field(const Model::State& m, const Field* tmpl, const Eigen::VectorXd& xc, double y);

/// Appends PLS projection R+1 if the CV error improved enough (Vijayakumar 2005, sec. 3.3).
void maybe_add_projection(const Params& p, Field& f);

struct RegressionResult {
  double e_cv;         ///< leave-one-out error of the (trusted) projections, before the update
  double e;            ///< error after the update
  double yres_before;  ///< sum_r beta_r s_r over the predicting projections, before the update
  double sS2_before;   ///< sum_r s_r^2 / SSs2_r over them, before the update, with x - mean_x new
  bool sxy_finite;     ///< every |SXresYres_r|^2 is finite (so is every entry; guard.hpp)
};
// update_means and update_regression: regression.hpp; update_distance_metric:
// distance_metric.hpp (templates on the input dimension).

/// Kernel value and its first two derivatives with respect to q = dx^T D dx.
struct KernelValue {
  double w, dwdq, ddwdqdq;
};
inline KernelValue kernel(Kernel k, double q) {
  if (k == Kernel::gaussian) {
    const double w = std::exp(-0.5 * q);
    return {w, -0.5 * w, 0.25 * w};
  }
  const double a = 1.0 - 0.25 * q;
  if (a < 0) return {0, 0, 0};
  return {a * a, -0.5 * a, 0.125};
}
/// Largest q with kernel(q) > cutoff (activations at or below the cutoff are ignored).
double q_limit(Kernel k, double cutoff);

/// Rebuilds the geometry of every output from its fields (after a load or a change of diag_only).
void rebuild_geometry(Model::State& m);

/// Calls f(std::integral_constant<int, N>) for small N, else f(std::integral_constant<int, 0>),
/// so that kernels written for a compile-time N serve every model.
template <class F>
decltype(auto) with_dimension(int n, F&& f) {
  switch (n) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 6:  // a two-joint arm's (q, qd, qdd)
      return f(std::integral_constant<int, 6>{});
    default:
      return f(std::integral_constant<int, 0>{});
  }
}

}  // namespace alm::lwpr::detail
