// alm/sim/two_link_arm.hpp — the thesis's planar two-joint arm in closed form.
//
// Two rigid links in a vertical plane (x horizontal, z up), hinges about the y axis. q1 is the
// angle of link 1 from +x towards +z, q2 the angle of link 2 relative to link 1 (rad). Link i has
// length l_i, mass m_i, centre of mass at lc_i along the link and inertia I_i about it.
//
//   M(q) qddot + C(q, qdot) qdot + g(q) = tau
//   M11 = I1 + I2 + m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2)
//   M12 = M21 = I2 + m2 (lc2^2 + l1 lc2 cos q2),   M22 = I2 + m2 lc2^2
//   C qdot = h (-2 q1dot q2dot - q2dot^2, q1dot^2),  h = m2 l1 lc2 sin q2
//   g = g0 ((m1 lc1 + m2 l1) cos q1 + m2 lc2 cos(q1 + q2), m2 lc2 cos(q1 + q2))
//
// TwoLinkArm is the oracle the engines are tested against; AnalyticArm makes it a plant.
#pragma once

#include "alm/sim/plant.hpp"

#include <Eigen/Core>

#include <limits>

namespace alm::sim {

struct ArmParams {
  double l1 = 0.5, l2 = 0.5;                             ///< link lengths, m
  double lc1 = 0.25, lc2 = 0.25;                         ///< joint to centre of mass, m
  double m1 = 1.0, m2 = 1.0;                             ///< masses, kg
  double I1 = 1.0 / 48, I2 = 1.0 / 48;                   ///< inertias about the centres of mass, kg m^2 (m l^2 / 12)
  double gravity = 9.81;                                 ///< g0, m/s^2, pulling towards -z (0: a horizontal arm)
  Eigen::Vector2d q0 = Eigen::Vector2d(-M_PI / 2, 0.0);  ///< initial angles: hanging down
  Eigen::Vector2d qd0 = Eigen::Vector2d::Zero();
  Eigen::Vector2d torque_limit = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());  ///< N m

  /// Throws Error naming the first bad value (non-positive length, mass or inertia, lc outside
  /// the link, ...).
  void validate() const;
};

class TwoLinkArm {
 public:
  explicit TwoLinkArm(const ArmParams& p);
  const ArmParams& params() const { return p_; }

  Eigen::Matrix2d mass_matrix(const Eigen::Vector2d& q) const;
  /// C(q, qdot) qdot + g(q)
  Eigen::Vector2d bias(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const;
  Eigen::Vector2d inverse_dynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, const Eigen::Vector2d& qdd) const;
  Eigen::Vector2d forward_dynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, const Eigen::Vector2d& tau) const;
  /// Kinetic plus potential energy, J (potential zero at z = 0).
  double energy(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const;
  /// Elbow and hand positions (x, z), m.
  Eigen::Vector2d elbow(const Eigen::Vector2d& q) const;
  Eigen::Vector2d hand(const Eigen::Vector2d& q) const;

 private:
  ArmParams p_;
};

enum class Integrator { euler, semi_implicit_euler, rk4 };

/// The closed-form arm as a plant, integrated with the chosen method (default RK4).
class AnalyticArm final : public Plant {
 public:
  explicit AnalyticArm(const ArmParams& p = {}, Integrator integrator = Integrator::rk4);

  int dof() const override { return 2; }
  Eigen::VectorXd torque_limit() const override { return arm_.params().torque_limit; }
  const TwoLinkArm& model() const { return arm_; }

 protected:
  Eigen::VectorXd compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const override;
  void do_step(const Eigen::VectorXd& tau, double dt) override;
  void do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override;
  void read_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const override {
    q = q_;
    qd = qd_;
  }
  Eigen::VectorXd initial_q() const override { return arm_.params().q0; }
  Eigen::VectorXd initial_qd() const override { return arm_.params().qd0; }

 private:
  TwoLinkArm arm_;
  Integrator integrator_;
  Eigen::Vector2d q_, qd_;
};

}  // namespace alm::sim
