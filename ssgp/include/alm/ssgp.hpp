// alm/ssgp.hpp — incremental sparse-spectrum Gaussian-process regression (I-SSGPR; Gijsberts &
// Metta 2013, "Real-time model learning using Incremental Sparse Spectrum Gaussian Process
// Regression", Neural Networks 41; features of Rahimi & Recht 2007 and Lázaro-Gredilla et al. 2010).
//
// The squared-exponential kernel k(x, x') = sf² exp(-½ Σᵢ (xᵢ - x'ᵢ)² / ℓᵢ²) is approximated
// by D basis functions: for D/2 frequencies ωⱼ ~ N(0, diag(1/ℓ²)) (fixed at the start from the
// seed), φ(x) = sf sqrt(2/D) [cos(ωⱼᵀx), sin(ωⱼᵀx)]ⱼ, so that φ(x)ᵀφ(x') → k(x, x') as D grows.
// The model is Bayesian linear regression on φ with the prior w ~ N(0, I) and noise sn²: with
// A = sn² I + Σₜ φₜφₜᵀ and bₘ = Σₜ φₜ yₜₘ, the posterior of output m has mean A⁻¹ bₘ and the
// prediction at x has mean φᵀA⁻¹bₘ and variance
//
//     σ²(x) = sn² + sn² φ(x)ᵀ A⁻¹ φ(x)           (noise plus the weights' uncertainty)
//
// (Gijsberts & Metta eq. 6-7 with their A = sn²/sf² I + ΦΦᵀ written for features that carry sf).
// All outputs share A. It is kept as its upper Cholesky factor R (RᵀR = A) together with
// u = R⁻ᵀ b (D x M): a sample is one row [φᵀ, y] added to the square-root information form and
// rotated in with D Givens rotations, O(D² + D M) per update; the same rotations update R and u
// (the rank-one Cholesky update of the paper, its right-hand side along). A prediction solves
// z = R⁻ᵀ φ (O(D²)): mean zᵀuₘ, variance sn² (1 + |z|²). Forgetting (lambda < 1) scales R and u
// by sqrt(lambda) before each update: old samples weigh lambda^age.
//
// Units: inputs as given; outputs are standardised per output by the mean and standard deviation
// of the samples the last fit saw (sf and sn are in those units), and predictions are given back
// in the caller's. Hyper-parameters: the length scales start from `length_scales` or, by
// default, from the inputs' spread (ℓᵢ = `length_scale_factor` × the standard deviation of input
// i), sf and sn from `signal_std` and `noise_std`; with `fit_hyper` (the default) they are then
// fitted by maximising the exact GP's marginal likelihood (Rasmussen & Williams 2006, eq. 5.8;
// iRprop-, at most 100 steps; sf kept in [0.1, 10] and sn in [noise_std_min, 2] standardised units
// (0.01 by default), each length scale at or above length_scale_min where it is given; on at
// most 300 of the samples, evenly spaced, since each step costs O(n^3)).
//
// Refits: a fit on the first samples sees only where the robot started — an input that has not
// varied yet looks irrelevant and gets a long length scale, and the model then extrapolates
// confidently along it. So the fit is redone as the data grow: at init_samples, 2 init_samples,
// 4 init_samples, ... up to `refit_until` samples (25,600 by default; with fit_hyper only), each
// time on all samples so far: new standardisation, new hyper-parameters, new frequencies (from
// the same seed, scaled by the new length scales) and the posterior rebuilt from every sample at
// once (A = sn² I + ΦᵀΦ by blocks, its Cholesky factor, u = R⁻ᵀΦᵀY; the per-sample update's
// weights with forgetting), O(n D² + D³), and the fit, 100 steps of O(300³): over a
// 20,000-sample stream of 21 inputs the refits cost five times the per-sample updates, in steps
// of up to 0.8 s (bench/ssgp_bench). Until the last refit the model keeps every sample (n (N + M)
// numbers, saved with it); then it frees them and costs O(D²) a sample from then on. With
// `refit_lag` L > 0 the fits run beside the updates instead of inside one of them (Params).
//
// Until the first init_samples samples have arrived the model buffers them and predicts the prior
// (the outputs' mean so far; variance +inf: nothing is known); then it fits, draws the
// frequencies and learns the buffered samples.
//
// Thread safety: const calls may run on several threads at once; update needs exclusive access.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace alm::ssgp {

