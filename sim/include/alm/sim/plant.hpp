// alm/sim/plant.hpp — the one small interface every simulated body implements.
//
// A plant has `dof` actuated degrees of freedom with positions q and velocities qdot (rad or m,
// rad/s or m/s). step(tau, dt) applies generalised forces tau (N m or N) for dt seconds. What a
// real robot would measure of the result is observed_acceleration(): the change of velocity over
// the last step divided by dt. inverse_dynamics(q, qdot, qddot) is the true tau — ground truth,
// used only to score a learned model, never to train it.
//
// Threads: the const calls (inverse_dynamics, q, qd, ...) may run on several threads at once;
// step, set_state and reset need exclusive access.
#pragma once

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace alm::sim {

/// Bad configuration, bad input (NaN torques, non-positive time steps) and diverging simulations.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A step after which the state was not finite or the physics engine warned (the state was
/// restored to what it was before the step).
class Diverged : public Error {
 public:
  using Error::Error;
};

class Plant {
 public:
  virtual ~Plant() = default;

  virtual int dof() const = 0;
  const Eigen::VectorXd& q() const { return q_; }    ///< (dof), as of the last step, set_state or reset
  const Eigen::VectorXd& qd() const { return qd_; }  ///< (dof)
  double time() const { return time_; }    ///< simulated seconds since the last reset

  /// Largest |tau| per degree of freedom (+inf where unlimited); step() saturates to it.
  virtual Eigen::VectorXd torque_limit() const = 0;

  /// Applies tau (dof) for dt > 0 seconds, held constant (zero-order hold) over the integration
  /// steps dt is made of. Throws Error for a wrong size, a non-finite tau, a non-positive dt or
  /// one that is not a whole multiple of integration_step() (the state is then unchanged), and
  /// when the simulation diverges (non-finite state or a physics engine warning): the state is
  /// then restored to what it was before the step, so a NaN never propagates.
  void step(const Eigen::VectorXd& tau, double dt);

  /// (qd after - qd before) / dt of the last step (zero before the first).
  const Eigen::VectorXd& observed_acceleration() const { return observed_qdd_; }
  /// The torque actually applied in the last step (tau after saturation).
  const Eigen::VectorXd& applied_torque() const { return applied_tau_; }

  /// Back to the configured initial state, time 0.
  void reset();
  /// Puts the plant at (q, qd), keeping the time. Throws Error for wrong sizes or non-finite values.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

  /// tau such that the plant at (q, qd) accelerates with qdd (each of size dof). Throws Error
  /// for wrong sizes or non-finite values.
  Eigen::VectorXd inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const;

  /// M(q), the joint-space inertia (dof x dof, kg m^2 or kg) that relates a change of
  /// acceleration to a change of torque: tau(q, qd, qdd + a) - tau(q, qd, qdd) = M(q) a. Ground
  /// truth like inverse_dynamics, for checks (a sampled PD is stable only while kd dt
  /// lambda_max(M^-1) < 2), never for learning. Throws Error for a wrong size or a non-finite q.
  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) const;

  /// The step of the integrator, s, where the plant has one of its own (an MJCF model's
  /// timestep); step()'s dt must then be a whole multiple of it. 0: any dt.
  virtual double integration_step() const { return 0.0; }

 protected:
  /// The inverse dynamics for already validated arguments.
  virtual Eigen::VectorXd compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const = 0;
  /// M(q) for a validated q; by default column j is inverse_dynamics(q, 0, e_j) -
  /// inverse_dynamics(q, 0, 0), exact for rigid bodies (tau is affine in qdd). Plants whose
  /// inverse dynamics hold forces that are not (dry friction) override it.
  virtual Eigen::MatrixXd compute_mass_matrix(const Eigen::VectorXd& q) const;
  /// Integrates one step with an already validated and saturated tau.
  virtual void do_step(const Eigen::VectorXd& tau, double dt) = 0;
  /// Writes the state; called with validated sizes and values.
  virtual void do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) = 0;
  /// Reads the state into q and qd (each already of size dof); the base class keeps it for q()
  /// and qd(), so that reading the state never allocates.
  virtual void read_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const = 0;
  /// Returns an empty string, or what went wrong in the last do_step (an engine warning).
  virtual std::string step_problem() const { return {}; }
  /// The configured initial state.
  virtual Eigen::VectorXd initial_q() const = 0;
  virtual Eigen::VectorXd initial_qd() const = 0;
  /// Subclasses call this at the end of their constructor (after it, torque_limit() is fixed).
  void init_common();

 private:
  void write_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

  double time_ = 0.0;
  Eigen::VectorXd observed_qdd_, applied_tau_;
  Eigen::VectorXd q_, qd_;                      ///< the state
  Eigen::VectorXd q_before_, qd_before_, tau_;  ///< step's scratch: the state before, the saturated tau
  Eigen::VectorXd limit_;                       ///< torque_limit()
};

/// How many integration steps of h seconds make a control step of dt seconds: dt / h where that
/// is a whole number (to 1e-9 relative), else 0.
long substeps(double dt, double h);

/// Checks a vector's size and finiteness; `what` names it in the message.
void check_vector(const std::string& what, const Eigen::VectorXd& v, int size);

}  // namespace alm::sim
