// I-SSGPR (alm/ssgp.hpp): the features, the square-root information update, prediction. One
// algorithm (Gijsberts & Metta 2013, Algorithm 1, with the hyper-parameter fits of alm/ssgp.hpp)
// kept in one file to be read as one unit; it is over 400 lines on purpose.
#include "alm/ssgp.hpp"

#include "state.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

// The two O(D^2) kernels are compiled for baseline x86-64 and for AVX2 without FMA
// (target_clones, chosen at load time): the same operations in the same order per element,
// so the same bits on every machine, four at a time where AVX2 exists. target_clones needs
// ifunc: GCC on x86-64 with glibc.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
#define ALM_SSGP_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ALM_SSGP_CLONES
#endif

namespace alm::ssgp {

namespace detail {

constexpr std::size_t kMaxHyperSamples = 300;
constexpr std::size_t kMinRegionSamples = 20;  // fewer inside the fit region: the fits use every sample

// Normal deviates from mt19937_64 by Box-Muller (std::normal_distribution differs between
// standard libraries; this is the same everywhere).
void draw_frequencies(State& s) {
  const int n = s.params.n_in, half = s.params.features / 2;
  std::mt19937_64 rng(s.params.seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };  // in (0, 1)
  s.omega.resize(half, n);
  bool spare_ok = false;
  double spare = 0.0;
  for (int j = 0; j < half; ++j)
    for (int i = 0; i < n; ++i) {
      double g;
      if (spare_ok) {
        g = spare;
        spare_ok = false;
      } else {
        const double r = std::sqrt(-2.0 * std::log(uniform())), t = 2.0 * M_PI * uniform();
        g = r * std::cos(t);
        spare = r * std::sin(t);
        spare_ok = true;
      }
      s.omega(j, i) = g / s.scales[static_cast<std::size_t>(i)];
    }
}

// The outputs' standardisation, the length scales' starting point and (with fit_hyper) the
// hyper-parameters from the kept samples; then new frequencies and the posterior rebuilt from
// those samples at once.
// The kept samples the fits learn from: those inside the fit region, or all of them where it
// holds fewer than kMinRegionSamples (or there is none).
std::vector<std::size_t> fit_samples(const State& s, Samples kept) {
  const Params& p = s.params;
  std::vector<std::size_t> use;
  use.reserve(kept.n);
  for (std::size_t t = 0; t < kept.n; ++t) {
    bool inside = true;
    for (std::size_t i = 0; i < p.fit_lo.size() && inside; ++i) {
      const double x = kept.x[t][static_cast<Eigen::Index>(i)];
      inside = x >= p.fit_lo[i] && x <= p.fit_hi[i];
    }
    if (inside) use.push_back(t);
  }
  if (use.size() < kMinRegionSamples && use.size() < kept.n) {
    use.resize(kept.n);
    for (std::size_t t = 0; t < use.size(); ++t) use[t] = t;
  }
  return use;
}

void fit_and_rebuild(State& s, Samples kept) {
  const Params& p = s.params;
  const int n = p.n_in, m = p.n_out;
  const std::vector<std::size_t> use = fit_samples(s, kept);
  const auto count = static_cast<double>(use.size());
  s.mean_y = Eigen::VectorXd::Zero(m);
  s.std_y = Eigen::VectorXd::Ones(m);
  Eigen::VectorXd mean_x = Eigen::VectorXd::Zero(n), var_x = Eigen::VectorXd::Zero(n);
  for (std::size_t t : use) {
    mean_x += kept.x[t];
    s.mean_y += kept.y[t];
  }
  if (count > 0) {
    mean_x /= count;
    s.mean_y /= count;
  }
  Eigen::VectorXd var_y = Eigen::VectorXd::Zero(m);
  for (std::size_t t : use) {
    var_x += (kept.x[t] - mean_x).cwiseAbs2();
    var_y += (kept.y[t] - s.mean_y).cwiseAbs2();
  }
  if (count > 1) {
    var_x /= count - 1;
    var_y /= count - 1;
  }
  for (int k = 0; k < m; ++k) s.std_y[k] = var_y[k] > 0 && std::isfinite(var_y[k]) ? std::sqrt(var_y[k]) : 1.0;
  s.scales.assign(static_cast<std::size_t>(n), 1.0);
  for (int i = 0; i < n; ++i) {
    if (!p.length_scales.empty()) {
      s.scales[static_cast<std::size_t>(i)] = p.length_scales[static_cast<std::size_t>(i)];
    } else {
      // An input that did not vary in the kept samples gets the scale 1: it will be wide or
      // narrow depending on the units, and the user can set length_scales.
      const double sd = std::sqrt(var_x[i]);
      s.scales[static_cast<std::size_t>(i)] = sd > 0 && std::isfinite(sd) ? p.length_scale_factor * sd : 1.0;
    }
    if (!p.length_scale_min.empty())
      s.scales[static_cast<std::size_t>(i)] = std::max(s.scales[static_cast<std::size_t>(i)], p.length_scale_min[static_cast<std::size_t>(i)]);
  }
  s.sf = p.signal_std;
  s.sn = p.noise_std;
  if (p.fit_hyper && use.size() >= 2) {
    // The exact GP costs O(n^3) a step: at most kMaxHyperSamples of those samples, evenly spaced.
    const std::size_t take = std::min(use.size(), kMaxHyperSamples);
    std::vector<Eigen::VectorXd> X;
    Eigen::MatrixXd Y(static_cast<Eigen::Index>(take), m);
    for (std::size_t k = 0; k < take; ++k) {
      const std::size_t t = use[k * use.size() / take];
      X.push_back(kept.x[t]);
      Y.row(static_cast<Eigen::Index>(k)) = (kept.y[t] - s.mean_y).cwiseQuotient(s.std_y).transpose();
    }
    Hyper h0;
    h0.ell = s.scales;
    h0.sf = s.sf;
    h0.sn = s.sn;
    const Hyper h = fit_hyper(X, Y, h0, 100, p.length_scale_min, p.noise_std_min);
    s.scales = h.ell;
    s.sf = h.sf;
    s.sn = h.sn;
  }
  draw_frequencies(s);
  rebuild(s, kept);
}

void start(State& s) {
  s.started = true;
  fit_and_rebuild(s, kept_samples(s));
  s.next_refit = next_refit(s.params, static_cast<std::int64_t>(s.buffer_x.size()));
  if (s.next_refit == 0) release_kept(s);
}

void release_kept(State& s) {
  std::vector<Eigen::VectorXd>().swap(s.buffer_x);
  std::vector<Eigen::VectorXd>().swap(s.buffer_y);
}

std::int64_t next_refit(const Params& p, std::int64_t kept) {
  if (!p.fit_hyper) return 0;
  std::int64_t next = p.init_samples;
  while (next <= kept) next *= 2;
  return next <= p.refit_until ? next : 0;
}

// R and u from the kept samples at once: A = sn^2 I + sum phi phi^T and B = sum phi y^T built a
// block of rows at a time (with forgetting, A and B are scaled by lambda^rows before each block
// and a block's rows by their own lambda^age: the weights of the per-sample update, samples with
// non-finite features skipped and not aged), then R = chol(A) and u = R^-T B. The same posterior as rotating
// the samples in one by one, to rounding.
void rebuild(State& s, Samples kept) {
  const Params& p = s.params;
  const int d = p.features, m = p.n_out;
  constexpr Eigen::Index kBlock = 256;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(d, d), B = Eigen::MatrixXd::Zero(d, m);
  A.diagonal().setConstant(s.sn * s.sn);
  Eigen::MatrixXd Phi(kBlock, d), Y(kBlock, m);
  Eigen::VectorXd phi(d), yn(m);
  Eigen::Index rows = 0;
  auto flush = [&] {
    if (rows == 0) return;
    auto P = Phi.topRows(rows);
    auto Q = Y.topRows(rows);
    if (p.lambda < 1.0) {
      const double decay = std::pow(p.lambda, static_cast<double>(rows));
      A *= decay;
      B *= decay;
      for (Eigen::Index t = 0; t < rows; ++t) {
        const double w = std::sqrt(std::pow(p.lambda, static_cast<double>(rows - 1 - t)));
        P.row(t) *= w;
        Q.row(t) *= w;
      }
    }
    A.selfadjointView<Eigen::Lower>().rankUpdate(P.transpose());
    B.noalias() += P.transpose() * Q;
    rows = 0;
  };
  for (std::size_t t = 0; t < kept.n; ++t) {
    features(s, kept.x[t].data(), phi.data());
    yn = (kept.y[t] - s.mean_y).cwiseQuotient(s.std_y);
    // Not finite with these features: skipped (and not aged). Refused samples were counted when
    // they came; one refused then may be learned now that the features differ, and the reverse.
    if (!phi.allFinite() || !yn.allFinite()) continue;
    Phi.row(rows) = phi.transpose();
    Y.row(rows) = yn.transpose();
    if (++rows == kBlock) flush();
  }
  flush();
  const Eigen::LLT<Eigen::MatrixXd> llt(A.selfadjointView<Eigen::Lower>());
  s.R.assign(static_cast<std::size_t>(d) * static_cast<std::size_t>(d + 1) / 2, 0.0);
  s.u = RowMatrix::Zero(d, m);
  if (llt.info() != Eigen::Success || !A.allFinite()) {
    // Not for a positive prior in exact arithmetic; should rounding say otherwise, the samples
    // go in one by one as they came.
    for (int k = 0; k < d; ++k) s.R_row(k)[k] = s.sn;
    for (std::size_t t = 0; t < kept.n; ++t) learn(s, kept.x[t], kept.y[t], false, nullptr);
    return;
  }
  const Eigen::MatrixXd L = llt.matrixL();
  for (int k = 0; k < d; ++k)
    for (int j = k; j < d; ++j) s.R_row(k)[j] = L(j, k);
  s.u = L.triangularView<Eigen::Lower>().solve(B);
}

void features(const State& s, const double* x, double* phi) {
  const int n = s.params.n_in, half = s.params.features / 2;
  const double a = s.sf * std::sqrt(2.0 / s.params.features);
  for (int j = 0; j < half; ++j) {
    const double* w = s.omega.row(j).data();
    double t = 0.0;
    for (int i = 0; i < n; ++i) t += w[i] * x[i];
    phi[j] = a * std::cos(t);
    phi[half + j] = a * std::sin(t);
  }
}

// The square-root information update with the row [phi^T, y^T] (both overwritten, both finite):
// D Givens rotations zero phi into R, the same rotations carry y into u. Returns the product of
// the rotations' cosines, gamma: the rotations are an orthogonal Q with Q [R; phi^T] = [R'; 0],
// whose last row is [-gamma z^T, gamma] (z = R^-T phi), so y ends as e = gamma (y - z^T u), the
// a priori error scaled (QR recursive least squares; Haykin, Adaptive Filter Theory, ch. 15), and
// gamma^2 (1 + |z|^2) = 1.
ALM_SSGP_CLONES double rotate_in(State& s, double* __restrict phi, double* __restrict y) {
  const int d = s.params.features, m = s.params.n_out;
  double gamma = 1.0;
  for (int k = 0; k < d; ++k) {
    double* __restrict rk = s.R_row(k);
    const double xk = phi[k];
    if (xk == 0.0) continue;
    const double r = std::sqrt(rk[k] * rk[k] + xk * xk);
    const double c = rk[k] / r, sn = xk / r;
    gamma *= c;
    rk[k] = r;
    for (int j = k + 1; j < d; ++j) {
      const double a = rk[j], b = phi[j];
      rk[j] = c * a + sn * b;
      phi[j] = c * b - sn * a;
    }
    double* __restrict uk = s.u.row(k).data();
    for (int j = 0; j < m; ++j) {
      const double a = uk[j], b = y[j];
      uk[j] = c * a + sn * b;
      y[j] = c * b - sn * a;
    }
  }
  return gamma;
}

bool learn(State& s, const Eigen::VectorXd& x, const Eigen::VectorXd& y, bool count, Eigen::VectorXd* before) {
  const Params& p = s.params;
  s.phi.resize(p.features);
  s.yn.resize(p.n_out);
  features(s, x.data(), s.phi.data());
  for (int k = 0; k < p.n_out; ++k) s.yn[k] = (y[k] - s.mean_y[k]) / s.std_y[k];
  // Finite inputs can still give non-finite features (|omega x| beyond 1e308): such a sample is
  // refused before anything changes.
  if (!s.phi.allFinite() || !s.yn.allFinite()) {
    if (count) ++s.rejected;
    return false;
  }
  if (p.lambda < 1.0) {  // the mean z^T u does not change with the scaling: before is the same
    const double f = std::sqrt(p.lambda);
    for (double& v : s.R) v *= f;
    s.u *= f;
  }
  const double gamma = rotate_in(s, s.phi.data(), s.yn.data());
  if (before) {
    // the mean before, z^T u = y - e / gamma (standardised), without solving for z
    before->resize(p.n_out);
    for (int k = 0; k < p.n_out; ++k) (*before)[k] = y[k] - s.std_y[k] * s.yn[k] / gamma;
  }
  return true;
}

// z = R^-T phi by forward substitution, row by row of R (contiguous); returns |z|^2.
ALM_SSGP_CLONES double solve_transposed(const State& s, const double* phi, double* z) {
  const int d = s.params.features;
  for (int k = 0; k < d; ++k) z[k] = phi[k];
  double zz = 0.0;
  for (int k = 0; k < d; ++k) {
    const double* rk = s.R_row(k);
    const double zk = z[k] / rk[k];
    z[k] = zk;
    zz += zk * zk;
    for (int j = k + 1; j < d; ++j) z[j] -= rk[j] * zk;
  }
  return zz;
}

}  // namespace detail

using detail::State;

Model::Model(const Params& params) {
  params.validate();
  s_ = std::make_unique<State>();
  s_->params = params;
  s_->kappa = Eigen::VectorXd::Ones(params.n_out);
  if (params.refit_lag > 0) s_->refit.start();  // its worker, started now rather than in an update
}
Model::Model(const Model& o) : s_(std::make_unique<State>(*o.s_)) {}
Model& Model::operator=(const Model& o) {
  if (this != &o) s_ = std::make_unique<State>(*o.s_);
  return *this;
}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

const Params& Model::params() const { return s_->params; }
int Model::n_in() const { return s_->params.n_in; }
int Model::n_out() const { return s_->params.n_out; }
std::int64_t Model::n_data() const { return s_->n_data; }
bool Model::started() const { return s_->started; }
long Model::rejected_updates() const { return s_->rejected; }
std::vector<double> Model::length_scales() const { return s_->started ? s_->scales : std::vector<double>{}; }
double Model::signal_std() const { return s_->started ? s_->sf : s_->params.signal_std; }
double Model::noise_std() const { return s_->started ? s_->sn : s_->params.noise_std; }
Eigen::VectorXd Model::kappa() const { return s_->kappa; }
Eigen::VectorXd Model::output_mean() const { return s_->started ? s_->mean_y : Eigen::VectorXd(); }
Eigen::VectorXd Model::output_scale() const { return s_->started ? s_->std_y : Eigen::VectorXd(); }

namespace {

void check_sample(const State& s, std::span<const double> x, const Eigen::VectorXd* y) {
  if (static_cast<int>(x.size()) != s.params.n_in)
    throw Error("ssgp: input has " + std::to_string(x.size()) + " entries, the model takes " + std::to_string(s.params.n_in));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) throw Error("ssgp: input entry " + std::to_string(i) + " is not finite");
  if (y) {
    if (y->size() != s.params.n_out)
      throw Error("ssgp: output has " + std::to_string(y->size()) + " entries, the model gives " + std::to_string(s.params.n_out));
    for (Eigen::Index i = 0; i < y->size(); ++i)
      if (!std::isfinite((*y)[i])) throw Error("ssgp: output entry " + std::to_string(i) + " is not finite");
  }
}

}  // namespace

