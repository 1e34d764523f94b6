// The LWPR model: the update loop over receptive fields (creation and pruning included), and
// prediction with confidence bounds and Jacobians (and activations() and novelty(), predict's first
// pass alone, for analysis). One algorithm (Vijayakumar, D'Souza & Schaal
// 2005, Table 3 and the prediction of eq. 4.4) kept in one file to be read as the paper reads; it
// is over 400 lines on purpose. Its parts live beside it: regression.hpp (the local PLS update),
// distance_metric.hpp (the metric's gradient), guard.hpp (the numerical guard).
#include "distance_metric.hpp"
#include "fields.hpp"
#include "guard.hpp"
#include "linear_residual.hpp"
#include "regression.hpp"
#include "state.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

namespace alm::lwpr {

using detail::Field;
using detail::Output;

namespace {

// Thresholds are compared on w itself; this margin only lets the distance pass skip the exp()
// of fields that are certainly below them.
inline double generous(double q) { return q * (1.0 + 1e-9) + 1e-12; }

// The calibrated bound's online scale aims at |r| <= kappa sigma for 68.27 % of the residuals
// (one standard deviation of a Gaussian); kappa stays within [1/1000, 1000].
constexpr double kMissRate = 0.31731050786291415;
constexpr double kMaxKappa = 1000.0;

}  // namespace

Model::State::State(const Params& p) : params(p) {
  const int n = p.n_in;
  init_M = p.init_D.llt().matrixU();
  mean_x = Eigen::VectorXd::Zero(n);
  var_x = Eigen::VectorXd::Zero(n);
  mean_y = Eigen::VectorXd::Zero(p.n_out);
  var_y = Eigen::VectorXd::Zero(p.n_out);
  outputs.resize(static_cast<std::size_t>(p.n_out));
  for (auto& o : outputs) o.geo.reset(n, p.diag_only);
  ws.xn.resize(n);
  ws.yn.resize(p.n_out);
  ws.xmz.resize(n);
  ws.xres.resize(n, n);
  ws.xu.resize(n);
  ws.dx.resize(n);
  for (auto* v : {&ws.yres, &ws.ytarget, &ws.e_cv, &ws.Ps, &ws.Pse}) v->resize(n);
  for (auto* m : {&ws.dwdM, &ws.dJ2dM, &ws.ddwdMdM, &ws.ddJ2dMdM}) m->setZero(n, n);
  ws.lin_g.resize(n + 1);
  ws.lin_gm.resize(n + 1);
  ws.lin_e.resize(2 * p.n_out);
  ws.lin_y.resize(p.n_out);
  ws.lin_s.resize(p.n_in);
  ws.s_before.resize(p.n_in);
  derive();
  reset_linear_prior();
}

void Model::State::reset_linear_prior() {
  if (params.conf_extrapolation > 0.0 && params.confidence_model == ConfidenceModel::calibrated)
    lin.reset(params.n_in, params.n_out);
  else
    lin.clear();
}

void Model::State::derive() {
  kappa_up = std::exp(params.conf_rate * (1.0 - kMissRate));
  kappa_down = std::exp(-params.conf_rate * kMissRate);
  q_rank = generous(std::max(detail::q_limit(params.kernel, 0.1 * params.w_gen), detail::q_limit(params.kernel, params.w_prune)));
}

Model::Model(const Params& params) {
  params.validate();
  s_ = std::make_unique<State>(params);
}
Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

const Params& Model::params() const { return s_->params; }
int Model::n_in() const { return s_->params.n_in; }
int Model::n_out() const { return s_->params.n_out; }
std::int64_t Model::n_data() const { return s_->n_data; }
const std::string& Model::name() const { return s_->name; }
void Model::set_name(std::string name) { s_->name = std::move(name); }

void Model::set_params(const Params& p) {
  p.validate();
  const Params& old = s_->params;
  if (p.n_in != old.n_in || p.n_out != old.n_out) {
    throw Error("lwpr: set_params cannot change dimensions (model is " + std::to_string(old.n_in) + " -> " + std::to_string(old.n_out) + ")");
  }
  if (p.diag_only) {
    for (const auto& o : s_->outputs)
      for (const auto& f : o.fields)
        if (!f.D.isDiagonal(0.0)) throw Error("lwpr: cannot turn diag_only on: fields have full metrics");
  }
  // the linear prior learns in the normalised inputs: it starts afresh when they change, or when
  // the extrapolation term is switched on; it is dropped when the term is switched off
  const bool restart = (p.conf_extrapolation > 0.0) != (old.conf_extrapolation > 0.0) || p.norm_in != old.norm_in ||
                       p.confidence_model != old.confidence_model;
  // with linear_residual the fields learn what the linear prior leaves: neither can change alone
  if ((p.linear_residual || old.linear_residual) && s_->n_data > 0 && (p.linear_residual != old.linear_residual || restart)) {
    throw Error("lwpr: set_params cannot switch linear_residual, or restart its linear prior (norm_in, confidence_model, conf_extrapolation on/off), on a model that has learned " +
                std::to_string(s_->n_data) + " samples: its fields learn " + (old.linear_residual ? "the residual of that prior" : "the outputs themselves"));
  }
  s_->params = p;
  s_->derive();
  if (restart) s_->reset_linear_prior();
  s_->init_M = p.init_D.llt().matrixU();
  detail::rebuild_geometry(*s_);
}

namespace {

void check_vector(const char* what, std::span<const double> v, int expected, bool finite) {
  if (static_cast<int>(v.size()) != expected) {
    throw Error(std::string("lwpr: ") + what + " has " + std::to_string(v.size()) + " entries, expected " + std::to_string(expected));
  }
  if (finite) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        throw Error(std::string("lwpr: ") + what + "[" + std::to_string(i) + "] is not finite (" + std::to_string(v[i]) + ")");
      }
    }
  }
}

// The activation below which a field is ignored: a number in [0, 1).
void check_cutoff(const char* what, double cutoff) {
  if (!(cutoff >= 0.0 && cutoff < 1.0)) {
    throw Error(std::string("lwpr: ") + what + ": cutoff must be in [0, 1) (got " + std::to_string(cutoff) + ")");
  }
}

void check_optional(const char* what, std::span<double> v, std::size_t expected) {
  if (!v.empty() && v.size() != expected) {
    throw Error(std::string("lwpr: ") + what + " has " + std::to_string(v.size()) + " entries, expected " + std::to_string(expected));
  }
}

// A stack buffer for predict's scratch (32 KiB), so that predict never allocates for N <= 2048
// and predict_jacobian for N <= 409.
class Scratch {
 public:
  explicit Scratch(std::size_t n) {
    if (n <= buf_.size()) {
      p_ = buf_.data();
    } else {
      heap_ = std::make_unique<double[]>(n);
      p_ = heap_.get();
    }
  }
  double* data() { return p_; }
  static constexpr std::size_t kOnStack = 4096;

