// alm/lwpr.hpp — Locally Weighted Projection Regression with confidence bounds.
//
// LWPR (Vijayakumar, D'Souza & Schaal, "Incremental Online Learning in High Dimensions",
// Neural Computation 17(12), 2005) learns y = f(x) online from a stream of samples. It keeps,
// for every output dimension, a set of receptive fields (RFs): local linear models fitted by
// incremental partial least squares (PLS), each weighted by a kernel
//
//     w_k = exp(-1/2 (x - c_k)^T D_k (x - c_k))                         (Gaussian, eq. 2.1)
//     w_k = (1 - q/4)^2 for q = (x - c_k)^T D_k (x - c_k) < 4, else 0   (BiSquare)
//
// and blended as y = sum_k w_k y_k / sum_k w_k (eq. 2.2). Every field adapts its distance
// metric D_k = M_k^T M_k by stochastic leave-one-out cross-validation, optionally with
// second-order (IDBD) meta learning of the rates. The parameters, their names and defaults
// follow the reference LWPR library (Klanke, Vijayakumar & Schaal, "A Library for Locally
// Weighted Projection Regression", JMLR 9, 2008), and models read and write its XML format.
//
// Confidence bound, over the trustworthy fields whose activation exceeds the cutoff (+infinity
// where there is none); Prediction::conf holds sigma in output units. Two models
// (docs/confidence.md derives both):
//
//   reference (thesis eq. 4.4, the reference library's bound):
//     sigma^2 = sum_k w_k (y - y_k)^2 / (sum_k w_k)^2 + sum_k w_k sigma_k^2 / (sum_k w_k)^2
//     sigma_k^2 = sum_e_cv2_k / (sum_w_k - SSp_k) * (1 + w_k sum_r s_r^2 / SSs2_r)
//
//   calibrated (the default): the blend read as a mixture of the local models, each with a
//   Student-t predictive error learned from the model's own residuals before every update, a
//   prior that keeps young fields wide, and an online (adaptive conformal) scale kappa:
//     sigma^2 = kappa^2 (sum_k w_k (y - y_k)^2 + sum_k w_k t_k^2 s_k^2 (1 + w_k sum_r s_r^2 / SSs2_r)) / sum_k w_k
//     s_k^2 = (nu_0 s_0^2 + E_k) / (nu_0 + W_k),   t_k = t quantile factor for nu_0 + W_k dof
//
// so that the error lies within sigma about 68 % of the time, within 2 sigma about 95 %.
//
// Units: inputs are divided by norm_in and outputs by norm_out before learning; everything a
// caller passes or receives is in the caller's units. Shapes are written N = n_in, M = n_out.
//
// Threads: all const member functions (predict, jacobian, inspection, save) may be called from
// several threads at once and never write to the model. predict() never allocates for
// N <= 2048 (with conf_extrapolation, and novelty(), N <= 1365), predict_jacobian() for N <= 409
// (beyond that they use one heap buffer per call);
// the convenience overloads that return Eigen vectors do allocate. update() needs exclusive
// access.
//
// Errors: invalid parameters, vectors of the wrong size, NaN or infinite values and unreadable
// model files throw alm::lwpr::Error with a message naming what was wrong. A refused update
// leaves the model exactly as it was.
//
// Numerical safety: no sequence of finite samples puts a value that is not finite into a model.
// A receptive field whose update would leave one (or a metric that is not positive definite)
// keeps its previous state, the rest of the update goes on, and diagnostics() counts it.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace alm::lwpr {

/// Every error this library reports: bad parameters, sizes, values and files.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Kernel { gaussian, bisquare };

/// Which bound Prediction::conf reports (see the top of this file and docs/confidence.md).
enum class ConfidenceModel { calibrated, reference };

/// Hyper-parameters, with the reference library's defaults. Build with Params(n_in, n_out),
/// change what you need, then hand to Model (which validates them once).
struct Params {
  /// Largest n_in and n_out accepted (every field stores several N x N matrices).
  static constexpr int kMaxDimension = 10000;

  Params(int n_in, int n_out);

