// The bound's scale on data new to the learner (alm/learn/novelty_scale.hpp): the copies, the
// scoring, the interpolated scale, its file.
#include "alm/learn/novelty_scale.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace alm::learn {

namespace {

constexpr double kMissRate = 0.3173;  // 1 - 0.6827: the share of errors beyond one sigma
constexpr int kStackOutputs = 64;     // predict's scratch for the novelty lives on the stack up to this many outputs

// Where novelty u lies on the bins' axis, in [0, 1]: log10 of the odds u / (1 - u) from -4 to 2,
// so that the bins resolve the small novelties where most samples lie (SSGP's |z|^2, LWPR's rho).
double position(double u) {
  if (!(u > 0.0)) return 0.0;
  if (!(u < 1.0)) return 1.0;
  return std::clamp((std::log10(u / (1.0 - u)) + 4.0) / 6.0, 0.0, 1.0);
}

int bin_of(double u, int bins) { return std::clamp(static_cast<int>(std::floor(position(u) * bins)), 0, bins - 1); }

// FNV-1a, 64 bits: enough to tell a scale file from one written beside another model.
std::uint64_t checksum(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;  // the FNV offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string shortest(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

}  // namespace

void NoveltyParams::validate() const {
  if (!(rate >= 0.0 && rate <= 1.0)) throw std::invalid_argument("novelty.rate must be in [0, 1]");
  if (segment < 0) throw std::invalid_argument("novelty.segment must be >= 0 (0: a copy at the start of every movement)");
  if (every < 1) throw std::invalid_argument("novelty.every must be >= 1");
  if (bins < 1 || bins > 100) throw std::invalid_argument("novelty.bins must be from 1 to 100");
  if (!(max >= 1.0 && max <= 1e6)) throw std::invalid_argument("novelty.max must be in [1, 1e6]");
}

const std::vector<std::string>& NoveltyParams::names() {
  static const std::vector<std::string> n{"rate", "segment", "every", "bins", "max"};
  return n;
}

void NoveltyParams::set(const std::string& name, const std::string& value) {
  double v = 0;
  const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
  if (r.ec != std::errc() || r.ptr != value.data() + value.size() || !std::isfinite(v))
    throw std::invalid_argument("novelty." + name + ": '" + value + "' is not a finite number");
  auto whole = [&] {
    if (v != std::floor(v) || std::abs(v) > 1e9) throw std::invalid_argument("novelty." + name + " takes a whole number, got '" + value + "'");
    return static_cast<int>(v);
  };
  if (name == "rate")
    rate = v;
  else if (name == "segment")
    segment = whole();
  else if (name == "every")
    every = whole();
  else if (name == "bins")
    bins = whole();
  else if (name == "max")
    max = v;
  else
    throw std::invalid_argument("novelty: no parameter '" + name + "' (rate, segment, every, bins, max)");
}

std::string novelty_path(const std::string& model_path) { return model_path + ".novelty"; }

NoveltyScaled::NoveltyScaled(std::unique_ptr<Learner> inner, const NoveltyParams& params) : inner_(std::move(inner)), params_(params) {
  if (!inner_) throw std::invalid_argument("novelty: no learner to wrap");
  params_.validate();
  log_nu_ = Eigen::MatrixXd::Zero(inner_->n_out(), params_.bins);
  scored_.assign(static_cast<std::size_t>(params_.bins), 0);
}

NoveltyScaled::NoveltyScaled(const NoveltyScaled& o)
    : inner_(o.inner_->clone()),
      params_(o.params_),
      log_nu_(o.log_nu_),
      scored_(o.scored_),
      copy_(o.copy_ ? o.copy_->clone() : nullptr),
      since_copy_(o.since_copy_) {}

std::unique_ptr<Learner> NoveltyScaled::clone() const { return std::unique_ptr<Learner>(new NoveltyScaled(*this)); }

Eigen::MatrixXd NoveltyScaled::scale() const { return log_nu_.array().exp().matrix(); }

double NoveltyScaled::nu(int d, double u) const {
  const int B = params_.bins;
  if (B == 1 || std::isnan(u)) return std::exp(log_nu_(d, 0));
  // bin b's centre is (b + 1/2) / B: t is u in units of bins from the first centre
  const double t = std::clamp(position(u) * B - 0.5, 0.0, static_cast<double>(B - 1));
  const int b = std::min(static_cast<int>(t), B - 2);
  const double f = t - b;
  return (1.0 - f) * std::exp(log_nu_(d, b)) + f * std::exp(log_nu_(d, b + 1));
}

Eigen::VectorXd NoveltyScaled::update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  // The copy's score of (x, y) per output: its bin and whether it missed (bin -1: nothing to score).
  const auto M = static_cast<std::size_t>(n_out());
  std::vector<std::pair<int, bool>> score;
  if (copy_ && since_copy_ % params_.every == 0 && x.size() == n_in() && y.size() == n_out() && x.allFinite() && y.allFinite()) {
    std::vector<double> yc(M), sc(M), uc(M);
    const std::span<const double> xs(x.data(), static_cast<std::size_t>(x.size()));
    copy_->predict(xs, yc, sc);
    copy_->novelty(xs, uc);
    for (std::size_t d = 0; d < M; ++d) {
      if (!std::isfinite(sc[d])) {  // the copy knew nothing there: no bound to score
        score.emplace_back(-1, false);
        continue;
      }
      const int b = bin_of(uc[d], params_.bins);
      score.emplace_back(b, std::abs(y[static_cast<Eigen::Index>(d)] - yc[d]) > std::exp(log_nu_(static_cast<Eigen::Index>(d), b)) * sc[d]);
    }
  }
  Eigen::VectorXd before = inner_->update(x, y);  // throws on bad input, before anything here changes
  const double eta = params_.rate, top = std::log(params_.max);
  for (std::size_t d = 0; d < score.size(); ++d) {
    const auto [b, miss] = score[d];
    if (b < 0) continue;
    double& ln = log_nu_(static_cast<Eigen::Index>(d), b);
    ln = std::clamp(ln + eta * ((miss ? 1.0 : 0.0) - kMissRate), 0.0, top);
    ++scored_[static_cast<std::size_t>(b)];
  }
  if (++since_copy_ >= params_.segment && params_.segment > 0) {
    inner_->copy_for_prediction_into(copy_);
    since_copy_ = 0;
  }
  return before;
}

