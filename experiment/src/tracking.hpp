// How well the learned model serves a movement it never practised: the movement followed on a
// twin of the plant, learning off, by one of three laws (thesis section 4.1.2's composite law and
// its two limits). Scoring only; private to the experiment module.
//
//   learned  the learned model's torque at (q, qd, qdd_d) plus the task's low-gain PD (arm.kp, arm.kd)
//   truth    the same with the true inverse dynamics instead of the model: the best the composite
//            law can do with these gains
//   pid      the high-gain PD alone (the completion gains), no model: what PID completion falls back on
#pragma once

#include <alm/control/min_jerk.hpp>
#include <alm/control/pid.hpp>
#include <alm/learn/learner.hpp>
#include <alm/sim/plant.hpp>

#include <vector>

namespace alm::experiment {

enum class TrackingLaw { learned, truth, pid };

struct TrackingGains {
  control::PidGains low;   ///< the composite law's feedback
  control::PidGains high;  ///< the PD alone
};

/// The RMSE of the joint-vector error (rad) along `movement` followed from its first state on
/// `twin` with `law` (`model`: the learned one's). A twin that diverges scores +inf. With `path`,
/// the angles reached after each step (as many as the movement has points, less one, or fewer
/// where it diverged).
double track(sim::Plant& twin, const std::vector<control::TrajectoryPoint>& movement, double dt, TrackingLaw law, const TrackingGains& gains,
             const learn::Learner* model, std::vector<Eigen::VectorXd>* path = nullptr);

/// The median of finite and infinite scores alike (NaN for none).
double median(std::vector<double> v);

}  // namespace alm::experiment
