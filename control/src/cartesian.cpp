#include "alm/control/cartesian.hpp"

#include "alm/control/min_jerk.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace alm::control {

namespace {

long samples(double total, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("cartesian path: dt must be positive");
  if (!(total > 0) || !std::isfinite(total)) throw std::invalid_argument("cartesian path: its duration must be positive");
  return std::lround(total / dt);
}

}  // namespace

double min_jerk_profile(double tau) {
  const double r = std::min(1.0, std::max(0.0, tau));
  return r * r * r * (10 - 15 * r + 6 * r * r);
}

std::vector<Eigen::Vector3d> figure_eight(const Eigen::Vector3d& center, double a, double b, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                          int loops, double period, double dt) {
  if (!center.allFinite()) throw std::invalid_argument("figure-eight: the centre is not finite");
  if (!(a > 0) || !(b > 0) || !std::isfinite(a) || !std::isfinite(b)) throw std::invalid_argument("figure-eight: its sizes must be positive");
  if (std::abs(u.norm() - 1) > 1e-9 || std::abs(v.norm() - 1) > 1e-9 || std::abs(u.dot(v)) > 1e-9)
    throw std::invalid_argument("figure-eight: its plane's axes must be orthonormal");
  if (loops < 1) throw std::invalid_argument("figure-eight: needs at least one loop");
  const double total = loops * period;
  if (!(period > 0)) throw std::invalid_argument("figure-eight: the period must be positive");
  const long n = samples(total, dt);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(n + 1));
  for (long k = 0; k <= n; ++k) {
    const double phi = 2 * M_PI * loops * min_jerk_profile(static_cast<double>(k) / static_cast<double>(n));
    out.push_back(center + a * std::sin(phi) * u + b * std::sin(2 * phi) * v);
  }
  return out;
}

std::vector<Eigen::Vector3d> reaches(const Eigen::Vector3d& home, const std::vector<Eigen::Vector3d>& targets, double duration, double dt) {
  if (targets.empty()) throw std::invalid_argument("reaching: no targets");
  if (!home.allFinite()) throw std::invalid_argument("reaching: home is not finite");
  for (std::size_t i = 0; i < targets.size(); ++i)
    if (!targets[i].allFinite()) throw std::invalid_argument("reaching: target " + std::to_string(i + 1) + " is not finite");
  const long n = samples(duration, dt);
  std::vector<Eigen::Vector3d> out{home};
  for (const auto& t : targets) {
    for (const auto& [from, to] : {std::pair{home, t}, std::pair{t, home}})
      for (long k = 1; k <= n; ++k) out.push_back(from + min_jerk_profile(static_cast<double>(k) / static_cast<double>(n)) * (to - from));
  }
  return out;
}

std::vector<TrajectoryPoint> from_samples(const std::vector<Eigen::VectorXd>& q, double dt) {
  if (q.empty()) throw std::invalid_argument("movement: no samples");
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("movement: dt must be positive");
  std::vector<TrajectoryPoint> out;
  out.reserve(q.size());
  const std::size_t last = q.size() - 1;
  for (std::size_t k = 0; k <= last; ++k) {
    const Eigen::VectorXd& before = q[k == 0 ? 0 : k - 1];
    const Eigen::VectorXd& after = q[k == last ? last : k + 1];
    out.push_back({static_cast<double>(k) * dt, q[k], (after - before) / (2 * dt), (after - 2 * q[k] + before) / (dt * dt)});
  }
  return out;
}

}  // namespace alm::control