void NoveltyScaled::new_movement() {
  if (params_.segment != 0) return;
  inner_->copy_for_prediction_into(copy_);
  since_copy_ = 0;
}

void NoveltyScaled::predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const {
  inner_->predict(x, y, conf);
  if (conf.empty()) return;
  std::array<double, kStackOutputs> stack{};
  std::vector<double> heap;
  std::span<double> u(stack.data(), conf.size());
  if (conf.size() > stack.size()) {
    heap.resize(conf.size());
    u = heap;
  }
  inner_->novelty(x, u);
  for (std::size_t d = 0; d < conf.size(); ++d)
    if (std::isfinite(conf[d])) conf[d] *= nu(static_cast<int>(d), u[d]);
}

Prediction NoveltyScaled::predict(const Eigen::VectorXd& x) const {
  Prediction p{Eigen::VectorXd(n_out()), Eigen::VectorXd(n_out())};
  predict(std::span<const double>(x.data(), static_cast<std::size_t>(x.size())), std::span<double>(p.y.data(), static_cast<std::size_t>(p.y.size())),
          std::span<double>(p.conf.data(), static_cast<std::size_t>(p.conf.size())));
  return p;
}

std::string NoveltyScaled::scale_text(const std::string& model_bytes) const {
  std::ostringstream o;
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(checksum(model_bytes)));
  o << "alm-novelty-scale 1\n"
    << "outputs " << n_out() << "\n"
    << "bins " << params_.bins << "\n"
    << "rate " << shortest(params_.rate) << "\n"
    << "segment " << params_.segment << "\n"
    << "every " << params_.every << "\n"
    << "max " << shortest(params_.max) << "\n"
    << "model " << model_bytes.size() << " " << sum << "\n"
    << "scored";
  for (auto n : scored_) o << " " << n;
  o << "\n";
  for (Eigen::Index d = 0; d < log_nu_.rows(); ++d) {
    o << "log_nu";
    for (Eigen::Index b = 0; b < log_nu_.cols(); ++b) o << " " << shortest(log_nu_(d, b));
    o << "\n";
  }
  return o.str();
}

void NoveltyScaled::save(const std::string& path, const std::string& format) const {
  inner_->save(path, format);
  io::write_atomically(novelty_path(path), scale_text(io::read_text(path)));  // of the model's text, however it is stored
}

