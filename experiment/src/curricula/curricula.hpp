// The curricula's shared parts (curriculum.hpp lists them); private to curricula/.
#pragma once

#include "../curriculum.hpp"

#include <alm/explore/rng.hpp>

#include <algorithm>
#include <cstdint>

namespace alm::experiment::curricula {

/// The practice stream: the family's seed and the run's together (the held-out stream is the
/// family's alone); `salt` separates the streams of one run.
std::uint64_t practice_seed(const Spec& s, std::uint64_t salt = 0);

/// Points drawn uniformly over the family's [0, 1]^dims.
class Draws {
 public:
  Draws(std::uint64_t seed, std::size_t dims) : rng_(seed), dims_(dims) {}
  std::vector<double> next() {
    std::vector<double> u(dims_);
    for (double& x : u) x = rng_.uniform();
    return u;
  }
  double uniform() { return rng_.uniform(); }

 private:
  explore::Rng rng_;
  std::size_t dims_;
};

/// The states of a candidate a score reads (family.score_states), and with family.screen the
/// states every candidate is scored on first (an eighth of them).
inline std::size_t score_states(const Spec& s) { return static_cast<std::size_t>(s.family.score_states); }
inline std::size_t screen_states(const Spec& s) { return std::max<std::size_t>(1, score_states(s) / 8); }

/// Whether a choice among `candidates` is screened (family.screen between 1 and their number).
inline bool screens(const Spec& s, std::size_t candidates) { return s.family.screen > 0 && static_cast<std::size_t>(s.family.screen) < candidates; }

/// The `keep` candidates of the largest screening scores (equals: the first), in candidate order.
std::vector<std::size_t> finalists(const std::vector<double>& screening, std::size_t keep);

/// The i-th point (i >= 1) of the Halton sequence over [0, 1)^dims (bases: the first primes).
std::vector<double> halton(std::uint64_t i, std::size_t dims);

std::unique_ptr<Curriculum> make_fixed();
std::unique_ptr<Curriculum> make_random(const Spec& s, std::size_t dims);
std::unique_ptr<Curriculum> make_cover(const Spec& s, std::size_t dims);
std::unique_ptr<Curriculum> make_max_uncertainty(const Spec& s, std::size_t dims);
std::unique_ptr<Curriculum> make_info_gain(const Spec& s, std::size_t dims);
std::unique_ptr<Curriculum> make_learning_progress(const Spec& s, std::size_t dims);

}  // namespace alm::experiment::curricula
