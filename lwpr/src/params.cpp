// Hyper-parameters: defaults of the reference library, validation, setting by name.
#include "alm/lwpr.hpp"
#include "linear_prior.hpp"

#include <Eigen/Cholesky>

#include <alm/io/excerpt.hpp>

#include <charconv>
#include <cstdio>
#include <cmath>
#include <string>

namespace alm::lwpr {

Params::Params(int n_in_, int n_out_) : n_in(n_in_), n_out(n_out_) {
  if (n_in < 1 || n_out < 1 || n_in > kMaxDimension || n_out > kMaxDimension) {
    throw Error("lwpr: n_in and n_out must be in [1, " + std::to_string(kMaxDimension) + "] (got n_in=" + std::to_string(n_in) +
                ", n_out=" + std::to_string(n_out) + ")");
  }
  norm_in = Eigen::VectorXd::Ones(n_in);
  norm_out = Eigen::VectorXd::Ones(n_out);
  init_D = 25.0 * Eigen::MatrixXd::Identity(n_in, n_in);
  init_alpha = Eigen::MatrixXd::Constant(n_in, n_in, 50.0);
}

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& why) { throw Error("lwpr: parameter '" + key + "' " + why); }

std::string shortest(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void check_range(const char* key, double v, double lo, double hi, bool lo_open, bool hi_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok) {
    bad(key,
        "must be in " + std::string(lo_open ? "(" : "[") + shortest(lo) + ", " + shortest(hi) + (hi_open ? ")" : "]") + " (got " + shortest(v) + ")");
  }
}

// Ranges outside of which a parameter has no physical meaning and only breaks the arithmetic
// as well: scales of inputs and outputs, metrics, learning rates, penalties; forgetting
// factors below 0.5 (a memory of less than two samples).
constexpr double kMinScale = 1e-30, kMaxScale = 1e30, kMaxRate = 1e10, kMaxPenalty = 1e6, kMinLambda = 0.5;

bool is_diagonal(const Eigen::MatrixXd& A) {
  for (int j = 0; j < A.cols(); ++j)
    for (int i = 0; i < A.rows(); ++i)
      if (i != j && A(i, j) != 0.0) return false;
  return true;
}

std::vector<double> parse_numbers(const std::string& key, std::string_view text) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (true) {
    std::size_t comma = text.find(',', pos);
    std::string_view tok = text.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
    while (!tok.empty() && (tok.front() == ' ' || tok.front() == '\t')) tok.remove_prefix(1);
    while (!tok.empty() && (tok.back() == ' ' || tok.back() == '\t')) tok.remove_suffix(1);
    double v = 0;
    auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (tok.empty() || ec != std::errc() || ptr != tok.data() + tok.size()) {
      bad(key, "expects numbers, got '" + io::excerpt(text) + "'");
    }
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  return out;
}

double parse_scalar(const std::string& key, std::string_view text) {
  auto v = parse_numbers(key, text);
  if (v.size() != 1) bad(key, "expects one number, got '" + io::excerpt(text) + "'");
  return v[0];
}

bool parse_flag(const std::string& key, std::string_view text) {
  if (text == "1" || text == "true" || text == "on" || text == "yes") return true;
  if (text == "0" || text == "false" || text == "off" || text == "no") return false;
  bad(key, "expects 0/1/true/false, got '" + io::excerpt(text) + "'");
}

Eigen::VectorXd parse_vector(const std::string& key, std::string_view text, int n) {
  auto v = parse_numbers(key, text);
  if (v.size() == 1) return Eigen::VectorXd::Constant(n, v[0]);
  if (static_cast<int>(v.size()) != n) {
    bad(key, "expects 1 or " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), n);
}

