// Whether the run's feedback laws can work at its control step, checked before anything is
// written, and what a divergence during a run can be traced to. Private to the experiment module.
//
// A PD law tau = Kp e + Kd de/dt (Kp, Kd diagonal: a gain per joint) computed once per control
// step dt and held over it (zero-order hold) drives a joint-space inertia M(q). Where Kp is
// proportional to Kd (the same kp/kd on every joint: uniform gains, or those derived from the
// model), the modes of M^-1 Kd decouple, and along a mode whose M^-1 Kd eigenvalue is mu the
// error follows the sampled double integrator
//   x+ = x + dt v + dt^2/2 a,   v+ = v + dt a,   a = -(mu kp/kd x + mu v),
// whose two roots lie inside the unit circle (Jury's conditions) exactly when
//   dt mu < 2   and   dt kp/kd < 2.
// The first fails fast (the velocity error changes sign and grows every step) on the fastest
// mode, mu = lambda_max(M^-1 Kd) = kd / lambda_min(M) for uniform gains; the second, a law
// without enough damping, grows slowly. Joint damping and friction, not counted, only help.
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
  std::string what;             ///< "the high-gain PD of pid_completion"
  std::string kp_key, kd_key;   ///< configuration keys
  std::vector<double> kp, kd;   ///< one gain for every joint or one per joint: N m/rad, N m s/rad (N/m, N s/m on slide joints)
};

/// The PD laws the configuration's strategy applies on its task (the arm's composite controller,
/// the high gains of completion, always-PID and flailing; the particle's PD return).
std::vector<PdLaw> pd_laws(const Config& c);

/// A law's fastest mode over the movement's postures: mu = lambda_max(M(q)^-1 Kd), 1/s, and the
/// movement's time there; at the plant's start posture where there is no movement.
struct Fastest {
  double mu = 0;  ///< 1/s
  double t = 0;   ///< s into the movement
};
Fastest fastest(const sim::Plant& plant, const PdLaw& law, const std::vector<control::TrajectoryPoint>& movement);

/// The arm's PD gains the configuration leaves at their defaults, derived from the model: per
/// joint j, m_j = the largest M_jj(q) along the movement (the joint's own inertia, with the links
/// beyond it), kp_j = m_j omega^2 and kd_j = 2 zeta m_j omega (a second-order response of natural
/// frequency omega and damping ratio zeta on each joint alone): the high gains of completion and
/// flailing omega 20 rad/s, zeta 1; the composite controller's low gains omega 5 rad/s, zeta 0.5.
/// Where the control step makes dt lambda_max(M^-1 Kd) exceed 0.5 somewhere along the movement,
/// omega is lowered until it does not (a quarter of the stability limit). Each value's origin
/// says so. A law left below half its omega is a warning; high gains left below the low gains'
/// 5 rad/s throw ConfigError naming dt and the step that would keep them.
void derive_gains(Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, std::vector<std::string>& warnings);

/// Throws ConfigError, naming dt where it was set and the law's damping key otherwise, when a PD
/// law cannot be stable at the control step (dt mu >= 2), or when its gains are neither one nor
/// one per joint; adds a warning for a law without enough damping. `notes` gets one line per law
/// with its margin.
void check_feedback(const Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, std::vector<std::string>& warnings,
                    std::vector<std::string>& notes);

/// The causes of a divergence at posture q under the law `gains` selects that the run can check:
/// the control step against the model's, the law's margin there, the torque limits. One sentence
/// to append to the plant's message.
std::string divergence_causes(const Config& c, const sim::Plant& plant, const Eigen::VectorXd& q, explore::Gains gains);

}  // namespace alm::experiment
