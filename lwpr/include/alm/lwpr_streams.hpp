// alm/lwpr_streams.hpp — reproducible data streams for demonstrating and benchmarking LWPR.
//
//   cross    2 -> 1   the "cross" of Vijayakumar, D'Souza & Schaal (2005), Fig. 4:
//                     y = max(exp(-10 x1^2), exp(-50 x2^2), 1.25 exp(-5 (x1^2 + x2^2))),
//                     x ~ U[-1, 1]^2, training targets with U(-0.05, 0.05) noise; the test set
//                     is the noise-free 41 x 41 grid on [-1, 1]^2.
//   joints-J 3J -> J  inverse-dynamics-like data of a J-joint mechanism moving along a smooth
//                     trajectory: inputs (q, qdot, qddot), outputs
//                     tau = M(q) qddot + c(q, qdot) + g(q) + 0.2 qdot (synthetic but smooth,
//                     coupled and nonlinear like a rigid-body model), plus U(-0.05, 0.05) noise.
//                     joints-2 is 6 -> 2 (a two-joint arm), joints-7 is 21 -> 7 (a 7-DOF arm,
//                     the shape of the SARCOS benchmark). The movement repeats every 20 s;
//                     samples follow it at 10 ms steps; test rows are noise-free samples at
//                     random times of the same movement.
//
// Rows are (x..., y...). Every stream is a pure function of (name, rows, seed).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace alm::lwpr::streams {

struct Stream {
  int n_in = 0;
  int n_out = 0;
  std::vector<std::vector<double>> rows;  ///< each row: n_in inputs then n_out outputs
};

inline double cross(double x1, double x2) {
  const double a = std::exp(-10 * x1 * x1);
  const double b = std::exp(-50 * x2 * x2);
  const double c = 1.25 * std::exp(-5 * (x1 * x1 + x2 * x2));
  return std::max(a, std::max(b, c));
}

namespace detail {

// Uniform double in [lo, hi) from the top 53 bits (portable, unlike uniform_real_distribution).
inline double uniform(std::mt19937_64& g, double lo, double hi) { return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1.0p-53; }

struct Joints {
  int J;
  std::vector<double> amp, omega, phase;  // two sinusoids per joint: index 2j, 2j+1

  Joints(int j, std::uint64_t seed) : J(j) {
    std::mt19937_64 g(seed ^ 0x9e3779b97f4a7c15ull);
    for (int i = 0; i < 2 * J; ++i) {
      amp.push_back(uniform(g, 0.3, 0.8));
      // 0.1 to 0.5 Hz in steps of 0.05 Hz: the movement repeats every 20 s, like a task
      // practised over and over.
      omega.push_back(2 * M_PI * 0.05 * static_cast<double>(2 + g() % 9));
      phase.push_back(uniform(g, 0, 2 * M_PI));
    }
  }

  // Row (q, qd, qdd, tau) at time t.
  std::vector<double> sample(double t) const {
    std::vector<double> q(J), qd(J), qdd(J);
    for (int j = 0; j < J; ++j) {
      for (int k = 2 * j; k < 2 * j + 2; ++k) {
        const double s = std::sin(omega[k] * t + phase[k]), c = std::cos(omega[k] * t + phase[k]);
        q[j] += amp[k] * s;
        qd[j] += amp[k] * omega[k] * c;
        qdd[j] -= amp[k] * omega[k] * omega[k] * s;
      }
    }
    std::vector<double> row;
    row.insert(row.end(), q.begin(), q.end());
    row.insert(row.end(), qd.begin(), qd.end());
    row.insert(row.end(), qdd.begin(), qdd.end());
    for (int j = 0; j < J; ++j) {
      double tau = 0;
      for (int k = 0; k < J; ++k) {
        // inertia: diagonal 1 + 0.3 cos q_j, coupling 0.2 cos(q_j - q_k) / (1 + |j - k|)
        const double Mjk = j == k ? 1.0 + 0.3 * std::cos(q[j]) : 0.2 * std::cos(q[j] - q[k]) / (1 + std::abs(j - k));
        tau += Mjk * qdd[k];
        if (k != j) tau += 0.1 * std::sin(q[j] - q[k]) * qd[k] * qd[k];  // velocity coupling
      }
      const double next = j + 1 < J ? q[j + 1] : 0.0;
      tau += 2.0 * std::sin(q[j]) + 0.5 * std::sin(q[j] + next) + 0.2 * qd[j];  // gravity, friction
      row.push_back(tau);
    }
    return row;
  }
};

inline int parse_joints(const std::string& name) {
  if (name.rfind("joints-", 0) != 0) return 0;
  try {
    const int J = std::stoi(name.substr(7));
    return J >= 1 && J <= 64 ? J : 0;
  } catch (...) {
    return 0;
  }
}

}  // namespace detail

/// Names make() accepts.
inline std::vector<std::string> names() { return {"cross", "joints-2", "joints-7"}; }

/// What make() writes for a training stream of `rows` samples: the stream itself; its noise-free
/// test set (cross: the 1681-point grid; joints-J: 2000 samples at random times of the same
/// movement); or a held-out set of 2000 noisy samples drawn like the training stream but
/// independently of it (cross: uniform inputs; joints-J: random times of the same movement),
/// the targets a calibrated bound must cover.
enum class Part { train, test, held_out };

/// Throws std::invalid_argument for an unknown name.
inline Stream make(const std::string& name, long rows, std::uint64_t seed, Part part) {
  Stream s;
  if (rows < 0) throw std::invalid_argument("stream rows must be >= 0");
  const bool test = part == Part::test;
  constexpr long kHeldOut = 2000;
  constexpr std::uint64_t kHeldOutSalt = 0x5851f42d4c957f2dull;
  std::mt19937_64 g(part == Part::held_out ? seed ^ kHeldOutSalt : seed);
  if (name == "cross") {
    s.n_in = 2, s.n_out = 1;
    if (part == Part::held_out) rows = kHeldOut;
    if (test) {
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 40; ++j) {
          const double x1 = -1.0 + 0.05 * j, x2 = -1.0 + 0.05 * i;
          s.rows.push_back({x1, x2, cross(x1, x2)});
        }
      return s;
    }
    for (long i = 0; i < rows; ++i) {
      const double x1 = detail::uniform(g, -1, 1);
      const double x2 = detail::uniform(g, -1, 1);
      s.rows.push_back({x1, x2, cross(x1, x2) + detail::uniform(g, -0.05, 0.05)});
    }
    return s;
  }
  if (const int J = detail::parse_joints(name)) {
    s.n_in = 3 * J, s.n_out = J;
    const detail::Joints joints(J, seed);
    const double dt = 0.01, T = std::max(1L, rows) * dt;
    std::mt19937_64 noise(part == Part::held_out ? (seed + 1) ^ kHeldOutSalt : seed + 1);
    const long n = part == Part::train ? rows : kHeldOut;
    for (long i = 0; i < n; ++i) {
      const double t = part == Part::train ? i * dt : detail::uniform(noise, 0, T);
      auto row = joints.sample(t);
      if (!test)
        for (int j = 0; j < J; ++j) row[3 * J + j] += detail::uniform(noise, -0.05, 0.05);
      s.rows.push_back(std::move(row));
    }
    return s;
  }
  throw std::invalid_argument("unknown stream '" + name + "' (known: cross, joints-J for J = 1..64)");
}

/// A training stream (test = false) or its test set (test = true); see Part.
inline Stream make(const std::string& name, long rows, std::uint64_t seed, bool test = false) {
  return make(name, rows, seed, test ? Part::test : Part::train);
}

}  // namespace alm::lwpr::streams
