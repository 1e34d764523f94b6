// alm/sim/mujoco_plant.hpp — any MJCF robot on MuJoCo 2.2.2 whose hinge and slide joints are
// each driven by one motor. Degrees of freedom = actuators, in actuator order; tau is the joint
// force (motor force times gear). Ground truth comes from mj_inverse.
#pragma once

#include "alm/sim/plant.hpp"
#include "alm/sim/two_link_arm.hpp"

#include <mutex>
#include <optional>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace alm::sim {

struct MujocoParams {
  std::string model;                       ///< MJCF file
  std::optional<double> timestep;          ///< s, the integration step; default: the model's (a control step is a whole number of them)
  std::optional<std::string> integrator;   ///< "euler" or "rk4"; default: the model's
  std::optional<double> gravity;           ///< m/s^2 along -z; default: the model's gravity vector
  std::optional<Eigen::VectorXd> q0, qd0;  ///< initial state (dof); default: qpos0 and rest
  std::optional<double> torque_limit;      ///< |tau| limit on every joint, N m or N; default: the model's ranges
};

class MujocoPlant final : public Plant {
 public:
  /// Throws Error naming the file and what is wrong: missing, does not parse, no actuators, an
  /// actuator that is not a motor on a hinge or slide joint, joints without a motor, bad options.
  explicit MujocoPlant(const MujocoParams& p);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  int dof() const override { return dof_; }
  Eigen::VectorXd torque_limit() const override { return limit_; }

  /// The model's time step (or MujocoParams::timestep), s: the integration step. A step(tau, dt)
  /// of the plant is dt / model_timestep() MuJoCo steps with tau held.
  double model_timestep() const;
  double integration_step() const override { return model_timestep(); }
  /// If the model is a planar two-link chain like models/arm2.xml (two hinges about parallel
  /// axes, the second body on the first), its parameters for the closed form; else nothing.
  std::optional<ArmParams> two_link_params() const;
  const mjModel_* model() const { return m_; }

  /// The id of the site named `name`; empty: the model's last site (the tip of a chain). Throws
  /// Error naming the site (or saying that the model has none).
  int site(const std::string& name) const;
  /// Where site `site` is at posture q (dof, actuator order), m in the world frame, and if asked
  /// its translational Jacobian (3 x dof). Const: on the scratch data, behind its mutex.
  Eigen::Vector3d site_position(int site, const Eigen::VectorXd& q, Eigen::MatrixXd* jacobian = nullptr) const;
  /// Each joint's range, rad or m (dof x 2, actuator order); -inf, inf where it has none.
  Eigen::MatrixX2d joint_ranges() const;
  const mjData_* data() const { return d_; }

 protected:
  /// mj_inverse at (q, qd, qdd), on one scratch mjData behind a mutex: const calls may come
  /// from several threads at once (they take turns); step and set_state need exclusive access.
  Eigen::VectorXd compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const override;
  /// MuJoCo's joint-space inertia (mj_fullM: armature included, no friction), actuator order.
  Eigen::MatrixXd compute_mass_matrix(const Eigen::VectorXd& q) const override;
  void do_step(const Eigen::VectorXd& tau, double dt) override;
  void do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override;
  void read_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const override;
  std::string step_problem() const override { return problem_; }
  Eigen::VectorXd initial_q() const override { return q0_; }
  Eigen::VectorXd initial_qd() const override { return qd0_; }

 private:
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  mjData_* scratch_ = nullptr;
  mutable std::mutex scratch_mutex_;  ///< guards scratch_
  mutable std::vector<double> jacobian_buffer_;  ///< site_position's, guarded by scratch_mutex_
  int dof_ = 0;
  std::vector<int> qpos_adr_, dof_adr_;  ///< per actuator: its joint's qpos and dof address
  Eigen::VectorXd gear_, limit_, q0_, qd0_;
  std::string path_, problem_;
};

}  // namespace alm::sim
