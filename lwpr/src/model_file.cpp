// ALM's own model file, its reader and writer together so that they are read against each other
// (over 400 lines on purpose): a line-oriented text format that stores every double exactly
// (shortest round-trip decimal), names every field, and ends with a checksum line so that
// truncated or altered files are refused.
//
//   alm-lwpr 2
//   name <percent-encoded text, or ->
//   n_in <N>
//   n_out <M>
//   kernel gaussian|bisquare
//   confidence_model calibrated|reference
//   <model fields, one per line: key value...>        (fields.hpp, matrices row by row)
//   <ALM's model fields: the calibrated bound's, the diagnostics>
//   output <d> <K>
//   n_pruned <count>
//   kappa <kappa>
//   field <R>
//   <field fields, one per line, then ALM's>
//   ...
//   end <FNV-1a 64 of every byte before this line, hex>
//
// Version 1 (before the calibrated bound) had no confidence_model, ALM model fields, kappa
// or ALM field fields; such files still load, with those estimated (estimate_calibration).
#include "fields.hpp"
#include "linear_residual.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/excerpt.hpp>
#include <alm/io/gzip.hpp>

#include <Eigen/Cholesky>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string_view>
#include <system_error>

namespace alm::lwpr::detail {

Field blank_field(int n, int R) {
  Field f;
  f.n_reg = R;
  for (auto* m : {&f.D, &f.M, &f.alpha, &f.h, &f.b}) m->setZero(n, n);
  for (auto* v : {&f.c, &f.mean_x, &f.var_x}) v->setZero(n);
  for (auto* m : {&f.SXresYres, &f.SSXres, &f.U, &f.P}) m->setZero(n, R);
  for (auto* v : {&f.beta, &f.SSs2, &f.SSYres, &f.H, &f.r, &f.sum_w, &f.sum_e_cv2, &f.n_data, &f.lambda, &f.s}) {
    v->setZero(R);
  }
  return f;
}

namespace {

struct FiniteCheck {
  const std::string& where;
  std::string scope;
  void fail(const char* name) const { throw Error(where + ": " + scope + "'" + name + "' holds a value that is not finite"); }
  void integer(const char*, std::int64_t&) {}
  void flag(const char*, bool&) {}
  void scalar(const char* name, double& v) {
    if (!std::isfinite(v)) fail(name);
  }
  void vector(const char* name, Eigen::VectorXd& v, int) {
    if (!v.allFinite()) fail(name);
  }
  void matrix(const char* name, Eigen::MatrixXd& v, int, int) {
    if (!v.allFinite()) fail(name);
  }
};

}  // namespace

void finish_load(Model::State& m, const std::string& where) {
  try {
    m.params.validate();
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  if (m.n_data < 0) throw Error(where + ": 'n_data' is negative");
  visit_model_fields(m, FiniteCheck{where, ""});
  visit_alm_model_fields(m, FiniteCheck{where, ""});
  if (!(m.var_y.array() >= 0).all()) throw Error(where + ": 'var_y' must be >= 0");
  if (m.rejected_updates < 0) throw Error(where + ": 'rejected_updates' is negative");
  if (m.lin.on()) {
    visit_linear_prior(m, FiniteCheck{where, ""});
    if (m.lin.n < 0) throw Error(where + ": 'linear_n' is negative");
    if (!(m.lin.sse.array() >= 0).all()) throw Error(where + ": 'linear_sse' must be >= 0");
    if (!(m.lin.P.diagonal().array() > 0).all() || m.lin.P != m.lin.P.transpose())
      throw Error(where + ": 'linear_P' must be symmetric with a positive diagonal");
    if (!(m.lin.Pm.diagonal().array() > 0).all() || m.lin.Pm != m.lin.Pm.transpose())
      throw Error(where + ": 'linear_Pm' must be symmetric with a positive diagonal");
  }
  const int n = m.params.n_in;
  for (std::size_t d = 0; d < m.outputs.size(); ++d) {
    Output& o = m.outputs[d];
    if (!(o.kappa >= 1e-3 && o.kappa <= 1e3)) {
      throw Error(where + ": output " + std::to_string(d) + ": 'kappa' must be within [0.001, 1000]");
    }
    for (std::size_t k = 0; k < o.fields.size(); ++k) {
      Field& f = o.fields[k];
      const std::string scope = "output " + std::to_string(d) + ", field " + std::to_string(k) + ": ";
      visit_field_fields(f, n, f.w, FiniteCheck{where, scope});
      visit_alm_field_fields(f, FiniteCheck{where, scope});
      if (m.params.linear_residual) visit_residual_field_fields(f, FiniteCheck{where, scope});
      if (f.err_s2 < 0 || f.err_w < 0 || f.prior_w < 0 || !(f.err_w + f.prior_w > 0)) {
        throw Error(where + ": " + scope + "'err_s2', 'err_w', 'prior_w' must be >= 0, and 'err_w' + 'prior_w' > 0");
      }
      f.w_at = m.n_data;
      if (f.n_reg < 1 || f.n_reg > n) {
        throw Error(where + ": " + scope + "nReg = " + std::to_string(f.n_reg) + " is outside [1, " + std::to_string(n) + "]");
      }
      if (!(f.SSs2.array() > 0).all()) throw Error(where + ": " + scope + "'SSs2' must be positive");
      if (!(f.lambda.array() > 0).all() || !(f.lambda.array() <= 1).all()) {
        throw Error(where + ": " + scope + "'lambda' must be in (0, 1]");
      }
      if (m.params.diag_only && !f.D.isDiagonal(0.0)) {
        throw Error(where + ": " + scope + "'D' is not diagonal but diag_only is on");
      }
    }
  }
  m.derive();
  rebuild_geometry(m);
}

void check_declared_size(const std::string& where, std::size_t file_bytes, int n_in, int n_out) {
  const double N = n_in, M = n_out;
  const double least = 2.0 * (3.0 * N * N + 2.0 * M);
  if (static_cast<double>(file_bytes) < least) {
    throw Error(where + ": declares " + std::to_string(n_in) + " inputs and " + std::to_string(n_out) + " outputs, which take at least " +
                std::to_string(static_cast<long long>(least)) + " bytes; the file has " + std::to_string(file_bytes) + " (truncated or not a model)");
  }
}

void write_atomically(const std::string& path, const std::string& text) {
  try {
    io::write_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw Error(e.what());
  }
}

std::string read_file(const std::string& path) {
  try {
    return io::read_text(path);  // a gzip-compressed file inflated
  } catch (const std::runtime_error& e) {
    throw Error(e.what());
  }
}

namespace {

constexpr const char* kMagic = "alm-lwpr";
// Version 3 is version 2 with the line conf_extrapolation after confidence_model; version 4 adds
// the linear prior after the model's statistics (linear_n, linear_P, linear_W, linear_sse; none at
// N > 64, where the prior is off). A model without the extrapolation term (conf_extrapolation = 0)
// is written as version 2, as before; one of version 3 is read with its linear prior empty.
// Version 5 is version 4 with the line linear_blend after conf_extrapolation, written only where
// it is on. Version 6 is version 5 with the line linear_residual after linear_blend, written only
// where linear_residual is on (its fields hold the linear prior's residual). Version 7 is version
// 6 with each field's lin0 and lin_beta after its calibration statistics, where linear_residual
// is on; one of version 6 is read as if its prior had never moved (residual_as_if_unmoved).
// Version 8 is version 7 with linear_Pm after linear_P and linear_Ww after linear_W (the
// prediction's weights have their own ridge; linear_prior.hpp), written for every model with the
// extrapolation term, with its lines conf_extrapolation, linear_blend and linear_residual; one of
// versions 4 to 7 is read with Pm derived from P (mean_inverse_from) and Ww = W.
constexpr int kVersion = 8;

constexpr std::uint64_t kFnvBasis = 1469598103934665603ull;

// Pm from P, for a linear prior learned before its weights had their own ridge (formats 4 to 7):
// P^-1 = lambda I + sum z z^T, so Pm = (P^-1 + (lambda_mean - lambda) I)^-1, made symmetric bit
// for bit as the recursion keeps it. The weights stay those of the weak ridge and act from then
// on as the recursion's prior mean. False where P is not positive definite.
bool mean_inverse_from(const Eigen::MatrixXd& P, Eigen::MatrixXd& Pm) {
  using LP = detail::LinearPrior;
  const Eigen::Index N1 = P.rows();
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return false;
  Eigen::MatrixXd G = llt.solve(Eigen::MatrixXd::Identity(N1, N1));
  G = 0.5 * (G + G.transpose());
  G.diagonal().array() += LP::kMeanLambda - LP::kLambda;
  const Eigen::LLT<Eigen::MatrixXd> g(G);
  if (g.info() != Eigen::Success) return false;
  Pm = g.solve(Eigen::MatrixXd::Identity(N1, N1));
  Pm = (0.5 * (Pm + Pm.transpose())).eval();
  return Pm.allFinite() && (Pm.diagonal().array() > 0).all();
}

// FNV-1a over s, continuing from h (kFnvBasis to start): the checksum of a text made in pieces.
std::uint64_t fnv1a(std::uint64_t h, std::string_view s) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void put_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string encode_name(const std::string& s) {
  if (s.empty()) return "-";
  std::string out;
  const char* hex = "0123456789ABCDEF";
  for (unsigned char c : s) {
    if (c > 32 && c < 127 && c != '%' && c != '-')
      out += static_cast<char>(c);
    else if (c == '-' && !out.empty())
      out += '-';
    else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

struct Writer {
  std::string& out;
  void key(const char* name) { out += name; }
  void integer(const char* name, std::int64_t& v) {
    key(name);
    out += ' ';
    out += std::to_string(v);
    out += '\n';
  }
  void flag(const char* name, bool& v) {
    key(name);
    out += v ? " 1\n" : " 0\n";
  }
  void scalar(const char* name, double& v) {
    key(name);
    out += ' ';
    put_double(out, v);
    out += '\n';
  }
  void vector(const char* name, Eigen::VectorXd& v, int len) {
    key(name);
    for (int i = 0; i < len; ++i) {
      out += ' ';
      put_double(out, v[i]);
    }
    out += '\n';
  }
  void matrix(const char* name, Eigen::MatrixXd& m, int rows, int cols) {
    key(name);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) {
        const double v = m(i, j);
        if (v == 0.0 && !std::signbit(v)) {
          out += " 0";  // what to_chars writes, without the call: most of a diagonal metric
        } else {
          out += ' ';
          put_double(out, v);
        }
      }
    out += '\n';
  }
};

// An upper bound on the bytes a Writer appends for what it visits (a double takes at most 24
// characters and a separator), so that the text is allocated once: grown by doubling, a
// model's tens of megabytes were copied and faulted in several times over.
struct SizeBound {
  std::size_t bytes = 0;
  void line(std::size_t numbers) { bytes += 32 + 25 * numbers; }
  void integer(const char*, std::int64_t&) { line(1); }
  void flag(const char*, bool&) { line(1); }
  void scalar(const char*, double&) { line(1); }
  void vector(const char*, Eigen::VectorXd&, int len) { line(static_cast<std::size_t>(len)); }
  void matrix(const char*, Eigen::MatrixXd&, int rows, int cols) { line(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)); }
};

// Reads the format line by line; every message names the file and line.
class Reader {
 public:
  Reader(std::string_view text, std::string path) : text_(text), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& why) const { throw Error(path_ + ":" + std::to_string(line_no_) + ": " + why); }

  // Next line, split into its key and the rest.
  void next(const char* expected_key) {
    if (pos_ >= text_.size()) {
      ++line_no_;
      fail(std::string("file ends before '") + expected_key + "' (truncated?)");
    }
    std::size_t nl = text_.find('\n', pos_);
    if (nl == std::string_view::npos) nl = text_.size();
    line_start_ = pos_;
    line_ = text_.substr(pos_, nl - pos_);
    pos_ = nl + 1;
    ++line_no_;
    std::size_t sp = line_.find(' ');
    std::string_view key = line_.substr(0, sp);
    rest_ = sp == std::string_view::npos ? std::string_view() : line_.substr(sp + 1);
    if (key != expected_key) {
      fail(std::string("expected '") + expected_key + "', found '" + io::excerpt(key) + "'");
    }
  }

  std::size_t line_start() const { return line_start_; }
  std::string_view rest() const { return rest_; }

  template <class T>
  T number(const char* name) {
    while (!rest_.empty() && rest_.front() == ' ') rest_.remove_prefix(1);
    std::size_t end = rest_.find(' ');
    std::string_view tok = rest_.substr(0, end);
    T v{};
    auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (tok.empty() || r.ec != std::errc() || r.ptr != tok.data() + tok.size()) {
      fail(std::string("'") + name + "': expected a number, found '" + io::excerpt(tok) + "'");
    }
    rest_ = end == std::string_view::npos ? std::string_view() : rest_.substr(end);
    return v;
  }

  void done(const char* name) {
    while (!rest_.empty() && rest_.front() == ' ') rest_.remove_prefix(1);
    if (!rest_.empty()) fail(std::string("'") + name + "' has more values than expected");
  }

  // Visitor interface (fields.hpp).
  void integer(const char* name, std::int64_t& v) {
    next(name);
    v = number<std::int64_t>(name);
    done(name);
  }
  void flag(const char* name, bool& v) {
    next(name);
    const int i = number<int>(name);
    if (i != 0 && i != 1) fail(std::string("'") + name + "' must be 0 or 1");
    v = i == 1;
    done(name);
  }
  void scalar(const char* name, double& v) {
    next(name);
    v = number<double>(name);
    done(name);
  }
  void vector(const char* name, Eigen::VectorXd& v, int len) {
    next(name);
    v.resize(len);
    for (int i = 0; i < len; ++i) v[i] = number<double>(name);
    done(name);
  }
  void matrix(const char* name, Eigen::MatrixXd& m, int rows, int cols) {
    next(name);
    m.resize(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = number<double>(name);
    done(name);
  }

 private:
  std::string_view text_;
  std::string path_;
  std::size_t pos_ = 0, line_start_ = 0;
  int line_no_ = 0;
  std::string_view line_, rest_;
};

std::string decode_name(const Reader& rd, std::string_view s) {
  if (s == "-") return {};
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    unsigned v = 0;
    if (i + 2 >= s.size()) rd.fail("'name' has a broken escape");
    auto r = std::from_chars(s.data() + i + 1, s.data() + i + 3, v, 16);
    if (r.ec != std::errc() || r.ptr != s.data() + i + 3) rd.fail("'name' has a broken escape");
    out += static_cast<char>(v);
    i += 2;
  }
  return out;
}

}  // namespace

}  // namespace alm::lwpr::detail

