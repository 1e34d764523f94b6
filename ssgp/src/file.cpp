// ALM's SSGP text format. One item per line, "name value ..."; numbers in shortest round-trip
// form, so that a loaded model predicts bit for bit as the saved one:
//
//   alm-ssgp 3
//   n_in N / n_out M / features D / signal_std / noise_std / length_scale_factor / init_samples /
//   fit_hyper / refit_until / fit_region (2N numbers: fit_lo then fit_hi, or "-") / lambda / seed /
//   length_scales (N numbers or "-") / n_data / rejected / started 0|1
//   if started:  scales (N), sf, sn, mean_y (M), std_y (M), then "omega" and D/2 lines of N numbers,
//                "R" and D lines (line k: R(k, k..D-1)), "u" and D lines of M numbers
//   buffer B, then B lines of N + M numbers (x, y): before the start the buffered samples, after it
//                the samples kept for the next refit (none once no refit is due)
//   version 4 and 5: conf_rate, kappa (M numbers)
//   version 5 and 6: noise_std_min, length_scale_min (N numbers or "-")
//   version 6: refit_lag (before the start, the buffer may then hold up to init_samples +
//              refit_lag - 1 samples, and after it up to refit_until + refit_lag; a fit pending
//              when the file was written is made again from them when the model next learns)
//   end
//
// A model whose bound has no online scale (conf_rate 0, kappa 1) and whose fit has the default
// floors (noise_std_min 0.01, no length_scale_min) is written as version 3, the files of such
// models unchanged; one with an online scale and the default floors as version 4; version 3 and
// older are read as models with neither, version 4 as one with the default floors; a model whose
// fits run beside its updates (refit_lag > 0) as version 6, the others as before.
// Version 2 had no fit_region line (read as a model without one); version 1 (before refits) had
// no refit_until line either and no buffer after the start, and is read as a model that does
// not refit.
#include "alm/ssgp.hpp"

#include "state.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>

#include <charconv>
#include <cmath>
#include <sstream>

namespace alm::ssgp {

namespace {

constexpr const char* kMagic = "alm-ssgp";
constexpr int kVersion = 6;

void put(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void line(std::string& out, const char* name, const double* v, std::size_t n) {
  out += name;
  for (std::size_t i = 0; i < n; ++i) {
    out += ' ';
    put(out, v[i]);
  }
  out += '\n';
}

void row(std::string& out, const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ' ';
    put(out, v[i]);
  }
  out += '\n';
}

// Reads the text line by line; every error names the file and the line.
class Reader {
 public:
  Reader(const std::string& text, const std::string& where) : text_(text), where_(where) {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(where_ + ":" + std::to_string(line_) + ": " + what); }

  // The next line's words.
  std::vector<std::string_view> next(const char* expecting) {
    if (pos_ >= text_.size()) {
      ++line_;  // the line that is missing
      fail(std::string("the file ends where ") + expecting + " belongs");
    }
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string::npos) end = text_.size();
    std::string_view l(text_.data() + pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r')) ++i;
      std::size_t j = i;
      while (j < l.size() && l[j] != ' ' && l[j] != '\t' && l[j] != '\r') ++j;
      if (j > i) words.push_back(l.substr(i, j - i));
      i = j;
    }
    return words;
  }

  double number(std::string_view w) const {
    double v = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size()) fail("'" + std::string(w.substr(0, 40)) + "' is not a number");
    if (!std::isfinite(v)) fail("a number that is not finite");
    return v;
  }

