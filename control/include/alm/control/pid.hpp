// alm/control/pid.hpp — PID per joint with output and integral limits (thesis section 2.1.2):
//
//   u = Kp e + Ki integral(e) + Kd edot,  e = q_desired - q,  edot = qdot_desired - qdot,
//
// with the integral clamped to +-integral_limit (anti-windup) and u to +-output_limit; with a
// feedforward term (the composite controller of section 4.1.2: the model's torque plus PID),
//   u = u_ff + Kp e + Ki integral(e) + Kd edot,
// summed in that order.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace alm::control {

struct PidGains {
  Eigen::VectorXd kp, ki, kd;      ///< (dof), >= 0
  Eigen::VectorXd integral_limit;  ///< (dof), > 0 (+inf: none), bound on |integral(e)|
  Eigen::VectorXd output_limit;    ///< (dof), > 0 (+inf: none), bound on |u|

  /// Same gains on every joint, no limits.
  static PidGains uniform(int dof, double kp, double ki, double kd);
  /// A PD (no integral term, no limits) whose kp and kd each hold one gain for every joint or
  /// one per joint. Throws std::invalid_argument for another size.
  static PidGains pd(int dof, const std::vector<double>& kp, const std::vector<double>& kd);
};

class Pid {
 public:
  /// Throws std::invalid_argument for mismatched sizes, negative gains or non-positive limits.
  explicit Pid(const PidGains& g);
  int dof() const { return static_cast<int>(g_.kp.size()); }
  const PidGains& gains() const { return g_; }

  /// One control step of dt seconds; returns u (dof).
  Eigen::VectorXd update(const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double dt);
  /// The same with a feedforward term u_ff (dof) added first.
  Eigen::VectorXd update(const Eigen::VectorXd& feedforward, const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double dt);
  /// The same into `u` (dof), allocating nothing (a real-time loop): u may not alias the inputs.
  void update(const Eigen::Ref<const Eigen::VectorXd>& feedforward, const Eigen::Ref<const Eigen::VectorXd>& e,
              const Eigen::Ref<const Eigen::VectorXd>& edot, double dt, Eigen::Ref<Eigen::VectorXd> u);
  void reset() { integral_.setZero(); }
  const Eigen::VectorXd& integral() const { return integral_; }

 private:
  void integrate(const Eigen::Ref<const Eigen::VectorXd>& e, const Eigen::Ref<const Eigen::VectorXd>& edot, double dt);

  PidGains g_;
  bool has_output_limit_ = false;  ///< any finite output limit (none: u is returned as summed, NaN and all)
  Eigen::VectorXd integral_;
};

}  // namespace alm::control
