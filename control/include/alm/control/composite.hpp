// alm/control/composite.hpp — the composite controller of thesis section 4.1.2, as ALM's
// learning controller runs it: the learned model's torque plus low-gain feedback,
//
//   tau = g(q, qdot, qddot_d) + Kp e + Ki integral(e) + Kd edot,  e = q_d - q,  edot = qdot_d - qdot.
//
// The model is queried at the arm's *actual* state (q, qdot) and the *desired* acceleration
// qddot_d, not along the desired trajectory (q_d, qdot_d): the prediction there is the one whose
// confidence bound the trust rule reads before the controller acts on it (alm/explore/trust.hpp),
// and it is the state of the sample the learner gets next, so the bound speaks for the torque
// actually applied. Feedback corrects what the model gets wrong; its gains are low so that the
// arm stays compliant where the model is trusted (the high-gain PID of PID completion is a
// plain Pid without the model). The caller queries the model (it needs the bound too) and passes
// the torque in. ComputedTorque (computed_torque.hpp) wraps this law around a model function.
#pragma once

#include "alm/control/pid.hpp"

#include <Eigen/Core>

namespace alm::control {

class Composite {
 public:
  /// `feedback`: the low gains (N m per rad, N m s per rad), limits as Pid's (an output limit
  /// bounds the summed torque).
  explicit Composite(const PidGains& feedback) : pid_(feedback) {}
  int dof() const { return pid_.dof(); }

  /// tau for one control step of dt s: tau_model = g(q, qdot, qddot_d) (dof), e, edot the tracking
  /// errors. Allocates nothing; tau may not alias the inputs.
  void control(const Eigen::Ref<const Eigen::VectorXd>& tau_model, const Eigen::Ref<const Eigen::VectorXd>& e,
               const Eigen::Ref<const Eigen::VectorXd>& edot, double dt, Eigen::Ref<Eigen::VectorXd> tau) {
    pid_.update(tau_model, e, edot, dt, tau);
  }
  Eigen::VectorXd control(const Eigen::VectorXd& tau_model, const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double dt) {
    return pid_.update(tau_model, e, edot, dt);
  }
  void reset() { pid_.reset(); }
  const PidGains& gains() const { return pid_.gains(); }

 private:
  Pid pid_;
};

}  // namespace alm::control
