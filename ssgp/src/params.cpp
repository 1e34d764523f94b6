// alm::ssgp::Params: checks and setting by name.
#include "alm/ssgp.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace alm::ssgp {

namespace {

[[noreturn]] void bad(const std::string& name, const std::string& what) { throw Error("ssgp: parameter '" + name + "' " + what); }

double number(const std::string& name, const std::string& text) {
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  double v = 0;
  const auto r = std::from_chars(b, e, v);
  if (b == e || r.ec != std::errc() || r.ptr != e) bad(name, "takes a number, not '" + text + "'");
  return v;
}

long long integer(const std::string& name, const std::string& text) {
  const double v = number(name, text);
  if (!(std::floor(v) == v) || std::abs(v) > 9.007199254740992e15) bad(name, "takes an integer, not '" + text + "'");
  return static_cast<long long>(v);
}

}  // namespace

constexpr int kMaxFeatures = 8192;  // R is D x D doubles: 512 MiB at the limit
constexpr int kMaxDims = 100000;

void Params::validate() const {
  if (n_in < 1 || n_in > kMaxDims) bad("n_in", "must be in [1, " + std::to_string(kMaxDims) + "], not " + std::to_string(n_in));
  if (n_out < 1 || n_out > kMaxDims) bad("n_out", "must be in [1, " + std::to_string(kMaxDims) + "], not " + std::to_string(n_out));
  if (features < 2 || features > kMaxFeatures || features % 2 != 0)
    bad("features", "must be even and in [2, " + std::to_string(kMaxFeatures) + "] (cos and sin of features/2 frequencies), not " + std::to_string(features));
  if (!(signal_std > 0) || !std::isfinite(signal_std)) bad("signal_std", "must be positive and finite");
  if (!(noise_std > 0) || !std::isfinite(noise_std)) bad("noise_std", "must be positive and finite");
  if (!length_scales.empty()) {
    if (static_cast<int>(length_scales.size()) != n_in)
      bad("length_scales", "needs n_in = " + std::to_string(n_in) + " numbers, not " + std::to_string(length_scales.size()));
    for (std::size_t i = 0; i < length_scales.size(); ++i)
      if (!(length_scales[i] > 0) || !std::isfinite(length_scales[i])) bad("length_scales", "entry " + std::to_string(i) + " must be positive and finite");
  }
  if (!length_scale_min.empty()) {
    if (static_cast<int>(length_scale_min.size()) != n_in)
      bad("length_scale_min", "needs n_in = " + std::to_string(n_in) + " numbers, not " + std::to_string(length_scale_min.size()));
    for (std::size_t i = 0; i < length_scale_min.size(); ++i) {
      if (!(length_scale_min[i] >= 0) || !std::isfinite(length_scale_min[i]))
        bad("length_scale_min", "entry " + std::to_string(i) + " must be zero or positive and finite");
      if (!length_scales.empty() && length_scales[i] < length_scale_min[i])
        bad("length_scale_min", "entry " + std::to_string(i) + " is above length_scales' (" + std::to_string(length_scales[i]) + ")");
    }
  }
  if (!(noise_std_min > 0 && noise_std_min < 2)) bad("noise_std_min", "must be in (0, 2) (standardised units; the fit keeps sn below 2)");
  if (!(length_scale_factor > 0) || !std::isfinite(length_scale_factor)) bad("length_scale_factor", "must be positive and finite");
  if (fit_lo.size() != fit_hi.size() || (!fit_lo.empty() && static_cast<int>(fit_lo.size()) != n_in))
    bad("fit_region", "needs n_in = " + std::to_string(n_in) + " lower and as many upper bounds (fit_lo, fit_hi), or none");
  for (std::size_t i = 0; i < fit_lo.size(); ++i)  // -inf and inf leave an input unbounded
    if (!(fit_lo[i] <= fit_hi[i]) || fit_lo[i] == INFINITY || fit_hi[i] == -INFINITY)
      bad("fit_region", "input " + std::to_string(i) + ": the lower bound must be at most the upper (-inf and inf leave it open)");
  if (init_samples < 1 || init_samples > 1000000) bad("init_samples", "must be in [1, 1000000]");
  if (refit_until < 0 || refit_until > (std::int64_t{1} << 40)) bad("refit_until", "must be in [0, 2^40] (0: fit only at the start)");
  if (refit_lag < 0 || refit_lag > (std::int64_t{1} << 40)) bad("refit_lag", "must be in [0, 2^40] (0: each fit inside the update that makes it due)");
  if (!(lambda > 0 && lambda <= 1)) bad("lambda", "must be in (0, 1]");
  if (!(conf_rate >= 0 && conf_rate <= 1)) bad("conf_rate", "must be in [0, 1] (0: the posterior's own sigma)");
}

