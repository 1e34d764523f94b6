// alm/sim/particle.hpp — a Newtonian particle on a nonlinear surface (thesis section 4.2.1).
//
//   m xddot = -f'(x) - c xdot + u                               (eq. 4.6)
//   u = m xddot + f'(x) + c xdot                                 (eq. 5.1, the inverse dynamics)
//
// integrated with explicit Euler, x <- x + dt xdot, xdot <- xdot + dt xddot, as in the thesis.
// One degree of freedom; u is a horizontal thrust in N.
#pragma once

#include "alm/sim/plant.hpp"
#include "alm/sim/surface.hpp"

#include <limits>

namespace alm::sim {

struct ParticleParams {
  double mass = 1.0;                                              ///< m, kg (> 0)
  double drag = 0.5;                                              ///< c, N s/m (>= 0)
  double x0 = -6.0;                                               ///< initial position, m (the thesis starts at x = -6)
  double v0 = 0.0;                                                ///< initial velocity, m/s
  double torque_limit = std::numeric_limits<double>::infinity();  ///< |u| limit, N (> 0)
  std::string surface = Surface::kDefault;
  std::string slope = Surface::kDefaultSlope;  ///< empty: numeric derivative of `surface`
};

class Particle final : public Plant {
 public:
  /// Throws Error naming the bad parameter (mass <= 0, drag < 0, bad formula, ...).
  explicit Particle(const ParticleParams& p = {});

  int dof() const override { return 1; }
  Eigen::VectorXd torque_limit() const override { return Eigen::VectorXd::Constant(1, p_.torque_limit); }

  /// Forward dynamics, eq. 4.6: xddot for thrust u at (x, xdot).
  double acceleration(double x, double v, double u) const;
  const Surface& surface() const { return surface_; }
  const ParticleParams& params() const { return p_; }

 protected:
  Eigen::VectorXd compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const override;
  void do_step(const Eigen::VectorXd& tau, double dt) override;
  void do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override;
  void read_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const override {
    q[0] = x_;
    qd[0] = v_;
  }
  Eigen::VectorXd initial_q() const override { return Eigen::VectorXd::Constant(1, p_.x0); }
  Eigen::VectorXd initial_qd() const override { return Eigen::VectorXd::Constant(1, p_.v0); }

 private:
  ParticleParams p_;
  Surface surface_;
  double x_ = 0, v_ = 0;
};

}  // namespace alm::sim
