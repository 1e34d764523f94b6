// The arm task (thesis sections 4.1.2, 4.2.2, 5.2): track one fixed minimum-jerk movement with
// a composite controller, the learned model's torque plus low-gain PID feedback. Trials repeat
// until the model's nMSE on the movement (its desired states, against the true inverse
// dynamics) is below arm.nmse_threshold, or max_trials.
//
// strategy = pid_completion (thesis: the second incarnation of the algorithm): while the bound
//   is below theta the composite controller acts; at the first step where it is not, the
//   setpoint is the last trusted state and a high-gain PID completes the movement. Every step
//   is learned.
// strategy = random: random flailing, high-gain PID towards random postures around the
//   movement's range, checking the nMSE on the movement every arm.eval_every samples, up to
//   arm.flail_budget; then one trial of model-based tracking.
// strategy = none: always trust the model.
#include "session.hpp"

#include "nmse.hpp"

#include <alm/control/min_jerk.hpp>

#include <cmath>
#include <limits>

namespace alm::experiment {

namespace {

std::vector<control::TrajectoryPoint> movement(const Config& c, double dt) {
  std::vector<Eigen::VectorXd> waypoints;
  for (const auto& w : c.table("arm.waypoints")) waypoints.push_back(Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size())));
  return control::min_jerk(waypoints, c.numbers("arm.durations"), dt);
}

// nMSE (eq. 5.2) of the model against the truth on the movement's desired states.
double nmse_on(const Session& s, const std::vector<control::TrajectoryPoint>& traj) {
  std::vector<Eigen::VectorXd> truth, pred;
  for (const auto& p : traj) {
    truth.push_back(s.plant->inverse_dynamics(p.q, p.qd, p.qdd));
    pred.push_back(s.predict(p.q, p.qd, p.qdd).tau);
  }
  return nmse(truth, pred);
}

}  // namespace

void run_arm(Session& s) {
  const Config& c = s.config;
  const std::string strategy = c.text("strategy");
  const auto traj = movement(c, s.dt);
  const int n = s.plant->dof();
  const double kp = c.number("arm.kp"), kd = c.number("arm.kd");
  const double hkp = c.number("explore.completion_kp"), hkd = c.number("explore.completion_kd");
  const double threshold = c.number("arm.nmse_threshold");
  const Eigen::VectorXd none;

  // Thesis step 1: a random data cloud at the start.
  s.trial = 1;
  s.plant->reset();
  s.plant->set_state(traj.front().q, traj.front().qd);
  for (long k = 0; k < c.integer("initial_cloud"); ++k) {
    Eigen::VectorXd u(n);
    for (int i = 0; i < n; ++i) u[i] = s.rng.normal(0.0, c.number("initial_std"));
    s.act(u, Mode::initial, none, nullptr);
  }

  long flailed = 0;
  if (strategy == "random") {
    // Random flailing: postures drawn around the movement's range, reached with high-gain PID.
    Eigen::VectorXd lo = traj.front().q, hi = traj.front().q;
    for (const auto& p : traj) {
      lo = lo.cwiseMin(p.q);
      hi = hi.cwiseMax(p.q);
    }
    lo.array() -= 0.5;
    hi.array() += 0.5;
    TrialRecord rec;
    rec.trial = 1;
    rec.end = "budget";
    Eigen::VectorXd target = traj.front().q;
    const long budget = c.integer("arm.flail_budget"), every = c.integer("arm.eval_every"), hold = c.integer("arm.flail_steps");
    while (flailed < budget) {
      if (flailed % hold == 0)
        for (int i = 0; i < n; ++i) target[i] = s.rng.uniform(lo[i], hi[i]);
      const Eigen::VectorXd u = hkp * (target - s.plant->q()) - hkd * s.plant->qd();
      s.act(u, Mode::exploring, none, nullptr);
      ++flailed;
      if (flailed % every == 0) {
        rec.nmse_task = nmse_on(s, traj);
        s.task_curve.emplace_back(s.samples_total(), rec.nmse_task);
        if (rec.nmse_task < threshold) {
          rec.end = "explored";
          s.samples_to_threshold = s.samples_total();
          break;
        }
      }
    }
    rec.exploring = flailed;
    rec.initial = s.samples(Mode::initial);
    rec.steps = rec.exploring + rec.initial;
    s.trial_done(rec);
  }

  const int first = strategy == "random" ? 2 : 1;
  const int last = strategy == "random" ? 2 : static_cast<int>(c.integer("max_trials"));
  for (int trial = first; trial <= last; ++trial) {
    s.begin_trial(trial);
    const std::string mode_now = s.config.text("strategy");  // pid_completion or none may switch
    s.plant->set_state(traj.front().q, traj.front().qd);
    TrialRecord rec;
    rec.trial = trial;
    const long before[3] = {s.samples(Mode::initial), s.samples(Mode::controlled), s.samples(Mode::exploring)};
    const int setpoints_before = s.setpoints;
    bool completing = false;
    double sq = 0;
    for (std::size_t k = 0; k + 1 < traj.size(); ++k) {
      const auto& d = traj[k];
      const Eigen::VectorXd q = s.plant->q(), qd = s.plant->qd();
      const Eigen::VectorXd e = d.q - q, edot = d.qd - qd;
      const Prediction p = s.predict(q, qd, d.qdd);
      if (!completing && mode_now == "pid_completion" && !s.trusted(p)) {
        completing = true;  // the setpoint is the last trusted state; PID finishes from here
        s.setpoint = ++s.setpoints;
      }
      if (completing) {
        s.act(hkp * e + hkd * edot, Mode::exploring, d.qdd, &p);
      } else {
        s.act(p.tau + kp * e + kd * edot, Mode::controlled, d.qdd, &p);
      }
      const double err = (s.plant->q() - traj[k + 1].q).norm();
      sq += err * err;
    }
    s.setpoint = -1;
    rec.tracking_rmse = std::sqrt(sq / static_cast<double>(traj.size() - 1));
    rec.nmse_task = nmse_on(s, traj);
    s.task_curve.emplace_back(s.samples_total(), rec.nmse_task);
    rec.initial = s.samples(Mode::initial) - before[0];
    rec.controlled = s.samples(Mode::controlled) - before[1];
    rec.exploring = s.samples(Mode::exploring) - before[2];
    rec.steps = rec.initial + rec.controlled + rec.exploring;
    rec.setpoints = s.setpoints - setpoints_before;
    rec.reached = rec.nmse_task < threshold;
    rec.end = rec.reached ? "tracked" : "continue";
    if (rec.reached && s.samples_to_threshold < 0) s.samples_to_threshold = s.samples_total();
    s.trial_done(rec);
    if (rec.reached) break;
  }
}

}  // namespace alm::experiment
