#include "curriculum.hpp"

#include <alm/explore/rng.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace alm::experiment {

double uncertainty(const std::vector<control::TrajectoryPoint>& movement, const learn::Learner& model) {
  if (movement.empty()) return 0;
  const std::size_t stride = std::max<std::size_t>(1, movement.size() / 200);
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

namespace {

// The practice stream: the family's seed and the run's together (the held-out stream is the
// family's alone).
std::uint64_t practice_seed(const Spec& s) {
  return (static_cast<std::uint64_t>(s.family.seed) * 0x100000001b3ULL) ^ (static_cast<std::uint64_t>(s.seed) + 0x51ed27ULL);
}

class Fixed final : public Curriculum {
 public:
  std::string name() const override { return "fixed"; }
  std::vector<double> next(int) override { return {}; }
};

class Random final : public Curriculum {
 public:
  Random(const Spec& s, std::size_t dims) : rng_(practice_seed(s)), dims_(dims) {}
  std::string name() const override { return "random"; }
  std::vector<double> next(int) override {
    std::vector<double> u(dims_);
    for (double& x : u) x = rng_.uniform();
    return u;
  }

 private:
  explore::Rng rng_;
  std::size_t dims_;
};

// The radical inverse of i in base b (the i-th Halton coordinate).
double radical_inverse(std::uint64_t i, std::uint64_t b) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= b) {
    f /= static_cast<double>(b);
    r += f * static_cast<double>(i % b);
  }
  return r;
}

class Cover final : public Curriculum {
 public:
  Cover(const Spec& s, std::size_t dims) : shift_(dims) {
    explore::Rng rng(practice_seed(s));
    for (double& x : shift_) x = rng.uniform();  // Cranley-Patterson rotation: each seed its own even cover
    for (std::uint64_t n = 2; primes_.size() < dims; ++n) {
      bool prime = true;
      for (std::uint64_t p : primes_) prime = prime && n % p != 0;
      if (prime) primes_.push_back(n);
    }
  }
  std::string name() const override { return "cover"; }
  std::vector<double> next(int trial) override {
    std::vector<double> u(shift_.size());
    for (std::size_t d = 0; d < u.size(); ++d) {
      const double x = radical_inverse(static_cast<std::uint64_t>(trial), primes_[d]) + shift_[d];
      u[d] = x - std::floor(x);
    }
    return u;
  }

 private:
  std::vector<double> shift_;
  std::vector<std::uint64_t> primes_;
};

class MaxUncertainty final : public Curriculum {
 public:
  MaxUncertainty(const Spec& s, std::size_t dims) : draws_(s, dims) {}
  std::string name() const override { return "max_uncertainty"; }
  bool adaptive() const override { return true; }
  std::vector<double> next(int trial) override { return draws_.next(trial); }
  std::size_t choose(const std::vector<std::vector<control::TrajectoryPoint>>& candidates, const learn::Learner& model) override {
    std::size_t best = 0;
    double best_score = -1;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const double u = uncertainty(candidates[k], model);
      if (u > best_score) best = k, best_score = u;  // the first of equals: the same choice on every machine
    }
    return best;
  }

 private:
  Random draws_;  // the candidates: fresh members from the practice stream
};

}  // namespace

std::unique_ptr<Curriculum> make_curriculum(const Spec& s, std::size_t dims) {
  if (s.curriculum == "fixed" || dims == 0) return std::make_unique<Fixed>();
  if (s.curriculum == "random") return std::make_unique<Random>(s, dims);
  if (s.curriculum == "cover") return std::make_unique<Cover>(s, dims);
  if (s.curriculum == "max_uncertainty") return std::make_unique<MaxUncertainty>(s, dims);
  throw std::invalid_argument("curriculum: no curriculum '" + s.curriculum + "'");  // the key's check comes first
}

}  // namespace alm::experiment
