#include "alm/control/computed_torque.hpp"

#include <stdexcept>

namespace alm::control {

ComputedTorque::ComputedTorque(InverseModel model, CompositeMode mode, std::optional<PidGains> pid) : model_(std::move(model)), mode_(mode) {
  if (!model_) throw std::invalid_argument("computed torque: no model");
  if (mode != CompositeMode::open_loop) {
    if (!pid) throw std::invalid_argument("computed torque: the modes with feedback need PID gains");
    if (mode == CompositeMode::composite)
      composite_.emplace(*pid);
    else
      pid_.emplace(*pid);
  }
}

void ComputedTorque::reset() {
  if (pid_) pid_->reset();
  if (composite_) composite_->reset();
}

Eigen::VectorXd ComputedTorque::control(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& q_d, const Eigen::VectorXd& qd_d,
                                        const Eigen::VectorXd& qdd_d, double dt) {
  switch (mode_) {
    case CompositeMode::open_loop:
      return model_(q, qd, qdd_d);
    case CompositeMode::composite:
      return composite_->control(model_(q, qd, qdd_d), q_d - q, qd_d - qd, dt);
    case CompositeMode::computed_torque:
      return model_(q, qd, qdd_d + pid_->update(q_d - q, qd_d - qd, dt));
  }
  throw std::logic_error("computed torque: unknown mode");
}

}  // namespace alm::control
