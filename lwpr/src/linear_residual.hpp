// linear_residual's fields on a prior that moves (docs/confidence.md, "Extrapolation"): the
// correction that turns a field's residual about the prior as it stood at its samples into one
// about the prior as it stands, and what the update, predict, the Jacobian and the files need of
// it.
#pragma once

#include "state.hpp"

#include <cmath>

namespace alm::lwpr::detail {

// w^T p_r: the prior's slopes (output d, caller units) along the field's input reduction p_r.
inline double prior_along(const Model::State& m, const Field& f, int d, int r) {
  const double* w = m.lin.W.col(d).data();
  const double* pr = f.P.col(r).data();
  double wp = 0.0;
  for (int i = 0; i < m.params.n_in; ++i) wp += w[i] * pr[i];
  return wp;
}

// linear_residual: a field learns r = y - y_lin(x) with y_lin the linear prior as it stood at
// each of its samples, and the prior moves as it learns (early on, along one movement, by far
// more than the residual it leaves). So each field also regresses, beside its residual and
// through the same PLS projections, the prior's own prediction at its samples: lin0 (as beta0)
// and lin_beta (as beta), a second output of the field that learns y_lin(x) as it stood. The
// field's samples were y = r + y_lin(x) as it stood; about the prior as it stands now, y_lin,
// their residuals are r + (y_lin(x) as it stood) - y_lin(x). The PLS regression of a linear
// function g^T x over the field's projections has the coefficients g^T p_r (beta_r = sum w s_r
// g^T x_{r-1} / SSs2_r with p_r = sum w x_{r-1} s_r / SSs2_r, and what is left of g after r
// projections is g^T x_r), so the field predicts the residual about the prior as it stands as
//   r_k(x) + lin0_k - y_lin(mean_x_k) + sum_r (lin_beta_r - w^T p_r) s_r(x)
// (w: the prior's slopes, normalised) over its predicting projections s_r(x): in the directions
// the field has learned, what the prior's drift did to its samples is taken out; in the others
// the prior as it stands decides. Under a prior that never moved the correction is about 0
// (the directions and lin_beta are learned incrementally, as beta is).
inline double residual_correction(const Model::State& m, const Field& f, int d, const double* s, int R) {
  const double inv_no = 1.0 / m.params.norm_out[d];
  double c = f.lin0 - m.lin.mean(f.mean_x.data(), d) * inv_no;
  for (int r = 0; r < R; ++r) c += (f.lin_beta[r] - prior_along(m, f, d, r) * inv_no) * s[r];
  return c;
}

// The coefficient of s_r in the field's prediction with the correction: beta_r + lin_beta_r -
// w^T p_r (the local slope's, for the Jacobian).
inline double corrected_beta(const Model::State& m, const Field& f, int d, int r) {
  return f.beta[r] + f.lin_beta[r] - prior_along(m, f, d, r) / m.params.norm_out[d];
}

// lin0 and lin_beta of a prior that never moved: the correction's two terms computed as
// residual_correction computes them, so that each is 0 exactly.
inline void residual_as_if_unmoved(Model::State& m) {
  for (int d = 0; d < m.params.n_out; ++d) {
    const double inv_no = 1.0 / m.params.norm_out[d];
    for (Field& f : m.outputs[static_cast<std::size_t>(d)].fields) {
      f.lin0 = m.lin.mean(f.mean_x.data(), d) * inv_no;
      f.lin_beta.resize(f.n_reg);
      for (int r = 0; r < f.n_reg; ++r) f.lin_beta[r] = prior_along(m, f, d, r) * inv_no;
    }
  }
}

// The same before an update, at the normalised input xn (xu, s: scratch of N).
inline double residual_correction_at(const Model::State& m, const Field& f, int d, const double* xn, double* xu, double* s) {
  const int R = f.predict_local(xn, m.params.n_in, xu, s).R;
  return residual_correction(m, f, d, s, R);
}

// The field's second output learns the prior's prediction ln (normalised) at a sample of weight
// w, after the field's own update: lin0 as update_means's beta0 (swl: its forgotten weight
// before), then lin_beta as update_regression's beta (its target after r projections, with the
// coefficients before, times the projection before, s_before, over SSs2 after). Kept only if
// finite; returns whether it was. nb: scratch of R.
inline bool learn_prior_prediction(Field& f, double swl, double w, double ln, const double* s_before, double* nb) {
  const double lin0 = (swl * f.lin0 + w * ln) / (swl + w);
  double res = ln - lin0, all = lin0;
  for (int r = 0; r < f.n_reg; ++r) {
    const double sr = s_before[r], b = f.lin_beta[r];
    nb[r] = b + w * sr * (res - b * sr) / f.SSs2[r];
    res -= b * sr;
    all += nb[r] - nb[r];
  }
  if (!std::isfinite(all)) return false;
  f.lin0 = lin0;
  for (int r = 0; r < f.n_reg; ++r) f.lin_beta[r] = nb[r];
  return true;
}

}  // namespace alm::lwpr::detail
