#include "curricula.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace alm::experiment {

namespace curricula {

std::uint64_t practice_seed(const Spec& s, std::uint64_t salt) {
  return (static_cast<std::uint64_t>(s.family.seed) * 0x100000001b3ULL) ^ (static_cast<std::uint64_t>(s.seed) + 0x51ed27ULL) ^
         (salt * 0x9e3779b97f4a7c15ULL);
}

std::vector<double> halton(std::uint64_t i, std::size_t dims) {
  std::vector<double> u;
  for (std::uint64_t b = 2; u.size() < dims; ++b) {
    bool prime = true;
    for (std::uint64_t p = 2; p * p <= b; ++p) prime = prime && b % p != 0;
    if (!prime) continue;
    double f = 1.0, r = 0.0;  // the radical inverse of i in base b
    for (std::uint64_t k = i; k > 0; k /= b) {
      f /= static_cast<double>(b);
      r += f * static_cast<double>(k % b);
    }
    u.push_back(r);
  }
  return u;
}

std::vector<std::size_t> finalists(const std::vector<double>& screening, std::size_t keep) {
  std::vector<std::size_t> order(screening.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  // the largest first, NaN last, equals in candidate order: the same on every machine
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (std::isnan(screening[b])) return !std::isnan(screening[a]);
    return screening[a] > screening[b];
  });
  order.resize(std::min(keep, order.size()));
  std::sort(order.begin(), order.end());
  return order;
}

}  // namespace curricula

std::uint64_t practice_stream_seed(const Spec& s) { return curricula::practice_seed(s); }

Choice best_of(std::vector<double> scores) {
  Choice c{0, std::move(scores)};
  for (std::size_t k = 0; k < c.scores.size(); ++k)
    if (c.scores[k] > c.scores[c.index] || std::isnan(c.scores[c.index])) c.index = k;
  return c;
}

double uncertainty(const std::vector<control::TrajectoryPoint>& movement, const learn::Learner& model, std::size_t states) {
  if (movement.empty()) return 0;
  const std::size_t stride = std::max<std::size_t>(1, movement.size() / std::max<std::size_t>(1, states));
  const auto n = movement.front().q.size();
  Eigen::VectorXd x(3 * n);
  long points = 0, unknown = 0, finite = 0;
  double sum = 0;
  for (std::size_t k = 0; k < movement.size(); k += stride) {
    const auto& p = movement[k];
    x << p.q, p.qd, p.qdd;
    const auto pred = model.predict(x);
    ++points;
    if (!pred.conf.allFinite()) {
      ++unknown;
      continue;
    }
    sum += pred.conf.mean();
    ++finite;
  }
  const double mean = finite ? sum / static_cast<double>(finite) : 0.0;
  return static_cast<double>(unknown) / static_cast<double>(points) + (mean / (1.0 + mean)) / static_cast<double>(points + 1);
}

learn::Samples movement_samples(const std::vector<control::TrajectoryPoint>& movement, std::size_t points, std::size_t samples) {
  learn::Samples s;
  if (movement.empty() || points == 0) return s;
  const auto n = movement.front().q.size();
  const std::size_t cols = std::min(points, movement.size());
  s.x.resize(3 * n, static_cast<Eigen::Index>(cols));
  for (std::size_t c = 0; c < cols; ++c) {
    const auto& p = movement[c * movement.size() / cols];  // evenly spaced, the first state included
    s.x.col(static_cast<Eigen::Index>(c)) << p.q, p.qd, p.qdd;
  }
  s.weight = static_cast<double>(samples > 0 ? samples : movement.size()) / static_cast<double>(cols);
  return s;
}

std::unique_ptr<Curriculum> make_curriculum(const Spec& s, std::size_t dims) {
  using namespace curricula;
  if (s.curriculum == "fixed" || dims == 0) return make_fixed();
  if (s.curriculum == "random") return make_random(s, dims);
  if (s.curriculum == "cover") return make_cover(s, dims);
  if (s.curriculum == "max_uncertainty") return make_max_uncertainty(s, dims);
  if (s.curriculum == "info_gain" || s.curriculum == "info_gain_weighted" || s.curriculum == "info_gain_rate") return make_info_gain(s, dims);
  if (s.curriculum == "learning_progress") return make_learning_progress(s, dims);
  throw std::invalid_argument("curriculum: no curriculum '" + s.curriculum + "'");  // the key's check comes first
}

}  // namespace alm::experiment