std::unique_ptr<NoveltyScaled> NoveltyScaled::read(std::unique_ptr<Learner> inner, const std::string& scale_path, const std::string& model_bytes) {
  return from_text(std::move(inner), io::read_file(scale_path), scale_path, model_bytes);
}

std::unique_ptr<NoveltyScaled> NoveltyScaled::from_text(std::unique_ptr<Learner> inner, const std::string& text, const std::string& scale_path,
                                                        const std::string& model_bytes) {
  if (!inner) throw std::invalid_argument("novelty: no learner to wrap");
  std::istringstream in(text);
  std::string line;
  int at = 0;
  auto fail = [&](const std::string& what) -> std::runtime_error { return std::runtime_error(scale_path + ":" + std::to_string(at) + ": " + what); };
  // The next line, which must start with `key`; its remaining words.
  auto next = [&](const std::string& key) {
    if (!std::getline(in, line)) {
      ++at;
      throw fail("the file ends where '" + key + "' was expected");
    }
    ++at;
    std::istringstream words(line);
    std::string k;
    words >> k;
    if (k != key) throw fail("expected '" + key + "', found '" + line.substr(0, 40) + "'");
    std::vector<std::string> rest;
    for (std::string w; words >> w;) rest.push_back(w);
    return rest;
  };
  auto number = [&](const std::string& w) {
    double v = 0;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(v)) throw fail("'" + w + "' is not a finite number");
    return v;
  };
  auto one = [&](const std::string& key) {
    const auto w = next(key);
    if (w.size() != 1) throw fail("'" + key + "' takes one number");
    return number(w[0]);
  };
  auto integer = [&](const std::string& key) {
    const double v = one(key);
    if (v != std::floor(v) || std::abs(v) > 1e15) throw fail("'" + key + "' takes a whole number");
    return static_cast<std::int64_t>(v);
  };
  const auto head = next("alm-novelty-scale");
  if (head.size() != 1 || head[0] != "1") throw fail("not a novelty scale of version 1");
  const std::int64_t outputs = integer("outputs");
  if (outputs != inner->n_out())
    throw fail("the scale is for " + std::to_string(outputs) + " outputs, the model has " + std::to_string(inner->n_out()));
  NoveltyParams p;
  p.bins = static_cast<int>(std::clamp<std::int64_t>(integer("bins"), -1, 1000));
  p.rate = one("rate");
  p.segment = static_cast<int>(std::clamp<std::int64_t>(integer("segment"), -1, 1'000'000'000));  // 0: at movements
  p.every = static_cast<int>(std::clamp<std::int64_t>(integer("every"), -1, 1'000'000'000));
  p.max = one("max");
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw fail(e.what());
  }
  const auto m = next("model");
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(checksum(model_bytes)));
  if (m.size() != 2 || m[0] != std::to_string(model_bytes.size()) || m[1] != sum)
    throw fail("written beside another model file (its size and checksum differ from the model's)");
  auto out = std::make_unique<NoveltyScaled>(std::move(inner), p);
  const auto s = next("scored");
  if (static_cast<int>(s.size()) != p.bins) throw fail("'scored' needs one count per bin (" + std::to_string(p.bins) + ")");
  for (int b = 0; b < p.bins; ++b) {
    const std::string& w = s[static_cast<std::size_t>(b)];
    std::int64_t v = -1;
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || v < 0) throw fail("'scored' holds counts (whole numbers >= 0), not '" + w.substr(0, 24) + "'");
    out->scored_[static_cast<std::size_t>(b)] = v;
  }
  for (int d = 0; d < out->n_out(); ++d) {
    const auto w = next("log_nu");
    if (static_cast<int>(w.size()) != p.bins) throw fail("'log_nu' needs one number per bin (" + std::to_string(p.bins) + ")");
    for (int b = 0; b < p.bins; ++b) {
      const double v = number(w[static_cast<std::size_t>(b)]);
      if (v < 0 || v > std::log(p.max) * (1 + 1e-12)) throw fail("ln nu must be in [0, ln max]");
      out->log_nu_(d, b) = v;
    }
  }
  if (std::getline(in, line)) {
    ++at;
    throw fail("unexpected text after the scale");
  }
  return out;
}

}  // namespace alm::learn