void Model::warm() const {
  const State& s = *s_;
  double sum = 0.0;
  for (double v : s.R) sum += v;
  sum += s.u.sum() + s.omega.sum() + s.mean_y.sum() + s.std_y.sum() + s.kappa.sum();
  volatile double sink = sum;  // read, not optimised away
  (void)sink;
}

Eigen::VectorXd Model::features(const Eigen::VectorXd& x) const {
  check_sample(*s_, {x.data(), static_cast<std::size_t>(x.size())}, nullptr);
  if (!s_->started) throw Error("ssgp: no features before the model has started (" + std::to_string(s_->params.init_samples) + " samples)");
  Eigen::VectorXd phi(s_->params.features);
  detail::features(*s_, x.data(), phi.data());
  return phi;
}

Eigen::VectorXd Model::update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  check_sample(*s_, {x.data(), static_cast<std::size_t>(x.size())}, &y);
  State& s = *s_;
  const bool lagged = s.params.refit_lag > 0;
  if (!s.freeing_x.empty()) detail::free_some_kept(s);
  if (s.fit_at > 0) {  // a fit is pending (refit_lag): swapped in before this sample, or going on
    if (static_cast<std::int64_t>(s.buffer_x.size()) >= s.fit_at + s.params.refit_lag)
      detail::finish_refit(s);
    else if (!s.refit.job)
      detail::launch_refit(s);  // a copy learning again: its own thread
  }
  if (!s.started) {
    Eigen::VectorXd before = predict(x).y;
    ++s.n_data;
    s.buffer_x.push_back(x);
    s.buffer_y.push_back(y);
    detail::publish_kept(s);
    if (s.fit_at == 0 && static_cast<int>(s.buffer_x.size()) >= s.params.init_samples) {
      if (lagged) {
        s.fit_at = static_cast<std::int64_t>(s.buffer_x.size());
        detail::launch_refit(s);
      } else {
        detail::start(s);
      }
    }
    return before;
  }
  // The prediction before comes out of the rotations (O(D) more); a refused sample changes
  // nothing, so predicting it after is predicting it before. The online scale needs the bound
  // before too (O(D^2) more, only with conf_rate > 0).
  Eigen::VectorXd before, sd_before;
  if (s.params.conf_rate > 0) sd_before = predict(x).std;
  ++s.n_data;
  const bool learned = detail::learn(s, x, y, true, &before);
  if (!learned) before = predict(x).y;
  if (learned && sd_before.size() > 0) {
    // adaptive conformal inference on ln kappa: 68.27 % of the residuals within kappa sigma
    constexpr double kMissRate = 0.3173, kLimit = 1000.0;
    const double eta = s.params.conf_rate;
    for (Eigen::Index k = 0; k < s.kappa.size(); ++k) {
      if (!std::isfinite(sd_before[k])) continue;
      const bool miss = std::abs(y[k] - before[k]) > sd_before[k];
      s.kappa[k] = std::clamp(s.kappa[k] * std::exp(eta * ((miss ? 1.0 : 0.0) - kMissRate)), 1.0 / kLimit, kLimit);
    }
  }
  if (s.next_refit > 0 || s.fit_at > 0) {
    s.buffer_x.push_back(x);
    s.buffer_y.push_back(y);
    detail::publish_kept(s);
    if (s.next_refit > 0 && lagged && static_cast<std::int64_t>(s.buffer_x.size()) >= s.next_refit) {
      s.fit_at = static_cast<std::int64_t>(s.buffer_x.size());
      s.next_refit = 0;
      detail::launch_refit(s);
    } else if (s.next_refit > 0 && static_cast<std::int64_t>(s.buffer_x.size()) >= s.next_refit) {
      detail::fit_and_rebuild(s, detail::kept_samples(s));
      s.next_refit = detail::next_refit(s.params, static_cast<std::int64_t>(s.buffer_x.size()));
      if (s.next_refit == 0) detail::release_kept(s);
    }
  }
  return before;
}

