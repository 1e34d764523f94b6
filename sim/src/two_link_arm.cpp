#include "alm/sim/two_link_arm.hpp"

#include <Eigen/LU>

#include <cmath>

namespace alm::sim {

void ArmParams::validate() const {
  auto positive = [](const char* key, double v) {
    if (!(v > 0) || !std::isfinite(v)) throw Error(std::string("arm: '") + key + "' must be positive (got " + std::to_string(v) + ")");
  };
  positive("l1", l1);
  positive("l2", l2);
  positive("m1", m1);
  positive("m2", m2);
  positive("I1", I1);
  positive("I2", I2);
  if (!(lc1 >= 0 && lc1 <= l1)) throw Error("arm: 'lc1' must lie on link 1, in [0, l1] (got " + std::to_string(lc1) + ")");
  if (!(lc2 >= 0 && lc2 <= l2)) throw Error("arm: 'lc2' must lie on link 2, in [0, l2] (got " + std::to_string(lc2) + ")");
  if (!std::isfinite(gravity)) throw Error("arm: 'gravity' must be finite");
  if (!q0.allFinite() || !qd0.allFinite()) throw Error("arm: initial state 'q0'/'qd0' must be finite");
  if (!(torque_limit.array() > 0).all()) throw Error("arm: 'torque_limit' must be positive");
}

TwoLinkArm::TwoLinkArm(const ArmParams& p) : p_(p) { p_.validate(); }

Eigen::Matrix2d TwoLinkArm::mass_matrix(const Eigen::Vector2d& q) const {
  const double c2 = std::cos(q[1]);
  Eigen::Matrix2d M;
  M(0, 0) = p_.I1 + p_.I2 + p_.m1 * p_.lc1 * p_.lc1 + p_.m2 * (p_.l1 * p_.l1 + p_.lc2 * p_.lc2 + 2 * p_.l1 * p_.lc2 * c2);
  M(0, 1) = M(1, 0) = p_.I2 + p_.m2 * (p_.lc2 * p_.lc2 + p_.l1 * p_.lc2 * c2);
  M(1, 1) = p_.I2 + p_.m2 * p_.lc2 * p_.lc2;
  return M;
}

Eigen::Vector2d TwoLinkArm::bias(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const {
  const double h = p_.m2 * p_.l1 * p_.lc2 * std::sin(q[1]);
  const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
  const double g = p_.gravity;
  return {-h * (2 * qd[0] * qd[1] + qd[1] * qd[1]) + g * ((p_.m1 * p_.lc1 + p_.m2 * p_.l1) * c1 + p_.m2 * p_.lc2 * c12),
          h * qd[0] * qd[0] + g * p_.m2 * p_.lc2 * c12};
}

Eigen::Vector2d TwoLinkArm::inverse_dynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, const Eigen::Vector2d& qdd) const {
  return mass_matrix(q) * qdd + bias(q, qd);
}

Eigen::Vector2d TwoLinkArm::forward_dynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, const Eigen::Vector2d& tau) const {
  return mass_matrix(q).inverse() * (tau - bias(q, qd));
}

double TwoLinkArm::energy(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const {
  const double kinetic = 0.5 * qd.dot(mass_matrix(q) * qd);
  const double z1 = p_.lc1 * std::sin(q[0]);
  const double z2 = p_.l1 * std::sin(q[0]) + p_.lc2 * std::sin(q[0] + q[1]);
  return kinetic + p_.gravity * (p_.m1 * z1 + p_.m2 * z2);
}

Eigen::Vector2d TwoLinkArm::elbow(const Eigen::Vector2d& q) const { return {p_.l1 * std::cos(q[0]), p_.l1 * std::sin(q[0])}; }

Eigen::Vector2d TwoLinkArm::hand(const Eigen::Vector2d& q) const {
  return elbow(q) + Eigen::Vector2d(p_.l2 * std::cos(q[0] + q[1]), p_.l2 * std::sin(q[0] + q[1]));
}

AnalyticArm::AnalyticArm(const ArmParams& p, Integrator integrator) : arm_(p), integrator_(integrator) { init_common(); }

Eigen::VectorXd AnalyticArm::compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
  return arm_.inverse_dynamics(q, qd, qdd);
}

void AnalyticArm::do_step(const Eigen::VectorXd& tau_v, double dt) {
  const Eigen::Vector2d tau = tau_v;
  auto f = [&](const Eigen::Vector2d& q, const Eigen::Vector2d& v) { return arm_.forward_dynamics(q, v, tau); };
  switch (integrator_) {
    case Integrator::euler: {
      const Eigen::Vector2d a = f(q_, qd_);
      q_ += dt * qd_;
      qd_ += dt * a;
      break;
    }
    case Integrator::semi_implicit_euler: {  // MuJoCo's "Euler": velocity first, then position
      qd_ += dt * f(q_, qd_);
      q_ += dt * qd_;
      break;
    }
    case Integrator::rk4: {  // classical Runge-Kutta on (q, qdot), tau held constant
      const Eigen::Vector2d k1q = qd_, k1v = f(q_, qd_);
      const Eigen::Vector2d k2q = qd_ + 0.5 * dt * k1v, k2v = f(q_ + 0.5 * dt * k1q, qd_ + 0.5 * dt * k1v);
      const Eigen::Vector2d k3q = qd_ + 0.5 * dt * k2v, k3v = f(q_ + 0.5 * dt * k2q, qd_ + 0.5 * dt * k2v);
      const Eigen::Vector2d k4q = qd_ + dt * k3v, k4v = f(q_ + dt * k3q, qd_ + dt * k3v);
      q_ += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd_ += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      break;
    }
  }
}

void AnalyticArm::do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  q_ = q;
  qd_ = qd;
}

}  // namespace alm::sim