const std::vector<std::string>& Params::names() {
  static const std::vector<std::string> n = {"features",    "signal_std", "noise_std", "noise_std_min", "length_scales", "length_scale_factor", "length_scale_min", "init_samples",
                                             "fit_hyper",   "refit_until", "refit_lag", "fit_region", "lambda",            "seed",
                                             "conf_rate"};
  return n;
}

void Params::set(const std::string& name, const std::string& value) {
  Params p = *this;
  if (name == "features")
    p.features = static_cast<int>(std::clamp<long long>(integer(name, value), -1, 1LL << 30));
  else if (name == "signal_std")
    p.signal_std = number(name, value);
  else if (name == "noise_std")
    p.noise_std = number(name, value);
  else if (name == "noise_std_min")
    p.noise_std_min = number(name, value);
  else if (name == "length_scale_factor")
    p.length_scale_factor = number(name, value);
  else if (name == "init_samples")
    p.init_samples = static_cast<int>(std::clamp<long long>(integer(name, value), -1, 1LL << 30));
  else if (name == "lambda")
    p.lambda = number(name, value);
  else if (name == "conf_rate")
    p.conf_rate = number(name, value);
  else if (name == "refit_until")
    p.refit_until = std::clamp<long long>(integer(name, value), -1, 1LL << 50);
  else if (name == "refit_lag")
    p.refit_lag = std::clamp<long long>(integer(name, value), -1, 1LL << 50);
  else if (name == "fit_hyper") {
    if (value == "1" || value == "true")
      p.fit_hyper = true;
    else if (value == "0" || value == "false")
      p.fit_hyper = false;
    else
      bad(name, "takes 1 or 0 (true or false), not '" + value + "'");
  }
  else if (name == "seed") {
    const long long v = integer(name, value);
    if (v < 0) bad(name, "must be >= 0");
    p.seed = static_cast<std::uint64_t>(v);
  } else if (name == "length_scales" || name == "fit_region" || name == "length_scale_min") {
    std::vector<double> v;
    std::string t = value;
    for (char& c : t)
      if (c == ',') c = ' ';
    std::istringstream in(t);
    for (std::string w; in >> w;) v.push_back(number(name, w));
    if (name == "length_scales") {
      if (v.empty()) bad(name, "takes n_in numbers separated by commas or spaces");
      p.length_scales = v;
    } else if (name == "length_scale_min") {
      if (v.size() != static_cast<std::size_t>(p.n_in) && !v.empty())
        bad(name, "takes n_in = " + std::to_string(p.n_in) + " numbers, or none, not " + std::to_string(v.size()));
      p.length_scale_min = v;
    } else {
      if (v.size() != 2 * static_cast<std::size_t>(p.n_in) && !v.empty())
        bad(name, "takes 2 n_in = " + std::to_string(2 * p.n_in) + " numbers (the lower bounds, then the upper), or none, not " + std::to_string(v.size()));
      p.fit_lo.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2));
      p.fit_hi.assign(v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    }
  } else {
    std::string all;
    for (const auto& k : names()) all += (all.empty() ? "" : ", ") + k;
    throw Error("ssgp: no parameter '" + name + "' (there are: " + all + ")");
  }
  p.validate();
  *this = p;
}

}  // namespace alm::ssgp