 private:
  std::array<double, kOnStack> buf_;
  std::unique_ptr<double[]> heap_;
  double* p_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// update

namespace {

// What update_output needs to know of linear_residual for output d: on, and ln = y_lin(x) /
// norm_out, the prior's prediction at the sample as it stood before it.
struct ResidualTarget {
  bool on = false;
  int d = 0;
  double ln = 0.0;
};

// One output's part of an update: every field activated above 0.001 learns the sample, then a
// field is created or pruned. Nc: the input dimension if known at compile time (0: run time).
// Returns the prediction for x made before the update (normalised output units).
//
// A field whose update would leave a value that is not finite, or a metric that is not positive
// definite, is put back as it was (guard.cpp) and counted in rejected_updates.
//
// Afterwards the residual r = y - y_before is what the calibrated bound learns from
// (docs/confidence.md): every field that learned the sample adds w r^2 to E_k and w to W_k, and
// the output's online scale kappa moves towards the 68.3 % quantile of |r| / sigma_before.
template <int Nc>
double update_output(Model::State& m, Output& o, double yn, double s0_sq, const ResidualTarget& rt) {
  const Params& p = m.params;
  auto& ws = m.ws;
  const double* xn = ws.xn.data();
  static const double q_gaussian = generous(detail::q_limit(Kernel::gaussian, 0.001));
  static const double q_bisquare = generous(detail::q_limit(Kernel::bisquare, 0.001));
  const double q_update = p.kernel == Kernel::gaussian ? q_gaussian : q_bisquare;
  // Fields beyond q_update do not learn, but the nearest two of all decide creation and
  // pruning: one activated above 0.1 w_gen can be a new field's template, a second one above
  // w_prune is pruned. Every field that could be either is a candidate of the distance pass.
  const double q_rank = std::max(q_update, m.q_rank);
  const std::size_t K = o.fields.size();

  // Distance pass. The two most activated fields decide creation and pruning; when two or
  // more fields are near enough to learn, those two are among them.
  if (ws.q.size() < K) {
    ws.q.resize(K);
    ws.cand.resize(K);
    ws.partial.resize(K);
    ws.learned.resize(K);
    ws.learned_w.resize(K);
  }
  o.geo.maybe_choose_screen(K, q_update);
  const std::size_t n_cand = o.geo.candidates<Nc>(xn, 0, K, q_rank, ws.cand.data(), ws.q.data(), ws.partial.data());
  double q_max = INFINITY, q_sec = INFINITY;
  int ind_max = -1, ind_sec = -1, near = 0;
  auto rank = [&](double q, std::size_t k) {
    if (q < q_sec) {
      if (q < q_max) {
        q_sec = q_max, ind_sec = ind_max;
        q_max = q, ind_max = static_cast<int>(k);
      } else {
        q_sec = q, ind_sec = static_cast<int>(k);
      }
    }
  };

  // The prediction before the update and, for kappa, its calibrated bound (same accumulation
  // as predict()).
  const bool calibrate = p.conf_rate > 0.0;
  double yp = 0.0, sum_w = 0.0, spread = 0.0, sum_wvar = 0.0;
  std::size_t learned = 0;
  for (std::size_t j = 0; j < n_cand; ++j) {
    const double q = ws.q[j];
    if (!(q < q_update)) continue;
    const std::size_t k = ws.cand[j];
    rank(q, k);
    ++near;
    const auto kv = detail::kernel(p.kernel, q);
    if (!(kv.w > 0.001)) continue;
    Field& f = o.fields[k];
    detail::save_snapshot<Nc>(f, p.n_in, p.diag_only, ws.snapshot);
    const bool trusted = f.trustworthy;
    const double beta0_before = f.beta0;
    // linear_residual: the prediction's correction before update_means moves mean_x
    const double corr = rt.on && trusted ? detail::residual_correction_at(m, f, rt.d, xn, ws.xu.data(), ws.lin_s.data()) : 0.0;
    const double swl = f.sum_w[0] * f.lambda[0];
    const double gamma_before = calibrate && trusted ? f.calibrated_variance(s0_sq) : 0.0;
    const double ymz = detail::update_means<Nc>(f, ws.xn, yn, kv.w, ws.xmz);
    const auto err = detail::update_regression<Nc>(f, ws.xmz, ymz, kv.w, ws, calibrate && trusted, rt.on ? ws.s_before.data() : nullptr);
    if (trusted && swl > 0.0) {
      // The prediction before this update, as predict(x, 0.001) gives it. The regression's first
      // pass projected x - mean_new = (x - mean_old) swl / (swl + w) with the old directions,
      // and projections are linear, so the old prediction costs nothing more.
      const double scale = (swl + kv.w) / swl;
      const double yk = beta0_before + err.yres_before * scale + corr;
      sum_w += kv.w;
      const double delta = yk - yp;
      yp += delta * (kv.w / sum_w);
      spread += kv.w * delta * (yk - yp);
      sum_wvar += kv.w * gamma_before * (1.0 + kv.w * err.sS2_before * scale * scale);
    }
    if (p.update_D) {
      o.geo.offset<Nc>(k, xn, ws.dx.data());  // the metric step reads x - c from ws.dx
      detail::update_distance_metric<Nc>(p, f, kv.w, kv.dwdq, kv.ddwdqdq, err, ws);
    }
    if (!detail::healthy<Nc>(f, p.n_in, p.diag_only, p.meta, err.sxy_finite)) {
      detail::restore_snapshot<Nc>(f, p.n_in, p.diag_only, ws.snapshot);
      ++m.rejected_updates;
      continue;
    }
    if (p.update_D) o.geo.set_metric<Nc>(k, f.D);
    // the prior's prediction as the field's second output (linear_residual.hpp)
    if (rt.on && !detail::learn_prior_prediction(f, swl, kv.w, rt.ln, ws.s_before.data(), ws.lin_s.data())) ++m.rejected_updates;
    f.w = kv.w;
    f.w_at = m.n_data;
    if (f.n_reg < p.n_in) detail::maybe_add_projection(p, f);
    for (int i = 0; i < f.n_reg; ++i) {
      f.n_data[i] = f.n_data[i] * f.lambda[i] + 1.0;
      f.lambda[i] = p.tau_lambda * f.lambda[i] + p.final_lambda * (1.0 - p.tau_lambda);
    }
    ws.learned[learned] = static_cast<int>(k);
    ws.learned_w[learned] = kv.w;
    ++learned;
  }

  if (sum_w > 0.0) {
    // The residual of the prediction made before the update: the calibrated bound's data.
    const double r = yn - yp;
    const double r2 = r * r;
    if (std::isfinite(r2)) {
      const double lam = p.conf_lambda;
      for (std::size_t j = 0; j < learned; ++j) {
        Field& f = o.fields[static_cast<std::size_t>(ws.learned[j])];
        const double w = ws.learned_w[j];
        const double e = lam * f.err_s2 + w * r2;
        if (!std::isfinite(e)) {
          ++m.rejected_updates;
          continue;
        }
        f.err_s2 = e;
        f.err_w = lam * f.err_w + w;
        f.prior_w *= lam;
      }
      // Adaptive conformal inference on the scale (Gibbs & Candes 2021, on ln kappa): a miss
      // raises ln kappa by eta (1 - 0.3173), a hit lowers it by eta 0.3173, so that in the long
      // run 68.27 % of the residuals fall within kappa sigma.
      const double var = (spread + sum_wvar) / (sum_w * std::min(sum_w, 1.0));
      if (calibrate && var > 0.0 && std::isfinite(var)) {
        o.kappa = std::clamp(o.kappa * (r2 > o.kappa * o.kappa * var ? m.kappa_up : m.kappa_down), 1.0 / kMaxKappa, kMaxKappa);
      }
    } else {
      ++m.rejected_updates;
    }
  }

  if (near < 2) {
    // Fewer than two fields learned: the two nearest of all decide. The screen left out only
    // fields too weakly activated to be a template or pruned; where the nearest two are among
    // them, neither makes a difference.
    q_max = q_sec = INFINITY;
    ind_max = ind_sec = -1;
    for (std::size_t j = 0; j < n_cand; ++j) rank(ws.q[j], ws.cand[j]);
  }
  const double w_max = ind_max >= 0 ? detail::kernel(p.kernel, q_max).w : 0.0;
  const double w_sec = ind_sec >= 0 ? detail::kernel(p.kernel, q_sec).w : 0.0;
  if (w_max <= p.w_gen) {
    // No field covers x well: centre a new one on it, shaped like the nearest if that is trusted.
    const Field* tmpl = nullptr;
    if (ind_max >= 0 && w_max > 0.1 * p.w_gen && o.fields[static_cast<std::size_t>(ind_max)].trustworthy) {
      tmpl = &o.fields[static_cast<std::size_t>(ind_max)];
    }
    Field f = detail::make_field(m, tmpl, ws.xn, yn);
    if (rt.on) {  // beside beta0: the template's, or this sample's
      f.lin0 = tmpl ? tmpl->lin0 : rt.ln;
      f.lin_beta = Eigen::VectorXd::Zero(f.n_reg);  // as beta
    }
    o.fields.push_back(std::move(f));
    o.geo.set(K, o.fields[K].c, o.fields[K].D);
  } else if (w_sec > p.w_prune) {
    // Two fields overlap too much: drop the one with the smaller trace of D (the wider one).
    const Field& a = o.fields[static_cast<std::size_t>(ind_max)];
    const Field& b = o.fields[static_cast<std::size_t>(ind_sec)];
    const int prune = a.D.trace() < b.D.trace() ? ind_max : ind_sec;
    const std::size_t last = K - 1;
    if (static_cast<std::size_t>(prune) != last) {
      o.fields[static_cast<std::size_t>(prune)] = std::move(o.fields[last]);
      const Field& moved = o.fields[static_cast<std::size_t>(prune)];
      o.geo.set(static_cast<std::size_t>(prune), moved.c, moved.D);
    }
    o.fields.pop_back();
    ++o.n_pruned;
  }
  return sum_w > 0.0 ? yp : 0.0;
}

}  // namespace

void Model::update(std::span<const double> x, std::span<const double> y, std::span<double> y_pred) {
  State& m = *s_;
  if (m.predicts_only) throw Error("lwpr: update: this copy was made for prediction only (copy_for_prediction)");
  const Params& p = m.params;
  const int n = p.n_in;
  check_vector("update: x", x, n, true);
  check_vector("update: y", y, p.n_out, true);
  check_optional("update: y_pred", y_pred, static_cast<std::size_t>(p.n_out));

  // A sample whose normalised values are not finite cannot be learned.
  bool finite = true;
  for (int i = 0; i < n; ++i) finite &= std::isfinite(m.ws.xn[i] = x[i] / p.norm_in[i]);
  for (int d = 0; d < p.n_out; ++d) finite &= std::isfinite(y[d] / p.norm_out[d]);
  if (!finite) {
    ++m.rejected_updates;
    for (double& v : y_pred) v = 0.0;
    return;
  }

  // Model statistics over the raw inputs and outputs (reference: lwpr_aux_update_model_stats),
  // kept as they were if they would overflow.
  const double cnt = static_cast<double>(m.n_data);
  const double inv = 1.0 / (cnt + 1.0);
  auto running = [&](Eigen::VectorXd& mean, Eigen::VectorXd& var, std::span<const double> v) {
    bool ok = true;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double mi = (mean[static_cast<Eigen::Index>(i)] * cnt + v[i]) * inv;
      const double d = v[i] - mi;
      ok &= std::isfinite(mi) && std::isfinite((var[static_cast<Eigen::Index>(i)] * cnt + d * d) * inv);
    }
    if (!ok) {
      ++m.rejected_updates;
      return;
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      mean[k] = (mean[k] * cnt + v[i]) * inv;
      const double d = v[i] - mean[k];
      var[k] = (var[k] * cnt + d * d) * inv;
    }
  };
  running(m.mean_x, m.var_x, x);
  running(m.mean_y, m.var_y, y);
  ++m.n_data;
  // linear_residual: the fields learn y - y_lin(x), y_lin as it stood before this sample (so
  // that, as for the fields, the residual is one of a prediction made without the sample), and
  // their prior on a field's error variance is the linear prior's residual variance once it is
  // ready rather than the outputs' variance
  const bool residual = p.linear_residual && m.lin.on();
  const bool residual_ready = residual && m.lin.ready();
  if (residual)
    for (int d = 0; d < p.n_out; ++d) m.ws.lin_y[d] = m.lin.mean(m.ws.xn.data(), d);