namespace alm::lwpr {

using namespace detail;

namespace {

// The text of a model in the order the reader expects, handed to put in pieces of about `piece`
// bytes (a whole field at a time), and its checksum computed as the pieces go: save() writes a
// model of tens of megabytes through one small buffer, to_text() collects the same bytes.
void produce_text(Model::State& m, std::size_t piece, const std::function<void(std::string_view)>& put) {
  if (m.predicts_only) throw Error("lwpr: cannot write a copy made for prediction only (copy_for_prediction)");
  std::string out;
  out.reserve(piece + 1024 + 64 * m.outputs.size() + m.name.size() * 3);
  std::uint64_t sum = kFnvBasis;
  auto flush = [&] {
    sum = fnv1a(sum, out);
    put(out);
    out.clear();
  };
  const bool extrapolates = m.params.conf_extrapolation != 0.0;
  const bool residual = m.params.linear_residual;
  out += std::string(kMagic) + " " + std::to_string(extrapolates ? 8 : 2) + "\n";
  out += "name " + encode_name(m.name) + "\n";
  out += "n_in " + std::to_string(m.params.n_in) + "\n";
  out += "n_out " + std::to_string(m.params.n_out) + "\n";
  out += std::string("kernel ") + (m.params.kernel == Kernel::gaussian ? "gaussian" : "bisquare") + "\n";
  out += std::string("confidence_model ") + (m.params.confidence_model == ConfidenceModel::calibrated ? "calibrated" : "reference") + "\n";
  Writer w{out};
  if (extrapolates) w.scalar("conf_extrapolation", m.params.conf_extrapolation);
  if (extrapolates) w.flag("linear_blend", m.params.linear_blend);
  if (extrapolates) w.flag("linear_residual", m.params.linear_residual);
  visit_model_fields(m, w);
  visit_alm_model_fields(m, w);
  if (m.lin.on()) visit_linear_prior(m, w);
  for (std::size_t d = 0; d < m.outputs.size(); ++d) {
    Output& o = m.outputs[d];
    out += "output " + std::to_string(d) + " " + std::to_string(o.fields.size()) + "\n";
    out += "n_pruned " + std::to_string(o.n_pruned) + "\n";
    w.scalar("kappa", o.kappa);
    for (Field& f : o.fields) {
      out += "field " + std::to_string(f.n_reg) + "\n";
      double act = last_activation(f, m.n_data);
      visit_field_fields(f, m.params.n_in, act, w);
      visit_alm_field_fields(f, w);
      if (residual) visit_residual_field_fields(f, w);
      if (out.size() >= piece) flush();
    }
  }
  flush();
  char end[48];
  std::snprintf(end, sizeof end, "end %016llx\n", static_cast<unsigned long long>(sum));
  put(end);
}

}  // namespace

void Model::save(const std::string& path) const {
  // through a buffer of 1 MB: the whole text would be one more copy of the model in memory, and
  // its fresh pages cost more than writing it
  try {
    io::write_atomically(path, io::Producer([&](const std::function<void(std::string_view)>& put) { produce_text(*s_, 1 << 20, put); }));
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const Error*>(&e)) throw;
    throw Error(e.what());
  }
}

