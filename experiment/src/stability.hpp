// Whether the run's feedback laws can work at its control step, checked before anything is
// written, and what a divergence during a run can be traced to. Private to the experiment module.
//
// A PD law tau = kp e + kd de/dt computed once per control step dt and held over it (zero-order
// hold) drives a joint-space inertia M(q). Along each eigenvector of M with inertia m the error
// follows the sampled double integrator
//   x+ = x + dt v + dt^2/2 a,   v+ = v + dt a,   a = -(kp x + kd v) / m,
// whose characteristic polynomial z^2 - (2 - kp dt^2/2m - kd dt/m) z + (1 - kd dt/m + kp dt^2/2m)
// has both roots inside the unit circle (Jury's conditions) exactly when
//   kd dt / m < 2   and   kp dt < 2 kd.
// The first fails fast (the velocity error changes sign and grows every step) on the lightest
// direction, m = lambda_min(M); the second, a P law without enough damping, grows slowly. Joint
// damping and friction, not counted, only help.
#pragma once

#include "alm/experiment/config.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/explore/explorer.hpp>
#include <alm/sim/plant.hpp>

#include <string>
#include <vector>

namespace alm::experiment {

/// A PD law a run applies, with the keys its gains come from.
struct PdLaw {
  std::string what;            ///< "the high-gain PD (pid_completion)"
  std::string kp_key, kd_key;  ///< configuration keys
  double kp = 0, kd = 0;       ///< N m/rad, N m s/rad (N/m, N s/m on slide joints)
};

/// The PD laws the configuration's strategy applies on its task (the arm's composite controller,
/// the high gains of completion, always-PID and flailing; the particle's PD return).
std::vector<PdLaw> pd_laws(const Config& c);

/// The smallest inertia a PD law drives over the movement's postures (lambda_min of M(q)) and the
/// movement's time there; the plant's start posture where there is no movement.
struct Lightest {
  double inertia = 0;  ///< kg m^2 (kg on slide joints)
  double t = 0;        ///< s into the movement
};
Lightest lightest(const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement);

/// Throws ConfigError, naming dt where it was set and the law's damping key otherwise, when a PD
/// law cannot be stable at the control step; adds a warning for a law without enough damping.
/// `notes` gets one line per law with its margin.
void check_feedback(const Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, std::vector<std::string>& warnings,
                    std::vector<std::string>& notes);

/// The causes of a divergence at posture q under the law `gains` selects that the run can check:
/// the control step against the model's, the law's margin there, the torque limits. One sentence
/// to append to the plant's message.
std::string divergence_causes(const Config& c, const sim::Plant& plant, const Eigen::VectorXd& q, explore::Gains gains);

}  // namespace alm::experiment