  for (int d = 0; d < p.n_out; ++d) {
    Output& o = m.outputs[static_cast<std::size_t>(d)];
    const double no = p.norm_out[d];
    const double yn = residual ? (y[d] - m.ws.lin_y[d]) / no : y[d] / no;
    const double var0 = residual_ready ? m.lin.residual_variance(d) : m.var_y[d];
    const double s0_sq = var0 / (no * no);  // the prior's error variance, normalised
    double yp = 0.0;
    const ResidualTarget rt{residual, d, residual ? m.ws.lin_y[d] / no : 0.0};
    if (std::isfinite(yn) && std::isfinite(rt.ln))
      yp = detail::with_dimension(n, [&](auto Nc) { return update_output<Nc.value>(m, o, yn, s0_sq, rt); });
    else
      ++m.rejected_updates;  // a residual that overflows (never the outputs themselves: checked above)
    if (!y_pred.empty()) y_pred[d] = residual ? yp * no + m.ws.lin_y[d] : yp * no;
  }
  // the prior learns the sample after the fields, which predicted with it as it stood before
  if (m.lin.on() && !m.lin.update(m.ws.xn.data(), y, m.ws.lin_g, m.ws.lin_gm, m.ws.lin_e)) ++m.rejected_updates;
}

Eigen::VectorXd Model::update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  Eigen::VectorXd yp(n_out());
  update(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), std::span<const double>(y.data(), static_cast<std::size_t>(y.size())),
         std::span<double>(yp.data(), static_cast<std::size_t>(yp.size())));
  return yp;
}

// ---------------------------------------------------------------------------------------------
// predict

