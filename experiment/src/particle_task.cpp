// The particle task (thesis sections 4.1.3, 4.2.1, 5.1): from the start, reach the goal state
// (x_g, xdot_g) with open-loop computed torque on the learned model, tracking a bang-bang
// trajectory re-planned at every step.
//
// A trial, for strategy = setpoint_cloud (thesis steps 1-6):
//   1. (first trial) initial_cloud random thrusts N(0, initial_std) at the start;
//   2. plan the bang-bang to the goal, look up tau = g(x, xdot, xddot_desired) and its bound;
//   3-4. bound below theta: apply tau and learn what happened;
//   5. otherwise the setpoint is the last trusted state: a cloud of random thrusts around its
//      torque, each from the setpoint (explore.return = reset puts the simulated particle back;
//      pid drives it back and learns on the way), fixed size or until the bound there is below
//      theta; then continue from the setpoint;
//   6. until the goal is reached.
// strategy = random: the thesis's baseline, one N(0, random.std) thrust after every
// random.every controlled ones, never checking the bound; when the particle is stuck or
// overshoots, random.retrain_points random thrusts around that state and a new trial.
// strategy = none: always trust the model (pure exploitation).
// A trial ends at the goal or after max_steps; for the random baseline and for pure
// exploitation also when the particle is stuck or overshoots (the active controller instead
// re-plans from wherever it is, as in the thesis).
#include "session.hpp"

#include "nmse.hpp"

#include <alm/control/bang_bang.hpp>

#include <cmath>
#include <optional>