// One number: spherical (init_D) or constant (init_alpha); N numbers: diagonal; N*N: row-major.
Eigen::MatrixXd parse_matrix(const std::string& key, std::string_view text, int n, bool spherical) {
  auto v = parse_numbers(key, text);
  const auto count = static_cast<int>(v.size());
  if (count == 1) {
    return spherical ? Eigen::MatrixXd(v[0] * Eigen::MatrixXd::Identity(n, n)) : Eigen::MatrixXd::Constant(n, n, v[0]);
  }
  if (count == n) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    if (!spherical) A.setConstant(v[0]);  // off-diagonal learning rates take the first value
    for (int i = 0; i < n; ++i) A(i, i) = v[i];
    return A;
  }
  if (count == n * n) {
    Eigen::MatrixXd A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = v[i * n + j];
    return A;
  }
  bad(key, "expects 1, " + std::to_string(n) + " or " + std::to_string(n * n) + " numbers, got " + std::to_string(count));
}

}  // namespace

void Params::validate() const {
  if (n_in < 1 || n_out < 1) throw Error("lwpr: n_in and n_out must be >= 1");
  if (norm_in.size() != n_in) bad("norm_in", "must have n_in = " + std::to_string(n_in) + " entries");
  if (norm_out.size() != n_out) bad("norm_out", "must have n_out = " + std::to_string(n_out) + " entries");
  for (int i = 0; i < n_in; ++i) check_range("norm_in", norm_in[i], kMinScale, kMaxScale, false, false);
  for (int i = 0; i < n_out; ++i) check_range("norm_out", norm_out[i], kMinScale, kMaxScale, false, false);
  if (init_D.rows() != n_in || init_D.cols() != n_in) bad("init_D", "must be n_in x n_in");
  if (init_alpha.rows() != n_in || init_alpha.cols() != n_in) bad("init_alpha", "must be n_in x n_in");
  if (!init_D.allFinite()) bad("init_D", "must be finite");
  if (init_D.cwiseAbs().maxCoeff() > kMaxScale) bad("init_D", "must have entries of at most " + shortest(kMaxScale) + " in size");
  if ((init_D - init_D.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + init_D.cwiseAbs().maxCoeff())) {
    bad("init_D", "must be symmetric");
  }
  Eigen::LLT<Eigen::MatrixXd> llt(init_D);
  if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().array() > 0).all()) {
    bad("init_D", "must be positive definite");
  }
  if (diag_only && !is_diagonal(init_D)) bad("init_D", "must be diagonal when diag_only is on");
  for (int j = 0; j < n_in; ++j)
    for (int i = 0; i <= j; ++i) check_range("init_alpha", init_alpha(i, j), 0, kMaxRate, true, false);
  check_range("w_gen", w_gen, 0, 1, true, true);
  check_range("w_prune", w_prune, 0, 1, true, false);
  check_range("penalty", penalty, 0, kMaxPenalty, false, false);
  check_range("meta_rate", meta_rate, 0, kMaxRate, true, false);
  check_range("init_lambda", init_lambda, kMinLambda, 1, false, false);
  check_range("final_lambda", final_lambda, kMinLambda, 1, false, false);
  check_range("tau_lambda", tau_lambda, 0, 1, false, false);
  check_range("init_S2", init_S2, kMinScale, kMaxScale, false, false);
  check_range("add_threshold", add_threshold, 0, kMaxScale, true, false);
  if (confidence_model != ConfidenceModel::calibrated && confidence_model != ConfidenceModel::reference) {
    bad("confidence_model", "must be calibrated or reference");
  }
  check_range("conf_prior", conf_prior, 0, kMaxPenalty, true, false);
  check_range("conf_lambda", conf_lambda, kMinLambda, 1, false, false);
  check_range("conf_rate", conf_rate, 0, 1, false, false);
  check_range("conf_extrapolation", conf_extrapolation, 0, kMaxPenalty, false, false);
  if (conf_extrapolation > 0 && confidence_model != ConfidenceModel::calibrated)
    bad("conf_extrapolation", "applies to the calibrated bound only (confidence_model = calibrated)");
  if (linear_blend && !(conf_extrapolation > 0)) bad("linear_blend", "needs the linear prior of conf_extrapolation > 0");
  if (linear_residual) {
    if (!(conf_extrapolation > 0)) bad("linear_residual", "needs the linear prior of conf_extrapolation > 0");
    if (linear_blend) bad("linear_residual", "cannot be on with linear_blend (one of the two)");
    if (n_in > detail::LinearPrior::kMaxInputs)
      bad("linear_residual", "needs n_in <= " + std::to_string(detail::LinearPrior::kMaxInputs) + " (the linear prior is off above; n_in is " + std::to_string(n_in) + ")");
  }
}