namespace {

// The screened distance pass over an output's fields, a block of fields at a time so that its
// scratch fits on the stack: f(idx, qs, n) for each block, with the n candidates' indices and
// squared distances (the screen is generous: some may lie at or beyond q_cut).
constexpr std::size_t kBlock = 256;
template <class F>
void candidate_blocks(const detail::Output& o, int n, const double* xn, double q_cut, F&& f) {
  std::array<double, kBlock> qs, partial;
  std::array<std::uint32_t, kBlock> idx;
  const std::size_t K = o.fields.size();
  for (std::size_t k0 = 0; k0 < K; k0 += kBlock) {
    const std::size_t k1 = std::min(K, k0 + kBlock);
    const std::size_t n_cand = detail::with_dimension(
        n, [&](auto Nc) { return o.geo.candidates<Nc.value>(xn, k0, k1, q_cut, idx.data(), qs.data(), partial.data()); });
    f(idx.data(), qs.data(), n_cand);
  }
}

// With the extrapolation prior (conf_extrapolation a > 0) a bound never says more than the
// outputs' own spread does: were y drawn from the outputs seen so far (mean m_y, variance s_y^2),
// the prediction yhat would err by sigma_0^2 = (yhat - m_y)^2 + s_y^2, so sigma = min(sigma,
// sigma_0). Where no field predicts, the prediction is the prior's, m_y, and the bound its
// spread s_y, rather than 0 and infinite (prior_mean).
// +inf (no cap) before any sample or where the outputs never varied from 0.
double prior_bound(std::int64_t n_data, double mean_y, double var_y, double yhat) {
  const double e = yhat - mean_y, s0 = std::sqrt(e * e + var_y);
  return n_data > 0 && s0 > 0.0 && std::isfinite(s0) ? s0 : std::numeric_limits<double>::infinity();
}

// The prediction where no field predicts: 0 (the reference's), or with the extrapolation prior
// the outputs' mean so far (0 before any sample).
double prior_mean(const Model::State& m, double a, int d) { return a > 0.0 ? m.mean_y[d] : 0.0; }

// Where no field predicts and the linear prior is ready (linear_prior.hpp), the prediction and
// bound are those of the narrower of the two priors: the linear prior's y_lin with its predictive
// sigma_lin^2 = s^2 (1 + z^T P z) where sigma_lin is below the outputs' spread s_y, else the
// outputs' mean and spread as before (a linear model of one movement is sure only along that
// movement). Tried and left out: a cap on the fields' bounds as well, sqrt((yhat - y_lin)^2 +
// sigma_lin^2), which where a field's prediction errs far from y_lin is its error's root mean
// square rather than its 68 % quantile: the bounds on new movements of the joints streams came
// out narrow, 0.22-0.59 within 1 sigma after one or five trajectories, against 0.47-0.77.
// With linear_residual, where the fields predict y - y_lin, where none does the prediction is
// y_lin whatever its bound (the fields' residual taken as 0), with sigma_lin under the outputs'
// spread about it (prior_bound).
struct LinearAt {
  const double* ylin = nullptr;   // (M) y_lin
  const double* sigma = nullptr;  // (M) sigma_lin (+inf where not a positive number)
  const double* gap = nullptr;    // (M) the weak ridge's prediction less y_lin (linear_prior.hpp)
  const double* s2 = nullptr;     // (M) the prior's residual variance s^2
  const double* pz = nullptr;     // (N+1) P z
  bool ready = false;             // the prior predicts (linear_residual reads y_lin before)
  bool residual = false;          // linear_residual: where no field predicts, y_lin whatever its bound
  double lev = 0.0;               // z^T P z
  bool uses(const Model::State& m, std::size_t d) const {
    return ready && (residual || sigma[d] < std::sqrt(m.var_y[static_cast<Eigen::Index>(d)]));
  }
};
// in `buf` (linear_at_size): sigma_lin^2 = s^2 (1 + z^T P z) + gap^2
constexpr std::size_t linear_at_size(std::size_t n_in, std::size_t n_out) { return n_in + 1 + 4 * n_out; }
LinearAt linear_at(const Model::State& m, const double* xn, double* buf) {
  const detail::LinearPrior& lin = m.lin;
  const Eigen::Index M = lin.W.cols(), N1 = lin.P.rows();
  double* pz = buf;
  double* ylin = buf + N1;
  double* sigma = ylin + M;
  double* gap = sigma + M;
  double* s2 = gap + M;
  const double lev = lin.leverage(xn, pz);
  for (Eigen::Index d = 0; d < M; ++d) {
    ylin[d] = lin.mean(xn, d);
    gap[d] = lin.weak_mean(xn, d) - ylin[d];
    s2[d] = lin.residual_variance(d);
    const double s = std::sqrt(s2[d] * (1.0 + lev) + gap[d] * gap[d]);
    sigma[d] = s > 0.0 && std::isfinite(s) ? s : std::numeric_limits<double>::infinity();
  }
  return {ylin, sigma, gap, s2, pz, lin.ready(), m.params.linear_residual, lev};
}

// d(sigma_lin^2)/dx_i / 2 = (s^2 (P z)_i + gap (Ww - W)_id) / norm_in_i
double sigma_lin_slope(const Model::State& m, const LinearAt& lin, std::size_t d, int i) {
  const auto k = static_cast<Eigen::Index>(d);
  return (lin.s2[d] * lin.pz[i] + lin.gap[d] * (m.lin.Ww(i, k) - m.lin.W(i, k))) / m.params.norm_in[i];
}

// linear_residual, where fields predict: their bound is one of the residual about y_lin, which
// leaves out the uncertainty of y_lin's weights, s^2 z^T P z (small along the movements seen,
// large along directions they never spanned), and what its ridge holds back, gap^2; the errors
// are taken as independent, sigma^2 = sigma_f^2 + s^2 z^T P z + gap^2 (added, so never narrower
// than the fields').
double residual_bound(const LinearAt& lin, std::size_t d, double sigma_f) {
  return std::sqrt(sigma_f * sigma_f + lin.s2[d] * lin.lev + lin.gap[d] * lin.gap[d]);
}

// linear_blend: the product of the fields' prediction (y, s) and the linear prior's (yl, sl),
// each weighted by its inverse variance; the linear prior's where the fields' bound is infinite,
// the fields' where the linear prior's is or both are 0.
void blend_into(double& y, double& s, double yl, double sl) {
  const double vf = s * s, vl = sl * sl, S = vf + vl;
  if (!std::isfinite(vl) || !(S > 0.0)) return;
  if (!std::isfinite(vf)) {
    y = yl, s = sl;
    return;
  }
  y = (y * vl + yl * vf) / S;
  s = std::sqrt(vf * vl / S);
}
}  // namespace

