// I-SSGPR (alm/ssgp.hpp): the features, the square-root information update, prediction.
#include "alm/ssgp.hpp"

#include "state.hpp"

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

void start(State& s) {
  const Params& p = s.params;
  const int n = p.n_in, m = p.n_out, d = p.features;
  const auto count = static_cast<double>(s.buffer_x.size());
  // The outputs' standardisation (and the inputs' spread) from the buffered samples.
  s.mean_y = Eigen::VectorXd::Zero(m);
  s.std_y = Eigen::VectorXd::Ones(m);
  Eigen::VectorXd mean_x = Eigen::VectorXd::Zero(n), var_x = Eigen::VectorXd::Zero(n);
  for (std::size_t t = 0; t < s.buffer_x.size(); ++t) {
    mean_x += s.buffer_x[t];
    s.mean_y += s.buffer_y[t];
  }
  if (count > 0) {
    mean_x /= count;
    s.mean_y /= count;
  }
  Eigen::VectorXd var_y = Eigen::VectorXd::Zero(m);
  for (std::size_t t = 0; t < s.buffer_x.size(); ++t) {
    var_x += (s.buffer_x[t] - mean_x).cwiseAbs2();
    var_y += (s.buffer_y[t] - s.mean_y).cwiseAbs2();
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
      // An input that did not vary in the first samples gets the scale 1: it will be wide or
      // narrow depending on the units, and the user can set length_scales.
      const double sd = std::sqrt(var_x[i]);
      s.scales[static_cast<std::size_t>(i)] = sd > 0 && std::isfinite(sd) ? p.length_scale_factor * sd : 1.0;
    }
  }
  s.sf = p.signal_std;
  s.sn = p.noise_std;
  if (p.fit_hyper && s.buffer_x.size() >= 2) {
    Eigen::MatrixXd Y(static_cast<Eigen::Index>(s.buffer_y.size()), m);
    for (std::size_t t = 0; t < s.buffer_y.size(); ++t) Y.row(static_cast<Eigen::Index>(t)) = (s.buffer_y[t] - s.mean_y).cwiseQuotient(s.std_y).transpose();
    Hyper h0;
    h0.ell = s.scales;
    h0.sf = s.sf;
    h0.sn = s.sn;
    // The exact GP costs O(n^3) a step: at most kMaxHyperSamples of the buffer, evenly spaced.
    std::vector<Eigen::VectorXd> X = s.buffer_x;
    if (X.size() > kMaxHyperSamples) {
      std::vector<Eigen::VectorXd> sub;
      Eigen::MatrixXd Ysub(static_cast<Eigen::Index>(kMaxHyperSamples), m);
      for (std::size_t k = 0; k < kMaxHyperSamples; ++k) {
        const std::size_t t = k * X.size() / kMaxHyperSamples;
        sub.push_back(X[t]);
        Ysub.row(static_cast<Eigen::Index>(k)) = Y.row(static_cast<Eigen::Index>(t));
      }
      X.swap(sub);
      Y = Ysub;
    }
    const Hyper h = fit_hyper(X, Y, h0, 100);
    s.scales = h.ell;
    s.sf = h.sf;
    s.sn = h.sn;
  }
  draw_frequencies(s);
  s.R.assign(static_cast<std::size_t>(d) * static_cast<std::size_t>(d + 1) / 2, 0.0);
  for (int k = 0; k < d; ++k) s.R_row(k)[k] = s.sn;
  s.u = RowMatrix::Zero(d, m);
  s.started = true;
  std::vector<Eigen::VectorXd> bx, by;
  bx.swap(s.buffer_x);
  by.swap(s.buffer_y);
  for (std::size_t t = 0; t < bx.size(); ++t) learn(s, bx[t], by[t]);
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
// D Givens rotations zero phi into R, the same rotations carry y into u.
ALM_SSGP_CLONES void rotate_in(State& s, double* __restrict phi, double* __restrict y) {
  const int d = s.params.features, m = s.params.n_out;
  for (int k = 0; k < d; ++k) {
    double* __restrict rk = s.R_row(k);
    const double xk = phi[k];
    if (xk == 0.0) continue;
    const double r = std::sqrt(rk[k] * rk[k] + xk * xk);
    const double c = rk[k] / r, sn = xk / r;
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
}

void learn(State& s, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Params& p = s.params;
  s.phi.resize(p.features);
  s.yn.resize(p.n_out);
  features(s, x.data(), s.phi.data());
  for (int k = 0; k < p.n_out; ++k) s.yn[k] = (y[k] - s.mean_y[k]) / s.std_y[k];
  // Finite inputs can still give non-finite features (|omega x| beyond 1e308): such a sample is
  // refused before anything changes.
  if (!s.phi.allFinite() || !s.yn.allFinite()) {
    ++s.rejected;
    return;
  }
  if (p.lambda < 1.0) {
    const double f = std::sqrt(p.lambda);
    for (double& v : s.R) v *= f;
    s.u *= f;
  }
  rotate_in(s, s.phi.data(), s.yn.data());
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

Eigen::VectorXd Model::features(const Eigen::VectorXd& x) const {
  check_sample(*s_, {x.data(), static_cast<std::size_t>(x.size())}, nullptr);
  if (!s_->started) throw Error("ssgp: no features before the model has started (" + std::to_string(s_->params.init_samples) + " samples)");
  Eigen::VectorXd phi(s_->params.features);
  detail::features(*s_, x.data(), phi.data());
  return phi;
}

Eigen::VectorXd Model::update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  check_sample(*s_, {x.data(), static_cast<std::size_t>(x.size())}, &y);
  Eigen::VectorXd before = predict(x).y;
  State& s = *s_;
  ++s.n_data;
  if (!s.started) {
    s.buffer_x.push_back(x);
    s.buffer_y.push_back(y);
    if (static_cast<int>(s.buffer_x.size()) >= s.params.init_samples) detail::start(s);
    return before;
  }
  detail::learn(s, x, y);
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
    if (!sd.empty()) sd[static_cast<std::size_t>(k)] = s.std_y[k] * s.sn * std::sqrt(1.0 + zz);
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