  int n_in;                       ///< N, input dimension (>= 1)
  int n_out;                      ///< M, output dimension (>= 1)
  Eigen::VectorXd norm_in;        ///< (N) inputs are divided by this; in [1e-30, 1e30]. Default 1.
  Eigen::VectorXd norm_out;       ///< (M) outputs are divided by this; in [1e-30, 1e30]. Default 1.
  Eigen::MatrixXd init_D;         ///< (N x N) distance metric of new RFs, symmetric positive definite, entries <= 1e30. Default 25 I.
  Eigen::MatrixXd init_alpha;     ///< (N x N) learning rates of the metric updates, in (0, 1e10]. Default 50.
  double w_gen = 0.1;             ///< a new RF is made where no RF is activated above this, in (0, 1)
  double w_prune = 1.0;           ///< of two RFs both activated above this, the wider is pruned, in (0, 1]
  double penalty = 1e-6;          ///< gamma, penalty on the size of D in the cross-validation cost, in [0, 1e6]
  bool diag_only = true;          ///< adapt only the diagonal of D
  bool update_D = true;           ///< adapt D at all
  bool meta = false;              ///< second-order (IDBD) meta learning of init_alpha
  double meta_rate = 250;         ///< meta learning rate, in (0, 1e10]
  double init_lambda = 0.999;     ///< initial forgetting factor, in [0.5, 1]
  double final_lambda = 0.99999;  ///< final forgetting factor, in [0.5, 1]
  double tau_lambda = 0.9999;     ///< lambda <- tau lambda + (1 - tau) final_lambda after each update, in [0, 1]
  double init_S2 = 1e-10;         ///< initial PLS sufficient statistic SSs2, in [1e-30, 1e30]
  double add_threshold = 0.5;     ///< a PLS projection is added when the CV error falls below this ratio, in (0, 1e30]
  Kernel kernel = Kernel::gaussian;
  ConfidenceModel confidence_model = ConfidenceModel::calibrated;  ///< the bound conf reports
  double conf_prior = 1;                                           ///< nu_0, pseudo-samples of the prior on a field's error variance
                                                                   ///< (s_0^2: the variance of the outputs seen so far), in (0, 1e6]
  double conf_lambda = 0.999;                                      ///< forgetting factor of the fields' residual statistics E_k, W_k, in [0.5, 1]
  double conf_rate = 0.01;                                         ///< eta, step of the online scale ln kappa per sample, >= 0 (0: kappa stays 1)
  /// a, the calibrated bound's prior on what a field does along the directions its samples
  /// never moved along, in [0, 1e6] (0: off, the bound as without it): each field's variance at
  /// x gains a tau_k^2 max(0, |x_R|^2 - V_k), with tau_k^2 the mean squared slope of its
  /// predicting projections, x_R the part of x they leave unexplained and V_k its mean over the
  /// field's samples (docs/confidence.md, "Extrapolation"); 1: slopes there like those seen.
  /// With a > 0 the bound also never exceeds the outputs' spread about the prediction, and
  /// where no field predicts the prediction is a global linear model's (recursive least squares
  /// of y on x / norm_in and 1 over every sample learned since the term was switched on, once it
  /// has seen more than 2 (N + 1); at N <= 64) with its Bayesian predictive bound, or before
  /// that the outputs' mean so far with their spread. Calibrated bound only; not in the
  /// reference's XML format.
  double conf_extrapolation = 0;
  /// With conf_extrapolation > 0: where fields predict as well, the prediction and bound are the
  /// product of the fields' and the linear prior's (each output's two predictions weighted by
  /// their inverse variances: y = (y_f s_l^2 + y_l s_f^2) / (s_f^2 + s_l^2), sigma^2 = s_f^2 s_l^2 /
  /// (s_f^2 + s_l^2)), so that where the fields' bound is wide the linear prior decides (off:
  /// the fields' prediction, as LWPR's; docs/confidence.md, "Extrapolation").
  bool linear_blend = false;
  /// With conf_extrapolation > 0 (at N <= 64; not with linear_blend): the fields learn what the
  /// linear prior leaves, y - y_lin(x) with y_lin the prior as it stood before the sample, and
  /// where fields predict the prediction is y_lin(x) plus theirs, the bound theirs (of the
  /// residual). Off a movement the fields' local models then extrapolate a residual rather than
  /// the torque itself (docs/confidence.md, "Extrapolation"). Where no field predicts, as
  /// without it. Fixed once the model has learned: set_params refuses to switch it, or to
  /// restart the linear prior, on a model with data; not in the reference's XML format.
  bool linear_residual = false;

