// The stored fields of a model and of a receptive field, named as in the reference library's
// XML format (doc/lwpr_xml.dtd, written by lwpr_write_xml). Both file formats walk these lists,
// so a field is added in one place.
//
// A visitor provides:
//   integer(name, std::int64_t&)   flag(name, bool&)   scalar(name, double&)
//   vector(name, Eigen::VectorXd&, length)   matrix(name, Eigen::MatrixXd&, rows, cols)
#pragma once

#include "state.hpp"

namespace alm::lwpr::detail {

template <class V>
void visit_model_fields(Model::State& m, V&& v) {
  Params& p = m.params;
  const int n = p.n_in;
  v.integer("n_data", m.n_data);
  v.vector("mean_x", m.mean_x, n);
  v.vector("var_x", m.var_x, n);
  v.flag("diag_only", p.diag_only);
  v.flag("update_D", p.update_D);
  v.flag("meta", p.meta);
  v.scalar("meta_rate", p.meta_rate);
  v.scalar("penalty", p.penalty);
  v.matrix("init_alpha", p.init_alpha, n, n);
  v.vector("norm_in", p.norm_in, n);
  v.vector("norm_out", p.norm_out, p.n_out);
  v.matrix("init_D", p.init_D, n, n);
  v.matrix("init_M", m.init_M, n, n);
  v.scalar("w_gen", p.w_gen);
  v.scalar("w_prune", p.w_prune);
  v.scalar("init_lambda", p.init_lambda);
  v.scalar("final_lambda", p.final_lambda);
  v.scalar("tau_lambda", p.tau_lambda);
  v.scalar("init_S2", p.init_S2);
  v.scalar("add_threshold", p.add_threshold);
}

/// `w` stands in for the field's activation at the last update (see Field::w).
template <class V>
void visit_field_fields(Field& f, int n, double& w, V&& v) {
  const int R = f.n_reg;
  v.matrix("D", f.D, n, n);
  v.matrix("M", f.M, n, n);
  v.matrix("alpha", f.alpha, n, n);
  v.scalar("beta0", f.beta0);
  v.vector("beta", f.beta, R);
  v.vector("c", f.c, n);
  v.matrix("SXresYres", f.SXresYres, n, R);
  v.vector("SSs2", f.SSs2, R);
  v.vector("SSYres", f.SSYres, R);
  v.matrix("SSXres", f.SSXres, n, R);
  v.matrix("U", f.U, n, R);
  v.matrix("P", f.P, n, R);
  v.vector("H", f.H, R);
  v.vector("r", f.r, R);
  v.matrix("h", f.h, n, n);
  v.matrix("b", f.b, n, n);
  v.vector("sum_w", f.sum_w, R);
  v.vector("sum_e_cv2", f.sum_e_cv2, R);
  v.scalar("sum_e2", f.sum_e2);
  v.scalar("SSp", f.SSp);
  v.vector("n_data", f.n_data, R);
  v.flag("trustworthy", f.trustworthy);
  v.vector("lambda", f.lambda, R);
  v.vector("mean_x", f.mean_x, n);
  v.vector("var_x", f.var_x, n);
  v.scalar("w", w);
  v.vector("s", f.s, R);
}

/// What ALM's own format stores beyond the reference's fields (version 2 on): the calibrated
/// bound's parameters and output statistics, and the diagnostics. Per output: kappa; per
/// field: visit_alm_field_fields.
template <class V>
void visit_alm_model_fields(Model::State& m, V&& v) {
  Params& p = m.params;
  v.scalar("conf_prior", p.conf_prior);
  v.scalar("conf_lambda", p.conf_lambda);
  v.scalar("conf_rate", p.conf_rate);
  v.vector("mean_y", m.mean_y, p.n_out);
  v.vector("var_y", m.var_y, p.n_out);
  v.integer("rejected_updates", m.rejected_updates);
}

/// The extrapolation term's linear prior (version 4 on, where it is on: conf_extrapolation > 0
/// and N <= 64; linear_prior.hpp).
template <class V>
void visit_linear_prior(Model::State& m, V&& v, bool two_ridges = true) {
  LinearPrior& l = m.lin;
  const int n1 = static_cast<int>(l.P.rows()), M = m.params.n_out;
  v.integer("linear_n", l.n);
  v.matrix("linear_P", l.P, n1, n1);
  if (two_ridges) v.matrix("linear_Pm", l.Pm, n1, n1);  // format 8 on
  v.matrix("linear_W", l.W, n1, M);
  if (two_ridges) v.matrix("linear_Ww", l.Ww, n1, M);  // format 8 on
  v.vector("linear_sse", l.sse, M);
}

template <class V>
void visit_alm_field_fields(Field& f, V&& v) {
  v.scalar("err_s2", f.err_s2);
  v.scalar("err_w", f.err_w);
  v.scalar("prior_w", f.prior_w);
}

/// linear_residual's per field (version 7 on, where it is on): the prior's own prediction as the
/// field's second output (linear_residual.hpp).
template <class V>
void visit_residual_field_fields(Field& f, V&& v) {
  v.scalar("lin0", f.lin0);
  v.vector("lin_beta", f.lin_beta, f.n_reg);
}

/// For a model read from a file without them (the reference's XML, ALM format 1): estimates the
/// calibrated bound's statistics from the reference's (docs/confidence.md, "Files").
void estimate_calibration(Model::State& m);

/// The activation of field f at the last update, as the files store it.
inline double last_activation(const Field& f, std::int64_t n_data) { return f.w_at == n_data ? f.w : 0.0; }

/// Refuses, before anything is allocated, a file too small for the sizes it declares: a model of
/// N inputs and M outputs stores at least 3 N x N matrices (init_alpha, init_D, init_M) and 2 M
/// numbers, and every number takes at least two bytes (a digit and a separator). A 57-byte file
/// declaring n_in 10000 would otherwise cost two 10000 x 10000 factorisations before failing.
void check_declared_size(const std::string& where, std::size_t file_bytes, int n_in, int n_out);

/// A field with every member sized for R projections and zeroed, ready to be read into.
Field blank_field(int n_in, int n_reg);

/// Checks a model that was just read (parameters, shapes, finite values, diag_only metrics)
/// and rebuilds the caches. `where` names the file in messages.
void finish_load(Model::State& m, const std::string& where);

/// Writes `text` to `path` through a temporary file and a rename.
void write_atomically(const std::string& path, const std::string& text);

/// The whole content of a file; throws Error naming it if it cannot be read.
std::string read_file(const std::string& path);

}  // namespace alm::lwpr::detail
