// alm/control/cartesian.hpp — Cartesian paths of an arm's tip, timed by minimum jerk (Flash &
// Hogan 1985), sampled at every control step: the figure-eight and the reaching movements of
// configs/arm7.toml. The joint-space movement follows from them by inverse kinematics
// (alm/sim/ik.hpp).
#pragma once

#include "alm/control/min_jerk.hpp"

#include <Eigen/Core>

#include <vector>

namespace alm::control {

/// The minimum-jerk profile r(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1]: from rest to rest.
double min_jerk_profile(double tau);

/// A figure-eight (a 1:2 Lissajous curve) around `center`, in the plane of the unit vectors
/// `u` (its width, half-width a) and `v` (its height, half-height b):
///   p(phi) = center + a sin(phi) u + b sin(2 phi) v,  phi = 2 pi loops r(t / T),  T = loops period,
/// starting and ending at rest at the centre (its crossing point). Samples t = k dt, k = 0 ...
/// round(T / dt). Throws std::invalid_argument for bad input (non-positive sizes, periods, dt;
/// u and v not orthonormal; loops < 1).
std::vector<Eigen::Vector3d> figure_eight(const Eigen::Vector3d& center, double a, double b, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                          int loops, double period, double dt);

/// Reaching movements from `home` to each target and back, straight lines, each leg of
/// `duration` seconds from rest to rest. Throws std::invalid_argument for bad input.
std::vector<Eigen::Vector3d> reaches(const Eigen::Vector3d& home, const std::vector<Eigen::Vector3d>& targets, double duration, double dt);

/// Joint-space samples (one per control step) as a movement: velocities and accelerations by
/// central differences, the ends held at rest (the paths above start and end at rest).
std::vector<TrajectoryPoint> from_samples(const std::vector<Eigen::VectorXd>& q, double dt);

}  // namespace alm::control