void Model::predict(std::span<const double> x, std::span<double> y, std::span<double> sd) const {
  const State& s = *s_;
  check_sample(s, x, nullptr);
  const int m = s.params.n_out;
  if (static_cast<int>(y.size()) != m || (!sd.empty() && static_cast<int>(sd.size()) != m))
    throw Error("ssgp: prediction buffers must hold " + std::to_string(m) + " entries");
  if (!s.started) {
    // the prior: the outputs' mean so far (0 before any sample), nothing known
    for (int k = 0; k < m; ++k) {
      double mean = 0.0;
      for (const auto& b : s.buffer_y) mean += b[k];
      y[static_cast<std::size_t>(k)] = s.buffer_y.empty() ? 0.0 : mean / static_cast<double>(s.buffer_y.size());
      if (!sd.empty()) sd[static_cast<std::size_t>(k)] = std::numeric_limits<double>::infinity();
    }
    return;
  }
  const int d = s.params.features;
  // Scratch on the stack for the usual sizes, else on the heap: const calls share no buffers.
  constexpr int kStack = 2048;
  double stack_buf[2 * kStack];
  std::vector<double> heap;
  double* phi = stack_buf;
  if (d > kStack) {
    heap.resize(2 * static_cast<std::size_t>(d));
    phi = heap.data();
  }
  double* z = phi + (d > kStack ? d : kStack);
  detail::features(s, x.data(), phi);
  const double zz = detail::solve_transposed(s, phi, z);
  for (int k = 0; k < m; ++k) {
    double mean = 0.0;
    for (int j = 0; j < d; ++j) mean += z[j] * s.u(j, k);
    y[static_cast<std::size_t>(k)] = s.mean_y[k] + s.std_y[k] * mean;
    if (!sd.empty()) sd[static_cast<std::size_t>(k)] = s.kappa[k] * s.std_y[k] * s.sn * std::sqrt(1.0 + zz);
  }
}