void Model::predict(std::span<const double> x, std::span<double> y, std::span<double> conf, std::span<double> max_w, double cutoff) const {
  const State& m = *s_;
  const Params& p = m.params;
  const int n = p.n_in;
  check_vector("predict: x", x, n, true);
  check_cutoff("predict", cutoff);
  check_optional("predict: y", y, static_cast<std::size_t>(p.n_out));
  if (y.empty()) throw Error("lwpr: predict: y must have n_out entries");
  check_optional("predict: conf", conf, static_cast<std::size_t>(p.n_out));
  check_optional("predict: max_w", max_w, static_cast<std::size_t>(p.n_out));

  const bool calibrated = p.confidence_model == ConfidenceModel::calibrated;
  const double a = calibrated ? p.conf_extrapolation : 0.0;
  const bool linear = a > 0.0 && m.lin.ready();
  // with the blend the fields' bound weighs their prediction: computed even where not asked for
  const bool blend = linear && p.linear_blend;
  // linear_residual: the fields predict y - y_lin, from the first sample on
  const bool residual = p.linear_residual && m.lin.on();
  const auto M_out = static_cast<std::size_t>(p.n_out);
  const std::size_t at_size = linear_at_size(static_cast<std::size_t>(n), M_out);
  Scratch lin_scratch(linear || residual ? at_size + M_out : 0);
  if (blend && conf.empty()) conf = std::span<double>(lin_scratch.data() + at_size, M_out);
  const bool want_conf = !conf.empty();
  // (N) each: xn, xu and sv (the projections with the extrapolation term; without it, a second
  // PLS residual for two local predictions at once where that stays on the stack, so that
  // without the term predict() stays on the stack up to N = 2048)
  const bool extrapolate = want_conf && a > 0.0;
  const bool pairs = 3 * static_cast<std::size_t>(n) <= Scratch::kOnStack;
  Scratch scratch(extrapolate || pairs || residual ? 3 * static_cast<std::size_t>(n) : 2 * static_cast<std::size_t>(n));
  double* xn = scratch.data();
  double* xu = xn + n;  // PLS residual
  double* sv = xu + n;
  for (int i = 0; i < n; ++i) xn[i] = x[i] / p.norm_in[i];
  const LinearAt lin = linear || residual ? linear_at(m, xn, lin_scratch.data()) : LinearAt{};
  const double q_cut = generous(detail::q_limit(p.kernel, cutoff));

  // a field near x: its index and squared distance
  struct Near {
    std::uint32_t k;
    double q;
  };
  // One output's local predictions: a field near x (q < q_cut) adds its own to the weighted mean
  // and spread, accumulated stably (West 1979): mean = sum w y_k / sum w, spread = sum w (y_k -
  // mean)^2, in the order the screen lists the fields.
  struct Sums {
    double sum_w = 0.0, mean = 0.0, spread = 0.0, sum_wvar = 0.0, sum_wext = 0.0;
  };
  // field f (activated w) with its local prediction
  auto add_local = [&](int d, Sums& sums, const Field& f, double w, const Field::Local& local) {
    const double yk = residual ? local.y + detail::residual_correction(m, f, d, sv, local.R) : local.y;
    if (want_conf) {
      const double no = p.norm_out[d];
      const double s0_sq = m.var_y[d] / (no * no);
      const double gamma = calibrated ? f.calibrated_variance(s0_sq) : f.cv_variance(local.R);
      sums.sum_wvar += w * gamma * (1.0 + w * local.sS2);
    }
    if (extrapolate)  // tau_k^2 max(0, |x_R|^2 - V_k)
      sums.sum_wext += w * f.mean_slope_sq(local.R) * std::max(0.0, f.deflate_last(n, local.R, xu, sv) - f.unexplained_variance(local.R));
    sums.sum_w += w;
    const double delta = yk - sums.mean;
    sums.mean += delta * (w / sums.sum_w);
    sums.spread += w * delta * (yk - sums.mean);
  };
  // field k of output d at squared distance q < q_cut
  auto add = [&](int d, Sums& sums, std::uint32_t k, double q) {
    const Field& f = m.outputs[static_cast<std::size_t>(d)].fields[k];
    if (!f.trustworthy) return;
    const double w = detail::kernel(p.kernel, q).w;
    if (!(w > cutoff)) return;
    add_local(d, sums, f, w, f.predict_local(xn, n, xu, extrapolate || residual ? sv : nullptr));
  };
  // The same for the listed near fields of output d, in order; without the extrapolation term
  // (which reads what predict_local leaves in xu) the local predictions two fields at a time.
  auto add_all = [&](int d, const Near* list, std::size_t count) {
    Sums sums;
    if (extrapolate || !pairs || residual) {  // (linear_residual's correction reads the projections)
      for (std::size_t j = 0; j < count; ++j) add(d, sums, list[j].k, list[j].q);
      return sums;
    }
    const auto& fields = m.outputs[static_cast<std::size_t>(d)].fields;
    const Field* pending = nullptr;  // a predicting field waiting for a second one
    double pending_w = 0.0;
    for (std::size_t j = 0; j < count; ++j) {
      const Field& f = fields[list[j].k];
      if (!f.trustworthy) continue;
      const double w = detail::kernel(p.kernel, list[j].q).w;
      if (!(w > cutoff)) continue;
      if (!pending) {
        pending = &f, pending_w = w;
        continue;
      }
      Field::Local la, lb;
      Field::predict_local_pair(*pending, f, xn, n, xu, sv, la, lb);
      add_local(d, sums, *pending, pending_w, la);
      add_local(d, sums, f, w, lb);
      pending = nullptr;
    }
    if (pending) add_local(d, sums, *pending, pending_w, pending->predict_local(xn, n, xu, nullptr));
    return sums;
  };
  // Output d's prediction, bound and max_w from its sums; q_min: the least q the screen listed.
  auto finish = [&](int d, const Sums& sums, double q_min) {
    const Output& o = m.outputs[static_cast<std::size_t>(d)];
    const std::size_t K = o.fields.size();
    const double no = p.norm_out[d];
    const double sum_w = sums.sum_w, spread = sums.spread, sum_wvar = sums.sum_wvar, sum_wext = sums.sum_wext;
    const bool by_linear = !(sum_w > 0.0) && lin.uses(m, static_cast<std::size_t>(d));
    y[d] = sum_w > 0.0 ? (residual ? sums.mean * no + lin.ylin[d] : sums.mean * no) : by_linear ? lin.ylin[d] : prior_mean(m, a, d);
    if (want_conf) {
      if (!(sum_w > 0.0)) conf[d] = by_linear ? lin.sigma[d] : std::numeric_limits<double>::infinity();
      // calibrated: sigma^2 = kappa^2 (sum w (y - y_k)^2 + sum w t_k^2 s_k^2 (1 + w sS2)) / (S min(S, 1))
      else if (calibrated && sum_wext > 0.0)  // ... + a sum w tau_k^2 max(0, |x_R|^2 - V_k) / (S min(S, 1))
        conf[d] = no * std::sqrt((o.kappa * o.kappa * std::abs(spread + sum_wvar) + a * sum_wext) / (sum_w * std::min(sum_w, 1.0)));
      else if (calibrated)
        conf[d] = no * o.kappa * std::sqrt(std::abs(spread + sum_wvar) / (sum_w * std::min(sum_w, 1.0)));
      // eq. 4.4: sigma^2 = (sum w (y - y_k)^2 + sum w sigma_k^2) / (sum w)^2
      else
        conf[d] = no * std::sqrt(std::abs(spread + sum_wvar)) / sum_w;
      if (blend && sum_w > 0.0) blend_into(y[d], conf[d], lin.ylin[d], lin.sigma[d]);
      if (residual && lin.ready && sum_w > 0.0) conf[d] = residual_bound(lin, static_cast<std::size_t>(d), conf[d]);
    }
    if (!max_w.empty()) {
      // The screen leaves out only fields with q >= q_cut: below it, q_min is every field's.
      if (K > 0 && !(q_min < q_cut) && o.geo.screens()) {
        std::array<double, kBlock> qs;
        for (std::size_t k0 = 0; k0 < K; k0 += kBlock) {
          const std::size_t k1 = std::min(K, k0 + kBlock);
          o.geo.distances<0>(xn, k0, k1, qs.data());
          for (std::size_t k = k0; k < k1; ++k) q_min = std::min(q_min, qs[k - k0]);
        }
      }
      max_w[d] = K > 0 ? detail::kernel(p.kernel, q_min).w : 0.0;
    }
  };

  // The fields near x live in separate heap blocks, mostly out of the cache. The outputs are
  // taken in groups: every output of a group is screened first, each near field's struct asked
  // for as it is listed, then the arrays of them all, and only then are the local predictions
  // made, output by output. The misses of a whole group's fields overlap instead of those of one
  // output's, and the results are those of one output after the other (the same fields, added
  // in the same order). An output whose near fields overflow the list is done on its own.
  constexpr std::size_t kNear = 512;
  constexpr int kGroup = 16;
  std::array<Near, kNear> near;
  std::array<std::size_t, kGroup + 1> begin;
  std::array<double, kGroup> group_q_min;
  int d0 = 0;
  while (d0 < p.n_out) {
    std::size_t used = 0;
    int g = 0, alone = -1;
    begin[0] = 0;
    for (int d = d0; d < p.n_out && g < kGroup; ++d) {
      const Output& o = m.outputs[static_cast<std::size_t>(d)];
      double q_min = INFINITY;
      bool full = false;
      candidate_blocks(o, n, xn, q_cut, [&](const std::uint32_t* idx, const double* qs, std::size_t n_cand) {
        for (std::size_t j = 0; j < n_cand; ++j) {
          q_min = std::min(q_min, qs[j]);
          if (!(qs[j] < q_cut)) continue;
          if (used == kNear) {
            full = true;
            continue;
          }
          near[used++] = {idx[j], qs[j]};
          detail::prefetch_struct(o.fields[idx[j]]);
        }
      });
      if (full) {
        alone = d;
        break;
      }
      group_q_min[static_cast<std::size_t>(g)] = q_min;
      begin[static_cast<std::size_t>(++g)] = used;
    }
    for (int i = 0; i < g; ++i)
      for (std::size_t j = begin[static_cast<std::size_t>(i)]; j < begin[static_cast<std::size_t>(i) + 1]; ++j)
        detail::prefetch_prediction(m.outputs[static_cast<std::size_t>(d0 + i)].fields[near[j].k], n);
    for (int i = 0; i < g; ++i) {
      const std::size_t b = begin[static_cast<std::size_t>(i)], e = begin[static_cast<std::size_t>(i) + 1];
      finish(d0 + i, add_all(d0 + i, near.data() + b, e - b), group_q_min[static_cast<std::size_t>(i)]);
    }
    d0 += g;
    if (alone == d0) {
      const Output& o = m.outputs[static_cast<std::size_t>(d0)];
      Sums sums;
      double q_min = INFINITY;
      candidate_blocks(o, n, xn, q_cut, [&](const std::uint32_t* idx, const double* qs, std::size_t n_cand) {
        for (std::size_t j = 0; j < n_cand; ++j)
          if (qs[j] < q_cut) detail::prefetch_struct(o.fields[idx[j]]);
        for (std::size_t j = 0; j < n_cand; ++j)
          if (qs[j] < q_cut) detail::prefetch_prediction(o.fields[idx[j]], n);
        for (std::size_t j = 0; j < n_cand; ++j) {
          q_min = std::min(q_min, qs[j]);
          if (qs[j] < q_cut) add(d0, sums, idx[j], qs[j]);
        }
      });
      finish(d0, sums, q_min);
      ++d0;
    }
  }
  if (extrapolate)
    for (std::size_t d = 0; d < conf.size(); ++d) conf[d] = std::min(conf[d], prior_bound(m.n_data, m.mean_y[static_cast<Eigen::Index>(d)], m.var_y[static_cast<Eigen::Index>(d)], y[d]));
}

