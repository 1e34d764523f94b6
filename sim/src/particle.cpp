#include "alm/sim/particle.hpp"

#include <cmath>

namespace alm::sim {

namespace {

const ParticleParams& validated(const ParticleParams& p) {
  auto bad = [](const std::string& key, const std::string& why, double v) {
    throw Error("particle: '" + key + "' " + why + " (got " + std::to_string(v) + ")");
  };
  if (!(p.mass > 0) || !std::isfinite(p.mass)) bad("mass", "must be positive", p.mass);
  if (!(p.drag >= 0) || !std::isfinite(p.drag)) bad("drag", "must be >= 0", p.drag);
  if (!std::isfinite(p.x0)) bad("x0", "must be finite", p.x0);
  if (!std::isfinite(p.v0)) bad("v0", "must be finite", p.v0);
  if (!(p.torque_limit > 0)) bad("torque_limit", "must be positive", p.torque_limit);
  return p;
}

}  // namespace

Particle::Particle(const ParticleParams& p) : p_(validated(p)), surface_(p.surface, p.slope) { init_common(); }

double Particle::acceleration(double x, double v, double u) const { return (-surface_.slope(x) - p_.drag * v + u) / p_.mass; }

Eigen::VectorXd Particle::compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
  return Eigen::VectorXd::Constant(1, p_.mass * qdd[0] + surface_.slope(q[0]) + p_.drag * qd[0]);  // eq. 5.1
}

void Particle::do_step(const Eigen::VectorXd& tau, double dt) {
  const double a = acceleration(x_, v_, tau[0]);
  x_ += dt * v_;  // explicit Euler: position with the old velocity
  v_ += dt * a;
}

void Particle::do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  x_ = q[0];
  v_ = qd[0];
}

}  // namespace alm::sim