double Model::novelty(std::span<const double> x) const {
  const State& s = *s_;
  check_sample(s, x, nullptr);
  if (!s.started) return 1.0;
  const auto d = static_cast<std::size_t>(s.params.features);
  std::vector<double> phi(d), z(d);
  detail::features(s, x.data(), phi.data());
  const double zz = detail::solve_transposed(s, phi.data(), z.data());
  return std::isfinite(zz) ? zz / (1.0 + zz) : 1.0;
}

void Model::predict_jacobian(std::span<const double> x, std::span<double> y, std::span<double> J, std::span<double> sd,
                             std::span<double> J_sd) const {
  const State& s = *s_;
  const int n = s.params.n_in, m = s.params.n_out, d = s.params.features, half = d / 2;
  const auto nm = static_cast<std::size_t>(n) * static_cast<std::size_t>(m);
  if (J.size() != nm || (!J_sd.empty() && J_sd.size() != nm))
    throw Error("ssgp: Jacobian buffers must hold n_out x n_in = " + std::to_string(nm) + " entries");
  if (!J_sd.empty() && sd.empty()) throw Error("ssgp: the standard deviation's Jacobian needs the standard deviation's buffer");
  predict(x, y, sd);  // checks x and the other sizes
  std::fill(J.begin(), J.end(), 0.0);
  std::fill(J_sd.begin(), J_sd.end(), 0.0);
  if (!s.started) return;
  // dphi/dx_i: cos part -a sin(t_j) omega_ji, sin part a cos(t_j) omega_ji
  std::vector<double> phi(static_cast<std::size_t>(d)), z(static_cast<std::size_t>(d)), dcos(static_cast<std::size_t>(half)),
      dsin(static_cast<std::size_t>(half));
  detail::features(s, x.data(), phi.data());
  for (int j = 0; j < half; ++j) {
    dcos[static_cast<std::size_t>(j)] = -phi[static_cast<std::size_t>(half + j)];  // -a sin(t)
    dsin[static_cast<std::size_t>(j)] = phi[static_cast<std::size_t>(j)];          //  a cos(t)
  }
  // Back substitution R v = c for a D-vector c (in place), R packed by rows.
  auto back = [&](std::vector<double>& c) {
    for (int k = d - 1; k >= 0; --k) {
      const double* rk = s.R_row(k);
      double t = c[static_cast<std::size_t>(k)];
      for (int j = k + 1; j < d; ++j) t -= rk[j] * c[static_cast<std::size_t>(j)];
      c[static_cast<std::size_t>(k)] = t / rk[k];
    }
  };
  // (dphi/dx_i)^T c for a D-vector c
  auto along = [&](const std::vector<double>& c, int i) {
    double g = 0.0;
    for (int j = 0; j < half; ++j)
      g += s.omega(j, i) * (dcos[static_cast<std::size_t>(j)] * c[static_cast<std::size_t>(j)] +
                            dsin[static_cast<std::size_t>(j)] * c[static_cast<std::size_t>(half + j)]);
    return g;
  };
  // dy_k/dx = std_y (dphi/dx)^T R^-1 u_k
  std::vector<double> v(static_cast<std::size_t>(d));
  for (int k = 0; k < m; ++k) {
    for (int j = 0; j < d; ++j) v[static_cast<std::size_t>(j)] = s.u(j, k);
    back(v);
    for (int i = 0; i < n; ++i) J[static_cast<std::size_t>(k + i * m)] = s.std_y[k] * along(v, i);
  }
  if (J_sd.empty()) return;
  // std = std_y sn sqrt(1 + |z|^2), z = R^-T phi: dstd/dx = std_y sn q^T dphi/dx / sqrt(1 + |z|^2), q = R^-1 z
  const double zz = detail::solve_transposed(s, phi.data(), z.data());
  back(z);
  for (int i = 0; i < n; ++i) {
    const double g = along(z, i);
    for (int k = 0; k < m; ++k) J_sd[static_cast<std::size_t>(k + i * m)] = s.kappa[k] * s.std_y[k] * s.sn * g / std::sqrt(1.0 + zz);
  }
}

Prediction Model::predict(const Eigen::VectorXd& x) const {
  Prediction p;
  p.y.resize(s_->params.n_out);
  p.std.resize(s_->params.n_out);
  predict({x.data(), static_cast<std::size_t>(x.size())}, {p.y.data(), static_cast<std::size_t>(p.y.size())},
          {p.std.data(), static_cast<std::size_t>(p.std.size())});
  return p;
}

}  // namespace alm::ssgp
