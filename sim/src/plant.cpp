#include "alm/sim/plant.hpp"

#include <cmath>
#include <sstream>

namespace alm::sim {

void check_vector(const std::string& what, const Eigen::VectorXd& v, int size) {
  if (v.size() != size) {
    throw Error(what + " has " + std::to_string(v.size()) + " entries, expected " + std::to_string(size));
  }
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(v[i])) {
      std::ostringstream msg;
      msg << what << "[" << i << "] is not finite (" << v[i] << ")";
      throw Error(msg.str());
    }
  }
}

long substeps(double dt, double h) {
  if (!(dt > 0) || !(h > 0) || !std::isfinite(dt) || !std::isfinite(h)) return 0;
  const double n = std::round(dt / h);
  // within rounding of the decimal steps people write (0.003 / 0.001 = 2.9999999999999996)
  return n >= 1 && n < 1e9 && std::abs(n * h - dt) <= 1e-9 * dt ? static_cast<long>(n) : 0;
}

Eigen::VectorXd Plant::inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
  check_vector("inverse_dynamics: q", q, dof());
  check_vector("inverse_dynamics: qd", qd, dof());
  check_vector("inverse_dynamics: qdd", qdd, dof());
  return compute_inverse_dynamics(q, qd, qdd);
}

Eigen::MatrixXd Plant::mass_matrix(const Eigen::VectorXd& q) const {
  check_vector("mass_matrix: q", q, dof());
  return compute_mass_matrix(q);
}

Eigen::MatrixXd Plant::compute_mass_matrix(const Eigen::VectorXd& q) const {
  const int n = dof();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd bias = compute_inverse_dynamics(q, zero, zero);
  Eigen::MatrixXd M(n, n);
  for (int j = 0; j < n; ++j) M.col(j) = compute_inverse_dynamics(q, zero, Eigen::VectorXd::Unit(n, j)) - bias;
  return M;
}

void Plant::init_common() {
  observed_qdd_ = Eigen::VectorXd::Zero(dof());
  applied_tau_ = Eigen::VectorXd::Zero(dof());
  q_ = qd_ = q_before_ = qd_before_ = tau_ = Eigen::VectorXd::Zero(dof());
  limit_ = torque_limit();
  reset();
}

void Plant::write_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  do_set_state(q, qd);
  read_state(q_, qd_);
}

void Plant::reset() {
  write_state(initial_q(), initial_qd());
  time_ = 0.0;
  observed_qdd_.setZero(dof());
  applied_tau_.setZero(dof());
}

void Plant::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  check_vector("set_state: q", q, dof());
  check_vector("set_state: qd", qd, dof());
  write_state(q, qd);
}

void Plant::step(const Eigen::VectorXd& tau, double dt) {
  check_vector("step: tau", tau, dof());
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("step: time step must be positive and finite (got " + std::to_string(dt) + ")");
  if (const double h = integration_step(); h > 0 && substeps(dt, h) == 0) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "step: dt = " << dt << " s is not a whole multiple of the plant's integration step " << h << " s";
    throw Error(msg.str());
  }
  tau_ = tau.cwiseMax(-limit_).cwiseMin(limit_);
  q_before_ = q_;
  qd_before_ = qd_;
  do_step(tau_, dt);
  read_state(q_, qd_);
  std::string problem = step_problem();
  if (problem.empty() && (!q_.allFinite() || !qd_.allFinite())) problem = "the state is no longer finite";
  if (!problem.empty()) {
    write_state(q_before_, qd_before_);
    std::ostringstream msg;
    msg << "simulation diverged at t = " << time_ + dt << " s: " << problem << " (state restored to t = " << time_ << " s)";
    throw Diverged(msg.str());
  }
  observed_qdd_ = (qd_ - qd_before_) / dt;
  applied_tau_ = tau_;
  time_ += dt;
}

}  // namespace alm::sim