/// Every error of this library (bad parameters, sizes, values, files); the model is unchanged.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Params {
  int n_in = 1;
  int n_out = 1;
  int features = 500;              ///< D, the number of basis functions (cos and sin of D/2 frequencies); even, >= 2
  double signal_std = 1.0;         ///< sf, in standardised output units
  double noise_std = 0.1;          ///< sn, in standardised output units
  /// the fit's floor on sn, in standardised output units, in (0, 2): below it the posterior of
  /// noise-free simulated samples amplifies rounding. A model of D features cannot follow every
  /// detail a 300-sample exact GP can, and what it cannot follow acts as noise on the samples
  /// it learns: a floor near noise_std's 0.1 keeps the fit from claiming a precision the
  /// features do not have.
  double noise_std_min = 0.01;
  std::vector<double> length_scales;  ///< (N) ℓ; empty: from the inputs' spread
  double length_scale_factor = 1.0;   ///< ℓᵢ = factor × std of input i, when length_scales is empty
  /// (N, or empty: none) the shortest length scale each input may have, at the start and in
  /// every fit. An input that barely varies in the samples (a joint the movement hardly moves)
  /// would otherwise start from its tiny spread, and the likelihood then rewards a scale shorter
  /// still: the model tells samples apart by that input's noise-sized differences and predicts
  /// nonsense a hair away from them. By name: N numbers, or "" for none.
  std::vector<double> length_scale_min;
  int init_samples = 100;          ///< samples that set the output standardisation (and the length scales)
  bool fit_hyper = true;           ///< fit length scales, sf and sn to the samples (marginal likelihood) at the start and at each refit
  std::int64_t refit_until = 25600;  ///< with fit_hyper, refit when the samples reach init_samples x 2, x 4, ... up to this many; <= init_samples: only at the start
  /// 0: each fit (the start's and every refit) is made inside the update that makes it due, a
  /// stall of up to ~0.8 s (D = 500, 21 inputs, 25,600 samples). L > 0: the fit runs on a thread
  /// of its own on the samples kept when it fell due, while the model goes on learning and
  /// predicting with what it has; the L samples that arrive meanwhile are learned into the new
  /// posterior too, and it is swapped in just before sample due + L is learned. The boundary is
  /// fixed in samples, so the same samples give the same model whatever the threads' timing;
  /// the update that reaches it waits only if the fit is not done by then. The next refit falls
  /// due at the first doubling after the swap.
  std::int64_t refit_lag = 0;
  /// (N each, or both empty) the box of inputs the fits learn from: the output standardisation,
  /// the length scales' starting point and the hyper-parameter fit use only the kept samples
  /// inside [fit_lo, fit_hi] (all of them when fewer than 20 lie inside); the posterior learns
  /// every sample. A box around the task keeps a runaway trial from stretching the length
  /// scales. -inf and inf leave an input open. By name: fit_region, 2N numbers (fit_lo, then
  /// fit_hi), or "" for none.
  std::vector<double> fit_lo, fit_hi;
  double lambda = 1.0;             ///< forgetting factor in (0, 1]; 1: none
  std::uint64_t seed = 1;          ///< of the frequencies
  /// eta of the bound's online scale, in [0, 1]: each output's sigma is kappa times the
  /// posterior's, kappa learned by adaptive conformal inference on ln kappa (Gibbs & Candes 2021,
  /// as LWPR's calibrated bound) from the residuals of the predictions made before each update:
  /// a residual beyond kappa sigma raises it by e^(eta 0.6827), one within lowers it by
  /// e^(-eta 0.3173), so that 68.27 % fall within; clipped to [1/1000, 1000]. 0: off (kappa 1)
  double conf_rate = 0.0;

  /// Throws Error naming the first bad parameter.
  void validate() const;
  /// Sets a parameter by its name (the members' names, and fit_region; length_scales as N
  /// numbers separated by commas or spaces, fit_region as 2N or none). Throws Error naming it and saying what it takes.
  void set(const std::string& name, const std::string& value);
  /// The names set() takes, in the order above.
  static const std::vector<std::string>& names();
};

struct Prediction {
  Eigen::VectorXd y;    ///< (M) mean
  Eigen::VectorXd std;  ///< (M) predictive standard deviation (noise included); +inf before the model starts
};