std::string Model::to_text() const {
  State& m = *s_;  // visitors take references; the writer only reads
  if (m.predicts_only) throw Error("lwpr: cannot write a copy made for prediction only (copy_for_prediction)");
  SizeBound bound;
  visit_model_fields(m, bound);
  visit_alm_model_fields(m, bound);
  if (m.lin.on()) visit_linear_prior(m, bound);
  for (Output& o : m.outputs)
    for (Field& f : o.fields) {
      double act = 0.0;
      visit_field_fields(f, m.params.n_in, act, bound);
      visit_alm_field_fields(f, bound);
      if (m.params.linear_residual) visit_residual_field_fields(f, bound);
      bound.line(1);
    }
  std::string text;
  text.reserve(bound.bytes + 1024 + 64 * m.outputs.size() + m.name.size() * 3);
  produce_text(m, std::numeric_limits<std::size_t>::max(), [&](std::string_view piece) { text += piece; });
  return text;
}

Model Model::load(const std::string& path) { return load_alm_text(read_file(path), path); }

Model Model::load_alm_text(const std::string& text, const std::string& path) {
  Reader rd(text, path);
  rd.next(kMagic);
  const int version = rd.number<int>("version");
  if (version < 1 || version > kVersion) {
    rd.fail("unsupported format version " + std::to_string(version) + " (this ALM reads 1 to " + std::to_string(kVersion) + ")");
  }
  const bool alm_fields = version >= 2;
  rd.next("name");
  const std::string name = decode_name(rd, rd.rest());
  rd.next("n_in");
  const int n_in = rd.number<int>("n_in");
  rd.next("n_out");
  const int n_out = rd.number<int>("n_out");
  if (n_in < 1 || n_out < 1 || n_in > Params::kMaxDimension || n_out > Params::kMaxDimension) rd.fail("implausible n_in/n_out");
  check_declared_size(path, text.size(), n_in, n_out);
  rd.next("kernel");
  Params p(n_in, n_out);
  if (rd.rest() == "gaussian")
    p.kernel = Kernel::gaussian;
  else if (rd.rest() == "bisquare")
    p.kernel = Kernel::bisquare;
  else
    rd.fail("unknown kernel '" + std::string(rd.rest()) + "'");
  if (alm_fields) {
    rd.next("confidence_model");
    if (rd.rest() == "calibrated")
      p.confidence_model = ConfidenceModel::calibrated;
    else if (rd.rest() == "reference")
      p.confidence_model = ConfidenceModel::reference;
    else
      rd.fail("unknown confidence_model '" + io::excerpt(rd.rest()) + "'");
  }
  if (version >= 3) rd.scalar("conf_extrapolation", p.conf_extrapolation);
  if (version >= 5) rd.flag("linear_blend", p.linear_blend);
  if (version >= 6) rd.flag("linear_residual", p.linear_residual);

  auto st = std::make_unique<State>(p);
  st->name = name;
  visit_model_fields(*st, rd);
  if (alm_fields) visit_alm_model_fields(*st, rd);
  // a model of format 3 starts its linear prior afresh (as one whose term was just switched on)
  if (version >= 4 && st->lin.on()) {
    visit_linear_prior(*st, rd, version >= 8);
    if (version < 8) {
      if (!mean_inverse_from(st->lin.P, st->lin.Pm)) rd.fail("'linear_P' is not positive definite");
      // residual_variance takes the weights' penalty off the objective: add it, so that what is
      // left is the objective as before
      for (Eigen::Index d = 0; d < st->lin.W.cols(); ++d) st->lin.sse[d] += detail::LinearPrior::kMeanLambda * st->lin.W.col(d).squaredNorm();
      st->lin.Ww = st->lin.W;  // the weak ridge's weights: no bias term until it learns again
    }
  }
  for (int d = 0; d < n_out; ++d) {
    rd.next("output");
    const int dd = rd.number<int>("output");
    const long long K = rd.number<long long>("output");
    if (dd != d || K < 0 || K > 100000000) rd.fail("bad output header");
    rd.done("output");
    Output& o = st->outputs[static_cast<std::size_t>(d)];
    rd.next("n_pruned");
    o.n_pruned = rd.number<int>("n_pruned");
    rd.done("n_pruned");
    if (alm_fields) rd.scalar("kappa", o.kappa);
    for (long long k = 0; k < K; ++k) {
      rd.next("field");
      const int R = rd.number<int>("field");
      rd.done("field");
      if (R < 1 || R > n_in) rd.fail("nReg " + std::to_string(R) + " outside [1, n_in]");
      Field f = blank_field(n_in, R);
      visit_field_fields(f, n_in, f.w, rd);
      if (alm_fields) visit_alm_field_fields(f, rd);
      if (version >= 7 && p.linear_residual) visit_residual_field_fields(f, rd);
      o.fields.push_back(std::move(f));
    }
  }
  rd.next("end");
  const std::size_t body = rd.line_start();
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(fnv1a(kFnvBasis, std::string_view(text).substr(0, body))));
  if (rd.rest() != sum) rd.fail("checksum mismatch: the file was altered or damaged");

  if (!alm_fields) estimate_calibration(*st);
  if (version < 7 && p.linear_residual && st->lin.on()) residual_as_if_unmoved(*st);
  finish_load(*st, path);
  Model model(st->params);
  model.s_ = std::move(st);
  return model;
}

Model Model::load_any(const std::string& path) { return from_text(read_file(path), path); }

Model Model::from_text(const std::string& text, const std::string& name, Format format) {
  if (format == Format::alm) return load_alm_text(text, name);
  if (format == Format::xml) return load_xml_text(text, name);
  std::size_t i = 0;
  while (i < text.size() && i < 64 && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (text.compare(i, 1, "<") == 0) return load_xml_text(text, name);
  return load_alm_text(text, name);
}

}  // namespace alm::lwpr