  /// Throws Error naming the first parameter that is out of range.
  void validate() const;

  /// Sets one parameter from text, by its name above. Scalars take a number, flags take
  /// 0/1/true/false, kernel takes gaussian/bisquare, confidence_model takes calibrated/reference.
  /// norm_in/norm_out take one number (all
  /// dimensions) or one per dimension, comma-separated. init_D and init_alpha take one number
  /// (init_D = v I, init_alpha = v everywhere), N numbers (a diagonal) or N*N (row-major).
  /// Throws Error naming the key for unknown keys and unparsable values; the range is checked
  /// by validate().
  void set(std::string_view key, std::string_view value);

  /// Names set() accepts.
  static const std::vector<std::string>& names();
};

/// One receptive field, as seen from outside (a copy; for inspection and plots).
struct FieldInfo {
  Eigen::VectorXd centre;    ///< (N) c, in input units
  Eigen::MatrixXd metric;    ///< (N x N) D, in the normalised units x / norm_in
  int pls_dim = 0;           ///< number of PLS projections R
  double n_data = 0;         ///< (forgetting-weighted) number of samples seen by the first projection
  bool trustworthy = false;  ///< has seen more than 2N samples; only such fields predict
};

/// What the learner noticed about itself (Model::diagnostics()).
struct Diagnostics {
  /// Updates not applied: a receptive field's update that would have left a value that is not
  /// finite or a metric that is not positive definite (the field keeps its previous state), a
  /// sample whose normalised values are not finite, statistics that would overflow.
  std::int64_t rejected_updates = 0;
  Eigen::VectorXd conf_scale;  ///< (M) kappa, the online scale of the calibrated bound
  Eigen::VectorXd mean_y;      ///< (M) mean of the outputs learned so far
  Eigen::VectorXd var_y;       ///< (M) their variance (s_0^2 of the calibrated bound, in output units)
};

class Model {
 public:
  /// Validates params (throws Error) and makes an empty model.
  explicit Model(const Params& params);
  ~Model();
  Model(const Model&);
  Model& operator=(const Model&);
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;

  /// Makes `into` a copy of this model that predicts as it does, bit for bit (predict,
  /// predict_jacobian, novelty, activations, field, diagnostics), without what only learning
  /// reads: each field's metric learning state (M, its learning rates and traces) and its PLS
  /// sufficient statistics, about four fifths of a field at N = 21. Reuses `into`'s memory.
  /// `into` then refuses update(), save(), to_text() and save_xml() (lwpr::Error). On itself: nothing.
  void copy_for_prediction(Model& into) const;
  /// A copy made by copy_for_prediction (it cannot learn or be saved).
  bool predicts_only() const;
  /// Reads, once and in order, every number a prediction may read (the distance pass's arrays,
  /// each field's local model and bound statistics), so that a model copied on another thread is
  /// in this thread's caches before its first prediction. Changes nothing; O(the model's size).
  void warm() const;

  const Params& params() const;
  /// Replaces the hyper-parameters of a model that may already hold fields (dimensions must
  /// match; validated). New values apply from the next update on.
  void set_params(const Params& params);

  int n_in() const;
  int n_out() const;

  /// Learns one sample. x: (N), y: (M). Writes into y_pred (M, or empty to skip) the
  /// prediction the model made for x just before this update, that is predict(x, 0.001).
  /// Throws Error on wrong sizes or non-finite values, leaving the model unchanged.
  void update(std::span<const double> x, std::span<const double> y, std::span<double> y_pred = {});
  Eigen::VectorXd update(const Eigen::VectorXd& x, const Eigen::VectorXd& y);

  /// Predicts y(x) from the trustworthy fields whose activation exceeds cutoff (in [0, 1)).
  /// y: (M). conf: (M) or empty, one standard deviation of eq. 4.4, +infinity where no field
  /// is trustworthy and active. max_w: (M) or empty, the largest activation of any field of that
  /// output (trustworthy or not). Outputs with no active field predict 0 (with
  /// conf_extrapolation > 0: the global linear model's prediction, or the outputs' mean so far
  /// until it has enough samples, with the prior's bound; see Params::conf_extrapolation).
  void predict(std::span<const double> x, std::span<double> y, std::span<double> conf = {}, std::span<double> max_w = {},
               double cutoff = 0.001) const;

