// The particle task (thesis sections 4.1.3, 4.2.1, 5.1), a reach task: from the start, reach
// the goal state (x_g, xdot_g) with open-loop computed torque on the learned model, tracking a
// bang-bang trajectory re-planned at every step.
//
// A trial: (first trial only) initial_cloud random thrusts N(0, initial_std) at the start (thesis
// step 1); then, until the goal: plan the bang-bang to the goal, look up tau = g(x, xdot,
// xddot_desired) and its bound, and let the strategy (alm::explore: setpoint_cloud, random, none)
// trust it or explore. A trial ends at the goal or after max_steps; for the strategies that give
// up (the random baseline, pure exploitation) also when the particle stalls or overshoots (the
// active controller instead re-plans from wherever it is, as in the thesis). With a [family] of
// starts and goals, each trial goes from the start to the goal of the member its curriculum chose,
// and the run ends once the family's held-out members are learned (or after max_trials).
#include "session.hpp"

#include <alm/learn/nmse.hpp>

#include <alm/control/bang_bang.hpp>

#include <cmath>
#include <tuple>

namespace alm::experiment {

namespace {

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
std::vector<Eigen::Vector3d> task_states(const Spec& t, double dt) {
  const auto plan = plan_to_goal(t.plant.x0, t.plant.v0, t.goal.x, t.goal.v, t.goal.duration, t.goal.max_accel);
  std::vector<Eigen::Vector3d> out;
  for (double time = 0; time < plan.T; time += dt) out.emplace_back(plan.position(time), plan.velocity(time), plan.acceleration(time));
  return out;
}

}  // namespace

std::vector<control::TrajectoryPoint> particle_plan(const Config& c) {
  std::vector<control::TrajectoryPoint> out;
  const double dt = c.spec().dt;
  for (const auto& x : task_states(c.spec(), dt)) out.push_back({static_cast<double>(out.size()) * dt, one(x[0]), one(x[1]), one(x[2])});
  return out;
}

namespace {

// nMSE (eq. 5.2) of the model against the truth on the task's states.
double nmse_on(const Session& s, const std::vector<Eigen::Vector3d>& states) {
  learn::Nmse e;
  for (const auto& x : states) e.add(s.plant().inverse_dynamics(one(x[0]), one(x[1]), one(x[2])), s.predict(one(x[0]), one(x[1]), one(x[2])).tau);
  return e.value();
}

}  // namespace

void run_particle(Session& s) {
  const Spec& run = s.spec();  // read once per trial: between trials theta or the strategy may change
  const Eigen::VectorXd none;

  for (int trial = 1; trial <= run.max_trials; ++trial) {
    s.begin_trial(trial);
    // with a family, the start and goal of the member the curriculum chose; else the run's
    s.practise(trial);
    const Spec& member = s.practised_spec();
    const GoalSpec& t = member.goal;
    const double direction = t.x >= member.plant.x0 ? 1.0 : -1.0;
    const auto task = task_states(member, run.dt);
    explore::Explorer& explorer = s.explorer();
    s.reset_plant();
    if (s.has_family()) s.set_state(one(member.plant.x0), one(member.plant.v0));
    TrialRecord rec;
    rec.trial = trial;
    const Session::TrialStart start = s.trial_start();
    if (trial == 1) {
      for (long k = 0; k < run.initial_cloud; ++k) s.act(one(s.rng().normal(0.0, run.initial_std)), Mode::initial, none, nullptr, Gains::low);
    }
    double t_task = 0.0;  // time spent on the way to the goal (exploration does not count)
    const long trial_start = s.samples_total();
    long slow = 0;
    explore::Step step;  // reused: its vectors keep their storage from step to step
    rec.end = "step_limit";
    while (s.samples_total() - trial_start < run.max_steps) {
      const double x = s.q()[0], v = s.qd()[0];
      if (std::abs(x - t.x) < t.tol_x && std::abs(v - t.v) < t.tol_v) {
        rec.end = "goal";
        rec.reached = true;
        break;
      }
      if (explorer.gives_up() && (x - t.x) * direction > t.tol_x) {
        rec.end = "overshoot";
        break;
      }
      slow = std::abs(v) < t.stuck_speed ? slow + 1 : 0;
      if (explorer.gives_up() && slow >= t.stuck_steps) {
        rec.end = "stuck";
        break;
      }
      // The bang-bang to the goal over the time left, but never asking more than max_accel: a
      // trial that has fallen behind its schedule re-plans a longer movement instead.
      const auto plan = plan_to_goal(x, v, t.x, t.v, std::max(t.duration - t_task, t.min_horizon), t.max_accel);
      step.q = s.q();
      step.qd = s.qd();
      step.qdd_desired = one(plan.acceleration(0.0));
      step.p = s.predict(step.q, step.qd, step.qdd_desired);
      step.command = step.p.tau;  // open-loop computed torque
      if (explorer.step(s, step)) t_task += run.dt;
    }
    explorer.end_trial(s, rec.end);
    s.count_trial(start, rec);
    rec.nmse_task = nmse_on(s, task);
    // a family is learned on its held-out members, each trial reaching its own goal
    const bool done = s.has_family() ? s.task_learned() : rec.reached;
    std::tie(rec.nmse_family, rec.nmse_family_worst) = s.last_family_nmse();
    rec.family_point = s.practised_point();
    s.trial_done(rec);
    if (done) break;
  }
}

}  // namespace alm::experiment
