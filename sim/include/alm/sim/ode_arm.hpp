// alm/sim/ode_arm.hpp — the thesis's two-joint arm on the Open Dynamics Engine 0.16, as the
// thesis built it: two rigid bodies joined by hinges, same parameters and conventions as
// alm/sim/two_link_arm.hpp, integrated by dWorldStep (first order, semi-implicit).
#pragma once

#include "alm/sim/plant.hpp"
#include "alm/sim/two_link_arm.hpp"

#include <memory>
#include <string>

namespace alm::sim {

class OdeArm final : public Plant {
 public:
  explicit OdeArm(const ArmParams& p = {});
  ~OdeArm() override;
  OdeArm(const OdeArm&) = delete;
  OdeArm& operator=(const OdeArm&) = delete;

  int dof() const override { return 2; }
  Eigen::VectorXd torque_limit() const override { return model_.params().torque_limit; }
  const TwoLinkArm& model() const { return model_; }

 protected:
  /// The closed form of the same arm (ODE has no inverse dynamics).
  Eigen::VectorXd compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const override;
  void do_step(const Eigen::VectorXd& tau, double dt) override;
  void do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override;
  void read_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const override {
    q = q_;
    qd = joint_rates();
  }
  Eigen::Vector2d joint_rates() const;
  Eigen::VectorXd initial_q() const override { return model_.params().q0; }
  Eigen::VectorXd initial_qd() const override { return model_.params().qd0; }
  std::string step_problem() const override { return problem_; }

 private:
  static constexpr double kMaxVelocityJump = 1e4;  ///< rad/s in one step
  static constexpr double kMaxVelocity = 1e5;      ///< rad/s
  struct World;
  TwoLinkArm model_;
  std::unique_ptr<World> w_;
  Eigen::Vector2d q_;  ///< unwrapped joint angles (ODE reports them in [-pi, pi])
  std::string problem_;
};

}  // namespace alm::sim
