// alm/control/computed_torque.hpp — control from an inverse-dynamics model tau = g(q, qdot, qddot):
// the learner later, the true inverse dynamics now (thesis section 2.1.2, after Moore 1990).
//
//   open loop             tau = g(q, qdot, qddot_d)
//   composite             tau = g(q, qdot, qddot_d) + PID(q_d - q, qdot_d - qdot)
//                         (the learning controller's law, section 4.1.2: composite.hpp says why
//                         the model is asked at the actual state)
//   computed torque       qddot_out = qddot_d + PID(q_d - q, qdot_d - qdot),
//                         tau = g(q, qdot, qddot_out)
//                         (the feedback shapes the acceleration; the model makes it happen)
#pragma once

#include "alm/control/composite.hpp"
#include "alm/control/pid.hpp"

#include <Eigen/Core>

#include <functional>
#include <optional>

namespace alm::control {

/// Any model that maps (q, qdot, qddot) to tau.
using InverseModel = std::function<Eigen::VectorXd(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd)>;

enum class CompositeMode { open_loop, composite, computed_torque };

class ComputedTorque {
 public:
  /// pid is required for the two modes with feedback (gains in N m per rad for composite, in
  /// rad/s^2 per rad for computed_torque).
  ComputedTorque(InverseModel model, CompositeMode mode, std::optional<PidGains> pid = std::nullopt);

  /// tau for the current state and the desired point of the trajectory, for a step of dt s.
  Eigen::VectorXd control(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& q_d, const Eigen::VectorXd& qd_d,
                          const Eigen::VectorXd& qdd_d, double dt);
  void reset();
  CompositeMode mode() const { return mode_; }

 private:
  InverseModel model_;
  CompositeMode mode_;
  std::optional<Composite> composite_;
  std::optional<Pid> pid_;
};

}  // namespace alm::control