class Model {
 public:
  explicit Model(const Params& params);
  Model(const Model&);
  Model& operator=(const Model&);
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  const Params& params() const;
  int n_in() const;
  int n_out() const;
  std::int64_t n_data() const;   ///< samples learned (buffered ones included)
  bool started() const;          ///< the scales are fixed and the features drawn
  long rejected_updates() const; ///< updates refused because they would have made the model non-finite

  /// Learns (x (N), y (M)); returns the prediction for x just before (mean). Throws Error on
  /// wrong sizes or non-finite values, leaving the model unchanged.
  Eigen::VectorXd update(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
  Prediction predict(const Eigen::VectorXd& x) const;
  /// The same without allocating (M entries each), for a control loop; std may be empty.
  void predict(std::span<const double> x, std::span<double> y, std::span<double> std) const;

  /// The prediction and its derivatives by x: J = dy/dx and J_std = dstd/dx, M x N stored column
  /// by column (J[m + i M] = dy_m/dx_i, as lwpr::Model::predict_jacobian); std and J_std may be
  /// empty. O(D^2 M + D N M). Before the start J is 0, std +inf and J_std 0. Throws Error on wrong
  /// sizes or a non-finite x.
  void predict_jacobian(std::span<const double> x, std::span<double> y, std::span<double> J, std::span<double> std = {},
                        std::span<double> J_std = {}) const;

  /// How new x is to the posterior, in [0, 1): the weights' share of the predictive variance,
  /// u = |z|^2 / (1 + |z|^2) with z = R^-T phi(x): near 0 where the samples pin the weights
  /// along phi(x), near 1 where they say nothing about it. 1 before the start. O(D^2). Throws
  /// Error on a wrong size or a non-finite x.
  double novelty(std::span<const double> x) const;
  /// The length scales in use (empty before the model starts).
  std::vector<double> length_scales() const;
  /// sf and sn in use (the parameters', or the fitted ones once started with fit_hyper).
  double signal_std() const;
  double noise_std() const;
  /// (M) the bound's online scale in use (all 1 with conf_rate 0).
  Eigen::VectorXd kappa() const;
  /// The outputs' standardisation in use, y_std = (y - mean) / scale (empty before the start).
  Eigen::VectorXd output_mean() const;
  Eigen::VectorXd output_scale() const;
  /// Reads, once, every number a prediction reads (R, u, the frequencies, the standardisation),
  /// so that a model copied on another thread is in this thread's caches before its first
  /// prediction. Changes nothing; O(D^2).
  void warm() const;
  /// The basis functions at x (D), as the model uses them (for tests and analysis).
  Eigen::VectorXd features(const Eigen::VectorXd& x) const;

  /// For each batch (columns of x, N rows, each standing for `weight` samples), the predictive
  /// variance that learning it would remove, summed over the points `reference` (columns) and
  /// the outputs, in the caller's squared output units. Exact for the posterior as it is
  /// (forgetting aside): with z = R^-T phi, Z = R^-T Phi_batch and A' = A + weight Phi Phi^T,
  ///   sigma^2(r) - sigma'^2(r) = sn^2 weight (Z^T z_r)^T (I + weight Z^T Z)^-1 (Z^T z_r)
  /// (the Woodbury identity), per output times its scale^2. O(D^2 (n + R) + n^2 D + n D R) for n
  /// columns. All zero before the start (no posterior yet). Throws Error on a wrong number of rows
  /// or a non-finite value. With `weighted`, also each batch's sum with every reference point's
  /// reduction weighted by its variance now over the reference's mean variance.
  std::vector<double> variance_reduction(const std::vector<std::pair<Eigen::MatrixXd, double>>& batches, const Eigen::MatrixXd& reference,
                                         std::vector<double>* weighted = nullptr) const;

  /// ALM's SSGP text format: a header line, the parameters, the standardisation, the frequencies,
  /// R and u, written exactly (shortest round-trip digits). Crash-safe (temporary file, rename).
  void save(const std::string& path) const;
  std::string to_text() const;
  /// Reads a file written by save(); checks the header and version, every size against the
  /// parameters, every number finite, R upper triangular with a positive diagonal. Throws Error
  /// naming the file and the line.
  static Model load(const std::string& path);
  static Model from_text(const std::string& text, const std::string& where);
  /// Whether text starts like a file save() writes.
  static bool looks_like(const std::string& text);

  struct State;

 private:
  std::unique_ptr<State> s_;
};

}  // namespace alm::ssgp
