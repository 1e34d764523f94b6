// The arm task (thesis sections 4.1.2, 4.2.2, 5.2), a track task: follow one fixed minimum-jerk
// movement with a composite controller, the learned model's torque plus low-gain PD feedback,
//   tau = g_model(q, qd, qdd_d) + kp (q_d - q) + kd (qd_d - qd).
// Trials repeat until the model's nMSE on the movement (its desired states, against the true
// inverse dynamics) is below arm.nmse_threshold, or max_trials. At every step the strategy
// (alm::explore: pid_completion, pid_always, random, none) applies the composite command or
// explores; a strategy that gathers data before the trials (random flailing) is followed by a
// single trial of tracking. The model's nMSE on the movement is checked every arm.eval_every
// samples (scoring only: what the run does is the same without it) and at the end of every trial.
#include "session.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/control/pid.hpp>

#include <cmath>
#include <limits>

namespace alm::experiment {

std::vector<control::TrajectoryPoint> arm_movement(const Config& c) {
  const ArmTaskParams t = arm_task_params(c);
  return control::min_jerk(t.waypoints, t.durations, c.number("dt"));
}

void run_arm(Session& s) {
  const ArmTaskParams t = arm_task_params(s.config);
  const RunParams& run = s.params;
  s.set_movement(arm_movement(s.config), t.nmse_threshold);
  const auto& traj = s.movement();
  const int n = s.plant->dof();
  const Eigen::VectorXd none;

  // Thesis step 1: a random data cloud at the start.
  s.trial = 1;
  s.plant->reset();
  s.plant->set_state(traj.front().q, traj.front().qd);
  for (long k = 0; k < run.initial_cloud; ++k) {
    Eigen::VectorXd u(n);
    for (int i = 0; i < n; ++i) u[i] = s.random.normal(0.0, run.initial_std);
    s.act(u, Mode::initial, none, nullptr, Gains::low);
  }

  int first = 1, last = run.max_trials;
  if (const auto gathered = s.explorer().gather(s)) {
    TrialRecord rec;
    rec.trial = 1;
    rec.end = gathered->learned ? "explored" : "budget";
    rec.nmse_task = s.last_task_nmse();
    rec.exploring = gathered->samples;
    rec.initial = s.samples(Mode::initial);
    rec.steps = rec.exploring + rec.initial;
    s.trial_done(rec);
    first = last = 2;
  }

  for (int trial = first; trial <= last; ++trial) {
    s.begin_trial(trial);
    explore::Explorer& explorer = s.explorer();
    s.plant->set_state(traj.front().q, traj.front().qd);
    TrialRecord rec;
    rec.trial = trial;
    const long before[3] = {s.samples(Mode::initial), s.samples(Mode::controlled), s.samples(Mode::exploring)};
    const int setpoints_before = s.setpoints;
    double sq = 0;
    control::Pid feedback(control::PidGains::uniform(n, t.kp, 0.0, t.kd));  // the composite's low gains
    explore::Step step;
    for (std::size_t k = 0; k + 1 < traj.size(); ++k) {
      const auto& d = traj[k];
      step.q = s.plant->q();
      step.qd = s.plant->qd();
      step.qdd_desired = d.qdd;
      step.error = d.q - step.q;
      step.error_rate = d.qd - step.qd;
      step.p = s.predict(step.q, step.qd, d.qdd);
      step.command = feedback.update(step.p.tau, step.error, step.error_rate, run.dt);  // model torque + low-gain PD
      explorer.step(s, step);
      const double err = (s.plant->q() - traj[k + 1].q).norm();
      sq += err * err;
      // Scoring only, as often as the flailing baseline is scored: samples_to_threshold counts
      // the samples up to the first check below the threshold, not up to the end of its trial.
      if ((k + 1) % static_cast<std::size_t>(t.eval_every) == 0 && k + 2 < traj.size()) s.task_learned();
    }
    rec.tracking_rmse = std::sqrt(sq / static_cast<double>(traj.size() - 1));
    rec.reached = s.task_learned();
    rec.nmse_task = s.last_task_nmse();
    rec.end = rec.reached ? "tracked" : "continue";
    explorer.end_trial(s, rec.end);
    rec.initial = s.samples(Mode::initial) - before[0];
    rec.controlled = s.samples(Mode::controlled) - before[1];
    rec.exploring = s.samples(Mode::exploring) - before[2];
    rec.steps = rec.initial + rec.controlled + rec.exploring;
    rec.setpoints = s.setpoints - setpoints_before;
    s.trial_done(rec);
    if (rec.reached) break;
  }
}

}  // namespace alm::experiment