Model::Prediction Model::predict(const Eigen::VectorXd& x, double cutoff) const {
  Prediction out{Eigen::VectorXd(n_out()), Eigen::VectorXd(n_out()), Eigen::VectorXd(n_out())};
  const auto M = static_cast<std::size_t>(n_out());
  predict(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), std::span<double>(out.y.data(), M),
          std::span<double>(out.conf.data(), M), std::span<double>(out.max_w.data(), M), cutoff);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Jacobians (reference: lwpr_aux_predict_one_J_T and lwpr_aux_predict_one_JcJ_T)
//
// y = sum w_k y_k / sum w_k with dw_k/dx = 2 (dw/dq) D_k (x - c_k) and dy_k/dx = slope_k, so
//   dy/dx = (sum (dw_k y_k + w_k slope_k) - y sum dw_k) / sum w_k.
// With R = sum w_k (sigma_k^2 + (y_k - y)^2) and conf = sqrt(R) / sum w:
//   dR/dx = A1 - 2 y A2 + y^2 A3 - 2 y A4, where
//   A1 = sum dw_k (sigma_k^2 + y_k^2) + w_k dsigma_k^2 + 2 w_k y_k slope_k,
//   A2 = sum dw_k y_k,  A3 = sum dw_k,  A4 = sum w_k slope_k,
//   dconf/dx = dR/dx / (2 sum w sqrt(R)) - conf A3 / sum w.

