#include "alm/control/min_jerk.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace alm::control {

std::vector<TrajectoryPoint> min_jerk(const std::vector<Eigen::VectorXd>& waypoints, const std::vector<double>& durations, double dt) {
  if (waypoints.size() < 2) throw std::invalid_argument("min-jerk: needs at least two waypoints");
  if (durations.size() != waypoints.size() - 1) {
    throw std::invalid_argument("min-jerk: needs one duration per segment (" + std::to_string(waypoints.size() - 1) + "), got " +
                                std::to_string(durations.size()));
  }
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("min-jerk: dt must be positive");
  const auto n = waypoints[0].size();
  if (n < 1) throw std::invalid_argument("min-jerk: waypoints are empty");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (waypoints[i].size() != n) throw std::invalid_argument("min-jerk: waypoint " + std::to_string(i) + " has the wrong size");
    if (!waypoints[i].allFinite()) throw std::invalid_argument("min-jerk: waypoint " + std::to_string(i) + " is not finite");
  }
  double total = 0;
  for (double d : durations) {
    if (!(d > 0) || !std::isfinite(d)) throw std::invalid_argument("min-jerk: durations must be positive");
    total += d;
  }
  std::vector<TrajectoryPoint> out;
  const long steps = std::lround(std::floor(total / dt + 1e-9));
  out.reserve(static_cast<std::size_t>(steps + 2));
  std::size_t seg = 0;
  double seg_start = 0;
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    while (seg + 1 < durations.size() && t >= seg_start + durations[seg] - 1e-12) seg_start += durations[seg++];
    const double T = durations[seg];
    const double r = std::clamp((t - seg_start) / T, 0.0, 1.0);
    const double r2 = r * r, r3 = r2 * r;
    const double s = r3 * (10 - 15 * r + 6 * r2);                // position profile
    const double ds = 30 * r2 * (1 - 2 * r + r2) / T;            // 30 r^2 (1 - r)^2 / T
    const double dds = 60 * r * (1 - 3 * r + 2 * r2) / (T * T);  // 60 r (1 - r)(1 - 2r) / T^2
    const Eigen::VectorXd delta = waypoints[seg + 1] - waypoints[seg];
    out.push_back({t, waypoints[seg] + s * delta, ds * delta, dds * delta});
  }
  return out;
}

}  // namespace alm::control