  struct Prediction {
    Eigen::VectorXd y;      ///< (M)
    Eigen::VectorXd conf;   ///< (M) sigma of eq. 4.4
    Eigen::VectorXd max_w;  ///< (M)
  };
  Prediction predict(const Eigen::VectorXd& x, double cutoff = 0.001) const;

  /// Prediction with its Jacobian J = dy/dx, (M x N) column-major in J (size M*N), and
  /// optionally the confidence and its Jacobian dconf/dx (M x N, column-major), as the
  /// reference library's predict_J / predict_JcJ. Empty spans skip the optional outputs.
  void predict_jacobian(std::span<const double> x, std::span<double> y, std::span<double> J, std::span<double> conf = {},
                        std::span<double> J_conf = {}, double cutoff = 0.001) const;

  // --- inspection -------------------------------------------------------------------------
  int num_fields(int out) const;          ///< RFs of output `out`
  std::vector<int> num_fields() const;    ///< (M) RFs per output
  FieldInfo field(int out, int k) const;  ///< k-th RF of output `out`
  /// The fields of output `out` that x activates above `cutoff`, trustworthy or not, in the
  /// order predict() visits them: which fields a sample at x would teach (for analysis and for
  /// choosing what to learn next). Throws Error on a wrong size or a non-finite x.
  struct Activation {
    int field = 0;             ///< its index (field(out, k))
    double w = 0;              ///< its activation at x
    double n_data = 0;         ///< the samples it has seen (FieldInfo::n_data)
    bool trustworthy = false;  ///< whether it predicts yet
  };
  void activations(std::span<const double> x, int out, std::vector<Activation>& active, double cutoff = 0.001) const;
  /// How far x lies from what the fields that predict there have seen, per output (M), in
  /// [0, 1]: over the trustworthy fields active above `cutoff`, rho = sum_k w_k |x_R,k|^2 /
  /// sum_k w_k V_k, with x_R,k the part of x (normalised, less the field's mean) that the field's
  /// predicting PLS projections leave unexplained and V_k its mean over the field's own samples
  /// (the inputs' weighted variance less what the projections carry, sum_r |p_r|^2 SSs2_r /
  /// sum_w_r: PLS's squared prediction error, the Q statistic of process monitoring); the result
  /// is rho / (1 + rho): about 1/2 where x is like the field's samples, near 1 off them (a
  /// direction the field's data never moved along). 1 where no trustworthy field is active.
  /// A field fitted to one movement extrapolates its local linear model along the directions
  /// that movement spans, and its bound cannot see a query that leaves them; this can.
  /// Throws Error on a wrong size or a non-finite x.
  void novelty(std::span<const double> x, std::span<double> out, double cutoff = 0.001) const;
  std::int64_t n_data() const;            ///< samples learned so far
  Diagnostics diagnostics() const;
  int n_pruned(int out) const;  ///< RFs pruned so far for output `out`
  const std::string& name() const;
  void set_name(std::string name);

  // --- model files ------------------------------------------------------------------------
  /// ALM's own text format: exact (every double round-trips), versioned and checksummed.
  /// Written to a temporary file and renamed, so a crash never leaves a half-written model.
  void save(const std::string& path) const;
  /// What save() writes, as text in memory (from_text reads it back exactly).
  std::string to_text() const;
  static Model load(const std::string& path);
  /// The reference library's XML format (its doc/lwpr_xml.dtd), written with full precision.
  /// It has no place for the calibrated bound's statistics and the diagnostics: a model read
  /// from XML estimates them from the reference's statistics (docs/confidence.md).
  void save_xml(const std::string& path) const;
  static Model load_xml(const std::string& path);
  /// Picks the format from the content (XML or ALM).
  static Model load_any(const std::string& path);
  /// The same from a file's content in memory; `name` stands for the file in messages.
  enum class Format { detect, alm, xml };
  static Model from_text(const std::string& text, const std::string& name = "(text)", Format format = Format::detect);

  struct State;  // learned state and derived caches, private to the implementation

 private:
  static Model load_alm_text(const std::string& text, const std::string& name);
  static Model load_xml_text(const std::string& text, const std::string& name);
  std::unique_ptr<State> s_;
};

}  // namespace alm::lwpr
