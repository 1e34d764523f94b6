// alm/sim/ik.hpp — inverse kinematics of an MJCF arm's tip along a Cartesian path: damped
// least squares on MuJoCo's site Jacobians (Wampler 1986; Nakamura & Hanafusa 1986), the
// redundancy resolved towards a rest posture in the Jacobian's null space (Liegeois 1977).
//
// Each sample is solved to convergence from the previous sample's solution, iterating
//   dq = J+ e + (I - J+ J) (q_rest - q),   J+ = J^T (J J^T + lambda^2 I)^-1,
// until the tip error and the null-space step are below the tolerance. Its fixed point (the
// tip on the path, the posture nearest the rest posture on the self-motion manifold) depends on
// the target, not on the iterations, so the joint movement is smooth enough to differentiate
// twice at the control rate (alm::control::from_samples).
#pragma once

#include "alm/sim/mujoco_plant.hpp"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace alm::sim {

struct IkParams {
  double damping = 1e-3;          ///< lambda, m
  double tolerance = 1e-11;       ///< tip error, m, and null-space step, rad
  int max_iterations = 500;       ///< per sample
  double reach_tolerance = 1e-6;  ///< a sample whose tip error stays above this is unreachable, m
};

/// Why a path cannot be followed: the first sample that fails, and how.
class IkError : public Error {
 public:
  IkError(const std::string& what, std::size_t sample, double distance) : Error(what), sample(sample), distance(distance) {}
  std::size_t sample;  ///< index into the path
  double distance;     ///< where the tip stayed, m from the target (0 when a joint range failed)
};

/// Joint postures (dof, actuator order) that put `site` on every point of `path` in turn, the
/// first solved from q_start. Throws IkError for a point out of reach (the message gives the
/// point and the distance left) or a posture outside a joint's range (the joint and its range).
std::vector<Eigen::VectorXd> follow_path(const MujocoPlant& plant, int site, const std::vector<Eigen::Vector3d>& path, const Eigen::VectorXd& q_start,
                                         const Eigen::VectorXd& q_rest, const IkParams& params = {});

}  // namespace alm::sim