namespace alm::experiment {

namespace {

struct Setpoint {
  Eigen::VectorXd q, qd, tau;
};

Eigen::VectorXd one(double v) { return Eigen::VectorXd::Constant(1, v); }

// The bang-bang to the goal over goal.duration, stretched in time until it asks no more than
// goal.max_accel (as the controller plans it).
control::BangBang plan_to_goal(double x, double v, double xg, double vg, double horizon, double max_accel) {
  auto plan = control::BangBang::plan(x, v, xg, vg, horizon);
  for (int k = 0; k < 60 && std::abs(plan.a) > max_accel; ++k) plan = control::BangBang::plan(x, v, xg, vg, horizon *= 1.25);
  return plan;
}

// The task's own states, the same for every strategy: the movement a perfect model would make,
// the plan from the start to the goal sampled at every control step. (x, xdot, xddot) each.
std::vector<Eigen::Vector3d> task_states(const Config& c, double dt) {
  const auto plan = plan_to_goal(c.number("plant.x0"), c.number("plant.v0"), c.number("goal.x"), c.number("goal.v"),
                                 c.number("goal.duration"), c.number("goal.max_accel"));
  std::vector<Eigen::Vector3d> out;
  for (double t = 0; t < plan.T; t += dt) out.emplace_back(plan.position(t), plan.velocity(t), plan.acceleration(t));
  return out;
}

// nMSE (eq. 5.2) of the model against the truth on the task's states.
double nmse_on(const Session& s, const std::vector<Eigen::Vector3d>& states) {
  std::vector<Eigen::VectorXd> truth, pred;
  for (const auto& x : states) {
    truth.push_back(s.plant->inverse_dynamics(one(x[0]), one(x[1]), one(x[2])));
    pred.push_back(s.predict(one(x[0]), one(x[1]), one(x[2])).tau);
  }
  return nmse(truth, pred);
}

// A random data cloud around a setpoint (thesis step 5). Returns the number of actions.
long explore_around(Session& s, const Setpoint& sp, const Eigen::VectorXd& qdd_query) {
  const Config& c = s.config;
  const bool reset = c.text("explore.return") == "reset";
  const bool variable = c.flag("explore.until_confident");
  const long n = variable ? c.integer("explore.cloud_max") : c.integer("explore.cloud_size");
  const double spread = c.number("explore.cloud_std");
  const double kp = c.number("explore.return_kp"), kd = c.number("explore.return_kd");
  const Eigen::VectorXd none;
  s.setpoint = ++s.setpoints;
  long actions = 0;
  for (long j = 0; j < n; ++j) {
    if (reset) s.plant->set_state(sp.q, sp.qd);
    Eigen::VectorXd u = sp.tau;
    for (int i = 0; i < u.size(); ++i) u[i] += s.rng.normal(0.0, spread);
    s.act(u, Mode::exploring, none, nullptr);
    ++actions;
    if (!reset) {
      for (long r = 0; r < c.integer("explore.return_steps"); ++r) {
        const Eigen::VectorXd back = sp.tau + kp * (sp.q - s.plant->q()) + kd * (sp.qd - s.plant->qd());
        s.act(back, Mode::exploring, none, nullptr);
      }
    }
    if (variable && s.trusted(s.predict(sp.q, sp.qd, qdd_query))) break;
  }
  if (reset) s.plant->set_state(sp.q, sp.qd);
  s.setpoint = -1;
  return actions;
}

}  // namespace

void run_particle(Session& s) {
  const Config& c = s.config;
  const double xg = c.number("goal.x"), vg = c.number("goal.v");
  const double tol_x = c.number("goal.tol_x"), tol_v = c.number("goal.tol_v");
  const double duration = c.number("goal.duration"), min_horizon = c.number("goal.min_horizon");
  const double max_accel = c.number("goal.max_accel");
  const double direction = xg >= c.number("plant.x0") ? 1.0 : -1.0;
  const long max_steps = c.integer("max_steps");
  const long stuck_steps = c.integer("random.stuck_steps");
  const double stuck_speed = c.number("random.stuck_speed");
  const Eigen::VectorXd none;
  const auto task = task_states(c, s.dt);

  for (int trial = 1; trial <= c.integer("max_trials"); ++trial) {
    s.begin_trial(trial);
    const std::string strategy = c.text("strategy");
    if (strategy == "pid_completion") {
      throw ConfigError(c.origin("strategy") + ": key 'strategy': pid_completion is the arm's; the particle explores with setpoint_cloud");
    }
    s.plant->reset();
    TrialRecord rec;
    rec.trial = trial;
    const long before[3] = {s.samples(Mode::initial), s.samples(Mode::controlled), s.samples(Mode::exploring)};
    const int setpoints_before = s.setpoints;
    if (trial == 1) {
      for (long k = 0; k < c.integer("initial_cloud"); ++k) {
        s.act(one(s.rng.normal(0.0, c.number("initial_std"))), Mode::initial, none, nullptr);
      }
    }
    double t_task = 0.0;  // time spent on the way to the goal (exploration does not count)
    const long trial_start = s.samples_total();
    long slow = 0, since_random = 0, repeats = 0;
    std::optional<Setpoint> trusted_state;
    rec.end = "step_limit";
    while (s.samples_total() - trial_start < max_steps) {
      const double x = s.plant->q()[0], v = s.plant->qd()[0];
      if (std::abs(x - xg) < tol_x && std::abs(v - vg) < tol_v) {
        rec.end = "goal";
        rec.reached = true;
        break;
      }
      const bool gives_up = strategy == "random" || strategy == "none";
      if (gives_up && (x - xg) * direction > tol_x) {
        rec.end = "overshoot";
        break;
      }
      slow = std::abs(v) < stuck_speed ? slow + 1 : 0;
      if (gives_up && slow >= stuck_steps) {
        rec.end = "stuck";
        break;
      }
      // The bang-bang to the goal over the time left, but never asking more than max_accel: a
      // trial that has fallen behind its schedule re-plans a longer movement instead.
      const auto plan = plan_to_goal(x, v, xg, vg, std::max(duration - t_task, min_horizon), max_accel);
      const Eigen::VectorXd qdd_d = one(plan.acceleration(0.0));
      const Eigen::VectorXd q = s.plant->q(), qd = s.plant->qd();
      const Prediction p = s.predict(q, qd, qdd_d);
      if (strategy == "random") {
        if (since_random == c.integer("random.every")) {
          s.act(one(s.rng.normal(0.0, c.number("random.std"))), Mode::exploring, none, nullptr);
          since_random = 0;
        } else {
          s.act(p.tau, Mode::controlled, qdd_d, &p);
          ++since_random;
          t_task += s.dt;
        }
        continue;
      }
      // After kExploreRepeats clouds in a row without the bound dropping below theta the
      // controller takes one step on the model as it is, then explores again if need be.
      constexpr long kExploreRepeats = 3;
      if (strategy == "none" || s.trusted(p) || repeats >= kExploreRepeats) {
        s.act(p.tau, Mode::controlled, qdd_d, &p);
        t_task += s.dt;
        // the state acted from becomes the setpoint (after a forced step too, or exploration
        // would return to the same old state for ever)
        trusted_state = Setpoint{q, qd, p.tau};
        repeats = 0;
        continue;
      }
      const Setpoint sp = trusted_state ? *trusted_state : Setpoint{q, qd, p.tau};
      explore_around(s, sp, qdd_d);
      ++repeats;
    }
    if (strategy == "random" && (rec.end == "stuck" || rec.end == "overshoot")) {
      // the thesis's baseline: retrain with random points where it went wrong, then a new trial
      const Setpoint here{s.plant->q(), s.plant->qd(), Eigen::VectorXd::Zero(1)};
      s.setpoint = ++s.setpoints;
      for (long k = 0; k < c.integer("random.retrain_points"); ++k) {
        s.plant->set_state(here.q, here.qd);
        s.act(one(s.rng.normal(0.0, c.number("random.std"))), Mode::exploring, none, nullptr);
      }
      s.setpoint = -1;
    }
    rec.initial = s.samples(Mode::initial) - before[0];
    rec.controlled = s.samples(Mode::controlled) - before[1];
    rec.exploring = s.samples(Mode::exploring) - before[2];
    rec.steps = rec.initial + rec.controlled + rec.exploring;
    rec.setpoints = s.setpoints - setpoints_before;
    rec.nmse_task = nmse_on(s, task);
    s.trial_done(rec);
    if (rec.reached) break;
  }
}

}  // namespace alm::experiment