void Model::predict_jacobian(std::span<const double> x, std::span<double> y, std::span<double> J, std::span<double> conf, std::span<double> J_conf,
                             double cutoff) const {
  const State& m = *s_;
  const Params& p = m.params;
  const int n = p.n_in;
  const auto M = static_cast<std::size_t>(p.n_out);
  check_vector("predict_jacobian: x", x, n, true);
  check_cutoff("predict_jacobian", cutoff);
  if (y.size() != M) throw Error("lwpr: predict_jacobian: y must have n_out entries");
  if (J.size() != M * static_cast<std::size_t>(n)) throw Error("lwpr: predict_jacobian: J must have n_out*n_in entries");
  check_optional("predict_jacobian: conf", conf, M);
  check_optional("predict_jacobian: J_conf", J_conf, M * static_cast<std::size_t>(n));
  if (!J_conf.empty() && conf.empty()) throw Error("lwpr: predict_jacobian: J_conf needs conf");
  // with the blend, the fields' bound and its gradient weigh their prediction (predict's blend)
  const bool blend = p.linear_blend && p.confidence_model == ConfidenceModel::calibrated && p.conf_extrapolation > 0.0 && m.lin.ready();
  const bool residual = p.linear_residual && m.lin.on();  // predict's: y = y_lin + the fields' residual
  Scratch own(blend || residual ? 2 * M + M * static_cast<std::size_t>(n) : 0);
  double* predicted = own.data();  // (M) 1 where fields predict output d
  if (blend && conf.empty()) conf = std::span<double>(own.data() + M, M);
  if (blend && J_conf.empty()) J_conf = std::span<double>(own.data() + 2 * M, M * static_cast<std::size_t>(n));
  const bool want_conf = !conf.empty();
  const bool calibrated = p.confidence_model == ConfidenceModel::calibrated;

  const auto N = static_cast<std::size_t>(n);
  Scratch scratch(10 * N);
  double* xn = scratch.data();
  double* Dx = xn + N;
  double* A1 = Dx + N;
  double* A2 = A1 + N;
  double* A3 = A2 + N;
  double* A4 = A3 + N;
  double* ds = A4 + N;     // (N) d(sum_r s_r^2 / SSs2_r)/dx of the current field
  double* slope = ds + N;  // (N) dy_k/dx of the current field
  double* xu = slope + N;  // (N) PLS residual
  double* sv = xu + N;     // (R <= N) projections of the current field
  for (int i = 0; i < n; ++i) xn[i] = x[i] / p.norm_in[i];
  const double q_cut = generous(detail::q_limit(p.kernel, cutoff));
  // The extrapolation term (conf_extrapolation a > 0): E = sum w_k e_k, e_k = tau_k^2 max(0,
  // |x_R|^2 - V_k), and its gradient A5; d|x_R|^2/dx_0 = 2 x_R + sum_r c_r ds_r/dx_0 with
  // c_r = -2 p_r^T x_R (x_R = x_0 - sum_r p_r s_r).
  const double a_ext = want_conf && calibrated ? p.conf_extrapolation : 0.0;
  const double a_prior = calibrated ? p.conf_extrapolation : 0.0;  // the prediction's, as predict()'s
  Scratch ext(a_ext > 0.0 ? 2 * N : 0);
  double* A5 = ext.data();      // (N) dE/dx
  double* dres = A5 + N;        // (N) d|x_R|^2/dx of the current field
  const bool linear = a_prior > 0.0 && m.lin.ready();
  Scratch lin_scratch(linear || residual ? linear_at_size(N, M) : 0);
  const LinearAt lin = linear || residual ? linear_at(m, xn, lin_scratch.data()) : LinearAt{};

  for (std::size_t d = 0; d < M; ++d) {
    const Output& o = m.outputs[d];
    const double no = p.norm_out[d];
    const double s0_sq = m.var_y[static_cast<Eigen::Index>(d)] / (no * no);
    std::fill(A1, A1 + 5 * N, 0.0);
    if (a_ext > 0.0) std::fill(A5, A5 + N, 0.0);
    double sum_w = 0.0, sum_wy = 0.0, sum_R = 0.0, sum_E = 0.0;
    for (std::size_t k = 0; k < o.fields.size(); ++k) {
      double q;
      o.geo.distances<0>(xn, k, k + 1, &q);
      if (!(q < q_cut)) continue;
      const Field& f = o.fields[k];
      if (!f.trustworthy) continue;
      const auto kv = detail::kernel(p.kernel, q);
      if (!(kv.w > cutoff)) continue;
      const double w = kv.w;
      o.geo.metric_times(k, xn, Dx);
      const auto local = f.predict_local(xn, n, xu, sv);
      const int R = local.R;
      const double yk = residual ? local.y + detail::residual_correction(m, f, static_cast<int>(d), sv, local.R) : local.y, sS2 = local.sS2;
      // Reverse: the gradient of sum_r c_r s_r through the recursion is g_0, where g_R = 0,
      // a_r = c_r - p_r^T g_{r+1}, g_r = g_{r+1} + a_r u_r. With c = beta it is the local slope,
      // with c_r = 2 s_r / SSs2_r it is the gradient of sS2.
      auto gradient = [&](auto&& coeff, double* g) {
        std::fill(g, g + N, 0.0);
        for (int r = R - 1; r >= 0; --r) {
          const double* u = f.U.col(r).data();
          const double* pr = f.P.col(r).data();
          double pg = 0.0;
          for (int i = 0; i < n; ++i) pg += pr[i] * g[i];
          const double a = coeff(r) - pg;
          for (int i = 0; i < n; ++i) g[i] += a * u[i];
        }
      };
      if (residual) {  // the correction's coefficients (residual_correction) beside beta
        gradient([&](int r) { return detail::corrected_beta(m, f, static_cast<int>(d), r); }, slope);
      } else {
        gradient([&](int r) { return f.beta[r]; }, slope);
      }
      double gamma = 0.0;
      if (want_conf) {
        gradient([&](int r) { return 2.0 * sv[r] / f.SSs2[r]; }, ds);
        gamma = calibrated ? f.calibrated_variance(s0_sq) : f.cv_variance(R);
      }
      const double var_k = gamma * (1.0 + w * sS2);
      sum_w += w;
      sum_wy += w * yk;
      sum_R += w * (var_k + yk * yk);
      if (a_ext > 0.0) {
        const double tau2 = f.mean_slope_sq(R);
        const double excess = f.deflate_last(n, R, xu, sv) - f.unexplained_variance(R);  // xu is x_R now
        const double e_k = excess > 0.0 ? tau2 * excess : 0.0;
        if (excess > 0.0) {
          gradient(
              [&](int r) {
                const double* pr = f.P.col(r).data();
                double px = 0.0;
                for (int i = 0; i < n; ++i) px += pr[i] * xu[i];
                return -2.0 * px;
              },
              dres);
          for (int i = 0; i < n; ++i) dres[i] = tau2 * (dres[i] + 2.0 * xu[i]);
        } else {
          std::fill(dres, dres + N, 0.0);
        }
        sum_E += w * e_k;
        for (int i = 0; i < n; ++i) A5[i] += 2.0 * kv.dwdq * Dx[i] * e_k + w * dres[i];
      }
      for (int i = 0; i < n; ++i) {
        const double dw = 2.0 * kv.dwdq * Dx[i];
        if (want_conf) {
          const double dvar = gamma * (dw * sS2 + w * ds[i]);  // dsigma_k^2/dx
          A1[i] += dw * (var_k + yk * yk) + w * dvar + 2.0 * w * yk * slope[i];
        }
        A2[i] += dw * yk;
        A3[i] += dw;
        A4[i] += w * slope[i];
      }
    }
    if (blend || residual) predicted[d] = sum_w > 0.0 ? 1.0 : 0.0;
    if (sum_w > 0.0) {
      const double yh = sum_wy / sum_w;
      y[d] = yh * no;
      for (int i = 0; i < n; ++i) J[d + i * M] = (A2[i] + A4[i] - yh * A3[i]) / sum_w * no / p.norm_in[i];
      if (residual) {  // + y_lin = W^T z: dy_lin/dx_i = W_id / norm_in_i
        y[d] += lin.ylin[d];
        for (int i = 0; i < n; ++i) J[d + i * M] += m.lin.W(i, static_cast<Eigen::Index>(d)) / p.norm_in[i];
      }
      if (want_conf) {
        const double R = std::max(0.0, sum_R - sum_w * yh * yh);
        // reference: conf = sqrt(R) / S; calibrated: conf = kappa sqrt(R / (S min(S, 1))), that is
        // kappa sqrt(R / S) where S >= 1 and kappa times the reference's where S < 1
        const double kappa = o.kappa;
        const bool pooled = !calibrated || sum_w < 1.0;
        if (sum_E > 0.0) {
          // conf^2 = T / D with T = kappa^2 R + a E and D = S min(S, 1) (E = 0: the bound as without the term, bit for bit)
          const double T = kappa * kappa * R + a_ext * sum_E, Dn = sum_w * std::min(sum_w, 1.0);
          const double c = std::sqrt(T / Dn);
          conf[d] = c * no;
          if (!J_conf.empty())
            for (int i = 0; i < n; ++i) {
              const double dR = A1[i] - 2.0 * yh * A2[i] + yh * yh * A3[i] - 2.0 * yh * A4[i];
              const double dT = kappa * kappa * dR + a_ext * A5[i], dD = (sum_w < 1.0 ? 2.0 * sum_w : 1.0) * A3[i];
              J_conf[d + i * M] = (c > 0.0 ? (dT / Dn - T * dD / (Dn * Dn)) / (2.0 * c) : 0.0) * no / p.norm_in[i];
            }
          continue;
        }
        const double c = (calibrated ? kappa : 1.0) * (pooled ? std::sqrt(R) / sum_w : std::sqrt(R / sum_w));
        conf[d] = c * no;
        if (!J_conf.empty()) {
          for (int i = 0; i < n; ++i) {
            const double dR = A1[i] - 2.0 * yh * A2[i] + yh * yh * A3[i] - 2.0 * yh * A4[i];
            double dc;
            if (pooled)
              dc = (R > 0.0 ? (calibrated ? kappa : 1.0) * dR / (2.0 * sum_w * std::sqrt(R)) : 0.0) - c * A3[i] / sum_w;
            else
              dc = R > 0.0 ? kappa * (dR - R * A3[i] / sum_w) / (2.0 * std::sqrt(R * sum_w)) : 0.0;
            J_conf[d + i * M] = dc * no / p.norm_in[i];
          }
        }
      }
    } else {
      // the prior's (predict's): the linear prior's y_lin = W^T z, dy_lin/dx_i = W_id / norm_in_i,
      // where it is the narrower
      const bool by_linear = lin.uses(m, d);
      y[d] = by_linear ? lin.ylin[d] : prior_mean(m, a_prior, static_cast<int>(d));
      for (int i = 0; i < n; ++i) J[d + i * M] = by_linear ? m.lin.W(i, static_cast<Eigen::Index>(d)) / p.norm_in[i] : 0.0;
      if (want_conf) {
        // dsigma_lin/dx_i = sigma_lin_slope / sigma_lin
        conf[d] = by_linear ? lin.sigma[d] : std::numeric_limits<double>::infinity();
        if (!J_conf.empty())
          for (int i = 0; i < n; ++i) J_conf[d + i * M] = by_linear ? sigma_lin_slope(m, lin, d, i) / conf[d] : 0.0;
      }
    }
  }
  // the blend (predict's blend_into) and its gradient: with v = sigma^2, S = v_f + v_l,
  //   y = (y_f v_l + y_l v_f) / S,  dy = (dy_f v_l + dy_l v_f + (y_f - y) dv_l + (y_l - y) dv_f) / S,
  //   sigma^2 = v_f v_l / S,  dsigma^2 = (dv_f v_l^2 + dv_l v_f^2) / S^2,
  // dv_f = 2 sigma_f dsigma_f, dv_l/dx_i = 2 sigma_lin_slope, dy_l/dx_i = W_id / norm_in_i
  if (blend)
    for (std::size_t d = 0; d < M; ++d) {
      if (!(predicted[d] > 0.0)) continue;
      const auto k = static_cast<Eigen::Index>(d);
      const double yf = y[d], cf = conf[d], yl = lin.ylin[d], sl = lin.sigma[d];
      const double vf = cf * cf, vl = sl * sl, S = vf + vl;
      if (!std::isfinite(vl) || !(S > 0.0)) continue;
      if (!std::isfinite(vf)) {
        y[d] = yl, conf[d] = sl;
        for (int i = 0; i < n; ++i) {
          J[d + i * M] = m.lin.W(i, k) / p.norm_in[i];
          J_conf[d + i * M] = sigma_lin_slope(m, lin, d, i) / sl;
        }
        continue;
      }
      const double yb = (yf * vl + yl * vf) / S, sb = std::sqrt(vf * vl / S);
      for (int i = 0; i < n; ++i) {
        const double dvf = 2.0 * cf * J_conf[d + i * M], dvl = 2.0 * sigma_lin_slope(m, lin, d, i);
        J[d + i * M] = (J[d + i * M] * vl + m.lin.W(i, k) / p.norm_in[i] * vf + (yf - yb) * dvl + (yl - yb) * dvf) / S;
        J_conf[d + i * M] = sb > 0.0 ? (dvf * vl * vl + dvl * vf * vf) / (S * S * 2.0 * sb) : 0.0;
      }
      y[d] = yb, conf[d] = sb;
    }
  // linear_residual's bound where fields predict (predict's residual_bound) and its gradient:
  // dsigma/dx_i = (sigma_f dsigma_f/dx_i + sigma_lin_slope) / sigma
  if (residual && lin.ready && want_conf)
    for (std::size_t d = 0; d < M; ++d) {
      if (!(predicted[d] > 0.0)) continue;
      const double cf = conf[d], c = residual_bound(lin, d, cf);
      if (!J_conf.empty())
        for (int i = 0; i < n; ++i) J_conf[d + i * M] = c > 0.0 ? (cf * J_conf[d + i * M] + sigma_lin_slope(m, lin, d, i)) / c : 0.0;
      conf[d] = c;
    }
  if (a_ext > 0.0)
    for (std::size_t d = 0; d < M; ++d) {
      const auto k = static_cast<Eigen::Index>(d);
      const double s0 = prior_bound(m.n_data, m.mean_y[k], m.var_y[k], y[d]);
      if (!(s0 < conf[d])) continue;
      // d sigma_0/dx = (yhat - m_y) / sigma_0 dyhat/dx
      conf[d] = s0;
      if (!J_conf.empty())
        for (int i = 0; i < n; ++i) J_conf[d + i * M] = (y[d] - m.mean_y[k]) / s0 * J[d + i * M];
    }
}

