// alm/control/min_jerk.hpp — minimum-jerk movements through joint-space waypoints (Flash &
// Hogan 1985): each segment goes from rest to rest along
//   q(t) = q_a + (q_b - q_a) (10 r^3 - 15 r^4 + 6 r^5),  r = t / T_seg,
// the bell-shaped velocity profile, precomputed as (q, qdot, qddot) at every control step.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace alm::control {

struct TrajectoryPoint {
  double t = 0;                ///< s
  Eigen::VectorXd q, qd, qdd;  ///< (dof)
};

/// waypoints: at least two, all of one size; durations: one per segment (> 0, s); dt > 0, s.
/// Samples t = k dt for k = 0 ... floor(total / dt); when the durations are multiples of dt
/// the last sample is the final waypoint, at rest. Throws std::invalid_argument for bad input.
std::vector<TrajectoryPoint> min_jerk(const std::vector<Eigen::VectorXd>& waypoints, const std::vector<double>& durations, double dt);

}  // namespace alm::control
