#include "alm/learn/learner.hpp"
#include "alm/learn/novelty_scale.hpp"
#include "alm/learn/lwpr_learner.hpp"
#include "alm/learn/ssgp_learner.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace alm::learn {

const std::vector<std::string>& learner_kinds() {
  static const std::vector<std::string> kinds{"lwpr", "ssgp"};
  return kinds;
}

const std::vector<std::string>& model_extensions() {
  static const std::vector<std::string> extensions{"alm", "xml", "ssgp"};
  return extensions;
}

void Learner::predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const {
  const Prediction p = predict(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())));
  for (std::size_t i = 0; i < y.size() && i < static_cast<std::size_t>(p.y.size()); ++i) y[i] = p.y[static_cast<Eigen::Index>(i)];
  for (std::size_t i = 0; i < conf.size() && i < static_cast<std::size_t>(p.conf.size()); ++i) conf[i] = p.conf[static_cast<Eigen::Index>(i)];
}

void Learner::warm_near(std::span<const double> x) const {
  if (static_cast<int>(x.size()) != n_in()) return;
  for (double v : x)
    if (!std::isfinite(v)) return;
  constexpr std::size_t kStack = 64;  // outputs on the stack; more on the heap (a slack's call, not a tick's)
  const auto M = static_cast<std::size_t>(n_out());
  std::array<double, 2 * kStack> stack{};
  std::vector<double> heap;
  double* buf = stack.data();
  if (M > kStack) {
    heap.resize(2 * M);
    buf = heap.data();
  }
  predict(x, std::span<double>(buf, M), std::span<double>(buf + M, M));
  volatile double sink = buf[0];  // the prediction is the point, not its numbers
  (void)sink;
}

void Learner::novelty(std::span<const double> x, std::span<double> out) const {
  if (static_cast<int>(x.size()) != n_in() || static_cast<int>(out.size()) != n_out())
    throw std::invalid_argument("novelty: x must have n_in entries and out n_out");
  std::fill(out.begin(), out.end(), 0.0);
}

namespace {

// The model's text, read once (inflated where it is stored compressed, output.compress_model): an
// SSGP model says so in its first bytes; anything else is LWPR's (its reader names the file and
// what is wrong with it).
std::unique_ptr<Learner> load_learner(const std::string& text, const std::string& path) {
  if (ssgp::Model::looks_like(text)) return std::make_unique<SsgpLearner>(ssgp::Model::from_text(text, path));
  return std::make_unique<LwprLearner>(lwpr::Model::from_text(text, path));
}

}  // namespace

std::unique_ptr<Learner> load(const std::string& path) {
  std::string text;
  try {
    text = io::read_text(path);
  } catch (const std::runtime_error& e) {
    throw lwpr::Error(e.what());  // as LWPR's reader says it: a file missing, unreadable or a damaged gzip
  }
  std::unique_ptr<Learner> inner = load_learner(text, path);
  const std::string scale = novelty_path(path);
  std::error_code ec;
  if (!std::filesystem::exists(scale, ec)) return inner;
  return NoveltyScaled::read(std::move(inner), scale, text);  // the scale's checksum is of the model's text
}

}  // namespace alm::learn
