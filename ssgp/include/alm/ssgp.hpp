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
// of the first `init_samples` samples (sf and sn are in those units), and predictions are given
// back in the caller's. Hyper-parameters: the length scales start from `length_scales` or, by
// default, from the inputs' spread (ℓᵢ = `length_scale_factor` × the standard deviation of input
// i over the first `init_samples` samples), sf and sn from `signal_std` and `noise_std`; with
// `fit_hyper` (the default) they are then fitted to those samples by maximising the exact GP's
// marginal likelihood (Rasmussen & Williams 2006, eq. 5.8; iRprop-, at most 100 steps; sf kept in
// [0.1, 10] and sn in [0.01, 2] standardised units; on at most 300 of those samples, evenly
// spaced, since each step costs O(n^3)), and fixed from then on. Until those samples have arrived the model buffers them and predicts the prior
// (the outputs' mean so far; variance +inf: nothing is known); then it fixes the scales, draws the
// frequencies and learns the buffered samples in order.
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
  std::vector<double> length_scales;  ///< (N) ℓ; empty: from the inputs' spread
  double length_scale_factor = 1.0;   ///< ℓᵢ = factor × std of input i, when length_scales is empty
  int init_samples = 100;          ///< samples that set the output standardisation (and the length scales)
  bool fit_hyper = true;           ///< at the start, fit length scales, sf and sn to the first samples (marginal likelihood)
  double lambda = 1.0;             ///< forgetting factor in (0, 1]; 1: none
  std::uint64_t seed = 1;          ///< of the frequencies

  /// Throws Error naming the first bad parameter.
  void validate() const;
  /// Sets a parameter by its name (the members' names; length_scales as N numbers separated by
  /// commas or spaces). Throws Error naming it and saying what it takes.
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

  /// The length scales in use (empty before the model starts).
  std::vector<double> length_scales() const;
  /// sf and sn in use (the parameters', or the fitted ones once started with fit_hyper).
  double signal_std() const;
  double noise_std() const;
  /// The outputs' standardisation in use, y_std = (y - mean) / scale (empty before the start).
  Eigen::VectorXd output_mean() const;
  Eigen::VectorXd output_scale() const;
  /// The basis functions at x (D), as the model uses them (for tests and analysis).
  Eigen::VectorXd features(const Eigen::VectorXd& x) const;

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