  // "name v1 ... vn": exactly n numbers.
  std::vector<double> values(const char* name, std::size_t n) {
    const auto w = next(name);
    if (w.empty() || w[0] != name) fail(std::string("expected '") + name + "'");
    if (w.size() - 1 != n) fail(std::string("'") + name + "' needs " + std::to_string(n) + " numbers, it has " + std::to_string(w.size() - 1));
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = number(w[i + 1]);
    return v;
  }
  double value(const char* name) { return values(name, 1)[0]; }
  long long integer(const char* name, long long lo, long long hi) {
    const double v = value(name);
    if (std::floor(v) != v || v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail(std::string("'") + name + "' must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<long long>(v);
  }
  // A line of exactly n numbers into out.
  void numbers(double* out, std::size_t n, const char* what) {
    const auto w = next(what);
    if (w.size() != n) fail(std::string(what) + ": needs " + std::to_string(n) + " numbers, the line has " + std::to_string(w.size()));
    for (std::size_t i = 0; i < n; ++i) out[i] = number(w[i]);
  }
  void word(const char* name) {
    const auto w = next(name);
    if (w.size() != 1 || w[0] != name) fail(std::string("expected '") + name + "'");
  }
  std::size_t bytes_left() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

 private:
  const std::string& text_;
  std::string where_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

}  // namespace

std::string Model::to_text() const {
  const State& s = *s_;
  const Params& p = s.params;
  std::string out;
  const auto d = static_cast<std::size_t>(p.features), n = static_cast<std::size_t>(p.n_in), m = static_cast<std::size_t>(p.n_out);
  out.reserve(24 * ((s.started ? d * d / 2 + d * (m + n) : 0) + s.buffer_x.size() * (n + m) + 64));
  const bool scaled = p.conf_rate > 0 || (s.kappa.array() != 1.0).any();
  const bool lagged = p.refit_lag != 0;
  const bool floored = lagged || !p.length_scale_min.empty() || p.noise_std_min != Params{}.noise_std_min;
  out += std::string(kMagic) + " " + std::to_string(lagged ? 6 : floored ? 5 : scaled ? 4 : 3) + "\n";
  out += "n_in " + std::to_string(p.n_in) + "\nn_out " + std::to_string(p.n_out) + "\nfeatures " + std::to_string(p.features) + "\n";
  line(out, "signal_std", &p.signal_std, 1);
  line(out, "noise_std", &p.noise_std, 1);
  line(out, "length_scale_factor", &p.length_scale_factor, 1);
  out += "init_samples " + std::to_string(p.init_samples) + "\n";
  out += std::string("fit_hyper ") + (p.fit_hyper ? "1" : "0") + "\n";
  out += "refit_until " + std::to_string(p.refit_until) + "\n";
  if (p.fit_lo.empty()) {
    out += "fit_region -\n";
  } else {
    std::vector<double> box(p.fit_lo);
    box.insert(box.end(), p.fit_hi.begin(), p.fit_hi.end());
    line(out, "fit_region", box.data(), box.size());
  }
  line(out, "lambda", &p.lambda, 1);
  out += "seed " + std::to_string(p.seed) + "\n";
  if (p.length_scales.empty())
    out += "length_scales -\n";
  else
    line(out, "length_scales", p.length_scales.data(), n);
  out += "n_data " + std::to_string(s.n_data) + "\nrejected " + std::to_string(s.rejected) + "\nstarted " + (s.started ? "1" : "0") + "\n";
  if (s.started) {
    line(out, "scales", s.scales.data(), n);
    line(out, "sf", &s.sf, 1);
    line(out, "sn", &s.sn, 1);
    line(out, "mean_y", s.mean_y.data(), m);
    line(out, "std_y", s.std_y.data(), m);
    out += "omega\n";
    for (Eigen::Index j = 0; j < s.omega.rows(); ++j) row(out, s.omega.row(j).data(), n);
    out += "R\n";
    for (std::size_t k = 0; k < d; ++k) row(out, s.R_row(static_cast<int>(k)) + k, d - k);
    out += "u\n";
    for (std::size_t k = 0; k < d; ++k) row(out, s.u.row(static_cast<Eigen::Index>(k)).data(), m);
  }
  {
    out += "buffer " + std::to_string(s.buffer_x.size()) + "\n";
    std::vector<double> xy(n + m);
    for (std::size_t t = 0; t < s.buffer_x.size(); ++t) {
      for (std::size_t i = 0; i < n; ++i) xy[i] = s.buffer_x[t][static_cast<Eigen::Index>(i)];
      for (std::size_t i = 0; i < m; ++i) xy[n + i] = s.buffer_y[t][static_cast<Eigen::Index>(i)];
      row(out, xy.data(), n + m);
    }
  }
  if (scaled || floored) {
    line(out, "conf_rate", &p.conf_rate, 1);
    line(out, "kappa", s.kappa.data(), m);
  }
  if (floored) {
    line(out, "noise_std_min", &p.noise_std_min, 1);
    if (p.length_scale_min.empty())
      out += "length_scale_min -\n";
    else
      line(out, "length_scale_min", p.length_scale_min.data(), n);
  }
  if (lagged) out += "refit_lag " + std::to_string(p.refit_lag) + "\n";
  out += "end\n";
  return out;
}

void Model::save(const std::string& path) const {
  try {
    io::write_atomically(path, to_text());
  } catch (const std::exception& e) {
    throw Error(std::string("ssgp: ") + e.what());
  }
}

bool Model::looks_like(const std::string& text) { return text.rfind(std::string(kMagic) + " ", 0) == 0; }

Model Model::from_text(const std::string& text, const std::string& where) {
  Reader r(text, where);
  int version = 0;
  {
    const auto w = r.next("the header");
    if (w.size() != 2 || w[0] != kMagic) r.fail("not an ALM SSGP model (it does not start with 'alm-ssgp 1')");
    if (w[1] != "1" && w[1] != "2" && w[1] != "3" && w[1] != "4" && w[1] != "5" && w[1] != "6")
      r.fail("SSGP format version " + std::string(w[1].substr(0, 20)) + " (this ALM reads versions 1 to 6)");
    version = w[1][0] - '0';
  }
  Params p;
  p.n_in = static_cast<int>(r.integer("n_in", 1, 100000));
  p.n_out = static_cast<int>(r.integer("n_out", 1, 100000));
  p.features = static_cast<int>(r.integer("features", 2, 8192));
  if (p.features % 2 != 0) r.fail("'features' must be even (cos and sin of features/2 frequencies)");
  p.signal_std = r.value("signal_std");
  p.noise_std = r.value("noise_std");
  p.length_scale_factor = r.value("length_scale_factor");
  p.init_samples = static_cast<int>(r.integer("init_samples", 1, 1000000));
  p.fit_hyper = r.integer("fit_hyper", 0, 1) == 1;
  p.refit_until = version == 1 ? 0 : r.integer("refit_until", 0, 1LL << 40);
  if (version >= 3) {
    const auto w = r.next("fit_region");
    if (w.empty() || w[0] != "fit_region") r.fail("expected 'fit_region'");
    if (!(w.size() == 2 && w[1] == "-")) {
      if (w.size() - 1 != 2 * static_cast<std::size_t>(p.n_in)) r.fail("'fit_region' needs 2 n_in numbers or '-'");
      for (std::size_t i = 1; i < w.size(); ++i)  // a bound may be open: -inf, inf
        (i <= static_cast<std::size_t>(p.n_in) ? p.fit_lo : p.fit_hi).push_back(w[i] == "inf" ? INFINITY : w[i] == "-inf" ? -INFINITY : r.number(w[i]));
    }
  }
  p.lambda = r.value("lambda");
  p.seed = static_cast<std::uint64_t>(r.integer("seed", 0, 9007199254740992LL));
  {
    const auto w = r.next("length_scales");
    if (w.empty() || w[0] != "length_scales") r.fail("expected 'length_scales'");
    if (!(w.size() == 2 && w[1] == "-")) {
      if (w.size() - 1 != static_cast<std::size_t>(p.n_in)) r.fail("'length_scales' needs n_in numbers or '-'");
      for (std::size_t i = 1; i < w.size(); ++i) p.length_scales.push_back(r.number(w[i]));
    }
  }
  try {
    p.validate();
  } catch (const Error& e) {
    r.fail(e.what());
  }
  Model model(p);
  State& s = *model.s_;
  s.n_data = r.integer("n_data", 0, 1LL << 62);
  s.rejected = static_cast<long>(r.integer("rejected", 0, 1LL << 62));
  s.started = r.integer("started", 0, 1) == 1;
  const auto d = static_cast<std::size_t>(p.features), n = static_cast<std::size_t>(p.n_in), m = static_cast<std::size_t>(p.n_out);
  if (s.started) {
    // Every number takes at least two bytes: a file too short for what it declares is refused
    // before anything that size is allocated.
    const std::size_t need = 2 * (d * (d + 1) / 2 + d * m + d / 2 * n);
    if (r.bytes_left() < need) r.fail("the file is too short for " + std::to_string(d) + " features (it is truncated or its sizes are wrong)");
    s.scales = r.values("scales", n);
    for (double v : s.scales)
      if (!(v > 0)) r.fail("'scales' must be positive");
    s.sf = r.value("sf");
    if (!(s.sf > 0)) r.fail("'sf' must be positive");
    s.sn = r.value("sn");
    if (!(s.sn > 0)) r.fail("'sn' must be positive");
    const auto my = r.values("mean_y", m), sy = r.values("std_y", m);
    s.mean_y = Eigen::Map<const Eigen::VectorXd>(my.data(), static_cast<Eigen::Index>(m));
    s.std_y = Eigen::Map<const Eigen::VectorXd>(sy.data(), static_cast<Eigen::Index>(m));
    for (double v : sy)
      if (!(v > 0)) r.fail("'std_y' must be positive");
    r.word("omega");
    s.omega.resize(static_cast<Eigen::Index>(d / 2), static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < d / 2; ++j) r.numbers(s.omega.row(static_cast<Eigen::Index>(j)).data(), n, "a row of omega");
    r.word("R");
    s.R.assign(d * (d + 1) / 2, 0.0);
    for (std::size_t k = 0; k < d; ++k) {
      double* rk = s.R_row(static_cast<int>(k));
      r.numbers(rk + k, d - k, "a row of R");
      if (!(rk[k] > 0)) r.fail("R's diagonal must be positive (row " + std::to_string(k) + ")");
    }
    r.word("u");
    s.u.resize(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(m));
    for (std::size_t k = 0; k < d; ++k) r.numbers(s.u.row(static_cast<Eigen::Index>(k)).data(), m, "a row of u");
  }
  if (!s.started || version >= 2) {
    // Before the start fewer than init_samples; after it every sample since the beginning while
    // a refit is due (at least init_samples), else none.
    // (version 6: refit_lag more, checked once refit_lag is read)
    const std::int64_t slack = version >= 6 ? std::int64_t{1} << 40 : 0;
    long long b = 0;
    if (!s.started) {
      b = r.integer("buffer", 0, p.init_samples - 1 + slack);
    } else {
      b = r.integer("buffer", 0, std::max<std::int64_t>(p.refit_until, 0) + slack);
      if (b > 0 && version < 6) {
        s.next_refit = detail::next_refit(p, b);
        if (b < p.init_samples || s.next_refit == 0) r.fail("a buffer of " + std::to_string(b) + " samples after the start, but no refit is due with it");
      }
    }
    if (r.bytes_left() < 2 * static_cast<std::size_t>(b) * (n + m)) r.fail("the file is too short for its buffer of " + std::to_string(b) + " samples");
    std::vector<double> xy(n + m);
    for (long long t = 0; t < b; ++t) {
      r.numbers(xy.data(), n + m, "a buffered sample");
      s.buffer_x.emplace_back(Eigen::Map<const Eigen::VectorXd>(xy.data(), static_cast<Eigen::Index>(n)));
      s.buffer_y.emplace_back(Eigen::Map<const Eigen::VectorXd>(xy.data() + n, static_cast<Eigen::Index>(m)));
    }
    if (s.n_data < b) r.fail("'n_data' is smaller than the buffer");
  }
  if (version >= 4) {
    const double rate = r.value("conf_rate");
    if (!(rate >= 0 && rate <= 1)) r.fail("'conf_rate' must be in [0, 1]");
    s.params.conf_rate = rate;
    const auto k = r.values("kappa", m);
    for (double v : k)
      if (!(v >= 1e-3 && v <= 1e3)) r.fail("'kappa' must be in [1/1000, 1000]");
    s.kappa = Eigen::Map<const Eigen::VectorXd>(k.data(), static_cast<Eigen::Index>(m));
  }
  if (version >= 5) {
    Params q = s.params;
    q.noise_std_min = r.value("noise_std_min");
    if (!(q.noise_std_min > 0 && q.noise_std_min < 2)) r.fail("'noise_std_min' must be in (0, 2)");
    const auto w = r.next("length_scale_min");
    if (w.empty() || w[0] != "length_scale_min") r.fail("expected 'length_scale_min'");
    if (!(w.size() == 2 && w[1] == "-")) {
      if (w.size() - 1 != n) r.fail("'length_scale_min' needs n_in numbers or '-'");
      for (std::size_t i = 1; i < w.size(); ++i) q.length_scale_min.push_back(r.number(w[i]));
    }
    try {
      q.validate();
    } catch (const Error& e) {
      r.fail(e.what());
    }
    s.params = q;
  }
  if (version >= 6) {
    Params q = s.params;
    q.refit_lag = r.integer("refit_lag", 0, std::int64_t{1} << 40);
    s.params = q;
    // where the fits stand with this buffer: one pending, or the next one due
    const auto b = static_cast<std::int64_t>(s.buffer_x.size());
    const detail::Schedule at = detail::schedule_at(q, b, s.started);
    if (!s.started) {
      if (q.refit_lag == 0 ? b >= q.init_samples : b > q.init_samples + q.refit_lag) r.fail("a buffer of " + std::to_string(b) + " samples before the start: the start's fit would have been swapped in");
      s.fit_at = at.pending;
    } else if (b > 0) {
      if (at.pending == 0 && at.next == 0) r.fail("a buffer of " + std::to_string(b) + " samples after the start, but no refit is due or pending with it");
      s.fit_at = at.pending;
      s.next_refit = at.next;
    }
  }
  r.word("end");
  return model;
}

Model Model::load(const std::string& path) {
  std::string text;
  try {
    text = io::read_text(path);  // a gzip-compressed file inflated
  } catch (const std::exception& e) {
    throw Error(std::string("ssgp: ") + e.what());
  }
  return from_text(text, path);
}

}  // namespace alm::ssgp