const std::vector<std::string>& Params::names() {
  static const std::vector<std::string> n = {"norm_in",   "norm_out",      "init_D", "init_alpha",       "w_gen",       "w_prune",      "penalty",
                                             "diag_only", "update_D",      "meta",   "meta_rate",        "init_lambda", "final_lambda", "tau_lambda",
                                             "init_S2",   "add_threshold", "kernel", "confidence_model", "conf_prior",  "conf_lambda",  "conf_rate",
                                             "conf_extrapolation", "linear_blend", "linear_residual"};
  return n;
}

void Params::set(std::string_view key_view, std::string_view value) {
  const std::string key(key_view);
  if (key == "norm_in")
    norm_in = parse_vector(key, value, n_in);
  else if (key == "norm_out")
    norm_out = parse_vector(key, value, n_out);
  else if (key == "init_D")
    init_D = parse_matrix(key, value, n_in, true);
  else if (key == "init_alpha")
    init_alpha = parse_matrix(key, value, n_in, false);
  else if (key == "w_gen")
    w_gen = parse_scalar(key, value);
  else if (key == "w_prune")
    w_prune = parse_scalar(key, value);
  else if (key == "penalty")
    penalty = parse_scalar(key, value);
  else if (key == "diag_only")
    diag_only = parse_flag(key, value);
  else if (key == "update_D")
    update_D = parse_flag(key, value);
  else if (key == "meta")
    meta = parse_flag(key, value);
  else if (key == "meta_rate")
    meta_rate = parse_scalar(key, value);
  else if (key == "init_lambda")
    init_lambda = parse_scalar(key, value);
  else if (key == "final_lambda")
    final_lambda = parse_scalar(key, value);
  else if (key == "tau_lambda")
    tau_lambda = parse_scalar(key, value);
  else if (key == "init_S2")
    init_S2 = parse_scalar(key, value);
  else if (key == "add_threshold")
    add_threshold = parse_scalar(key, value);
  else if (key == "kernel") {
    if (value == "gaussian" || value == "Gaussian")
      kernel = Kernel::gaussian;
    else if (value == "bisquare" || value == "BiSquare")
      kernel = Kernel::bisquare;
    else
      bad(key, "expects gaussian or bisquare, got '" + io::excerpt(value) + "'");
  } else if (key == "confidence_model") {
    if (value == "calibrated")
      confidence_model = ConfidenceModel::calibrated;
    else if (value == "reference")
      confidence_model = ConfidenceModel::reference;
    else
      bad(key, "expects calibrated or reference, got '" + io::excerpt(value) + "'");
  } else if (key == "conf_prior")
    conf_prior = parse_scalar(key, value);
  else if (key == "conf_lambda")
    conf_lambda = parse_scalar(key, value);
  else if (key == "conf_rate")
    conf_rate = parse_scalar(key, value);
  else if (key == "conf_extrapolation")
    conf_extrapolation = parse_scalar(key, value);
  else if (key == "linear_blend")
    linear_blend = parse_flag(key, value);
  else if (key == "linear_residual")
    linear_residual = parse_flag(key, value);
  else {
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw Error("lwpr: unknown parameter '" + io::excerpt(key) + "' (known: " + known + ")");
  }
}

}  // namespace alm::lwpr