// ---------------------------------------------------------------------------------------------
// inspection

int Model::num_fields(int out) const {
  if (out < 0 || out >= n_out()) throw Error("lwpr: output index " + std::to_string(out) + " out of range");
  return static_cast<int>(s_->outputs[static_cast<std::size_t>(out)].fields.size());
}

std::vector<int> Model::num_fields() const {
  std::vector<int> v;
  for (const auto& o : s_->outputs) v.push_back(static_cast<int>(o.fields.size()));
  return v;
}

Diagnostics Model::diagnostics() const {
  Diagnostics d;
  d.rejected_updates = s_->rejected_updates;
  d.conf_scale.resize(n_out());
  for (int k = 0; k < n_out(); ++k) d.conf_scale[k] = s_->outputs[static_cast<std::size_t>(k)].kappa;
  d.mean_y = s_->mean_y;
  d.var_y = s_->var_y;
  return d;
}

int Model::n_pruned(int out) const {
  if (out < 0 || out >= n_out()) throw Error("lwpr: output index " + std::to_string(out) + " out of range");
  return s_->outputs[static_cast<std::size_t>(out)].n_pruned;
}

FieldInfo Model::field(int out, int k) const {
  if (k < 0 || k >= num_fields(out)) {
    throw Error("lwpr: field " + std::to_string(k) + " of output " + std::to_string(out) + " out of range");
  }
  const Field& f = s_->outputs[static_cast<std::size_t>(out)].fields[static_cast<std::size_t>(k)];
  FieldInfo info;
  info.centre = f.c.cwiseProduct(s_->params.norm_in);
  info.metric = f.D;
  info.pls_dim = f.n_reg;
  info.n_data = f.n_data[0];
  info.trustworthy = f.trustworthy;
  return info;
}

void Model::activations(std::span<const double> x, int out, std::vector<Activation>& active, double cutoff) const {
  const State& m = *s_;
  const Params& p = m.params;
  const int n = p.n_in;
  check_vector("activations: x", x, n, true);
  check_cutoff("activations", cutoff);
  if (out < 0 || out >= p.n_out) throw Error("lwpr: activations: output " + std::to_string(out) + " out of range");
  active.clear();
  Scratch scratch(static_cast<std::size_t>(n));
  double* xn = scratch.data();
  for (int i = 0; i < n; ++i) xn[i] = x[i] / p.norm_in[i];
  const double q_cut = generous(detail::q_limit(p.kernel, cutoff));
  const Output& o = m.outputs[static_cast<std::size_t>(out)];
  candidate_blocks(o, n, xn, q_cut, [&](const std::uint32_t* idx, const double* qs, std::size_t n_cand) {
    for (std::size_t j = 0; j < n_cand; ++j) {
      if (!(qs[j] < q_cut)) continue;
      const double w = detail::kernel(p.kernel, qs[j]).w;
      if (!(w > cutoff)) continue;
      const Field& f = o.fields[idx[j]];
      active.push_back({static_cast<int>(idx[j]), w, f.n_data[0], f.trustworthy});
    }
  });
}

void Model::novelty(std::span<const double> x, std::span<double> out, double cutoff) const {
  const State& m = *s_;
  const Params& p = m.params;
  const int n = p.n_in;
  check_vector("novelty: x", x, n, true);
  check_cutoff("novelty", cutoff);
  if (out.size() != static_cast<std::size_t>(p.n_out)) throw Error("lwpr: novelty: out must have n_out entries");
  Scratch scratch(3 * static_cast<std::size_t>(n));
  double* xn = scratch.data();
  double* xu = xn + n;
  double* sv = xu + n;
  for (int i = 0; i < n; ++i) xn[i] = x[i] / p.norm_in[i];
  const double q_cut = generous(detail::q_limit(p.kernel, cutoff));
  for (int d = 0; d < p.n_out; ++d) {
    const Output& o = m.outputs[static_cast<std::size_t>(d)];
    double sum_w = 0.0, sum_q = 0.0, sum_v = 0.0;
    candidate_blocks(o, n, xn, q_cut, [&](const std::uint32_t* idx, const double* qs, std::size_t n_cand) {
      for (std::size_t j = 0; j < n_cand; ++j) {
        if (!(qs[j] < q_cut)) continue;
        const Field& f = o.fields[idx[j]];
        if (!f.trustworthy) continue;
        const double w = detail::kernel(p.kernel, qs[j]).w;
        if (!(w > cutoff)) continue;
        const int R = f.predict_local(xn, n, xu, sv).R;
        sum_w += w;
        sum_q += w * f.deflate_last(n, R, xu, sv);
        sum_v += w * f.unexplained_variance(R);
      }
    });
    double& u = out[static_cast<std::size_t>(d)];
    if (!(sum_w > 0.0))
      u = 1.0;
    else if (sum_v > 0.0 && std::isfinite(sum_q / sum_v))
      u = sum_q / (sum_q + sum_v);  // rho / (1 + rho)
    else
      u = sum_q > 0.0 ? 1.0 : 0.0;
  }
}

}  // namespace alm::lwpr
