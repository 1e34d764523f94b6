#include "params.hpp"

#include <alm/learn/lwpr_learner.hpp>
#include <alm/learn/ssgp_learner.hpp>

#include <stdexcept>

namespace alm::experiment {

RunParams run_params(const Config& c) {
  RunParams p;
  p.max_trials = static_cast<int>(c.integer("max_trials"));
  p.max_steps = c.integer("max_steps");
  p.dt = c.number("dt");
  p.initial_cloud = c.integer("initial_cloud");
  p.initial_std = c.number("initial_std");
  p.trust = trust_rule(c);
  return p;
}

explore::TrustRule trust_rule(const Config& c) { return {c.number("theta"), c.text("confidence") == "interval"}; }

ParticleTaskParams particle_task_params(const Config& c) {
  ParticleTaskParams p;
  p.x0 = c.number("plant.x0");
  p.v0 = c.number("plant.v0");
  p.goal_x = c.number("goal.x");
  p.goal_v = c.number("goal.v");
  p.tol_x = c.number("goal.tol_x");
  p.tol_v = c.number("goal.tol_v");
  p.duration = c.number("goal.duration");
  p.min_horizon = c.number("goal.min_horizon");
  p.max_accel = c.number("goal.max_accel");
  p.stuck_steps = c.integer("random.stuck_steps");
  p.stuck_speed = c.number("random.stuck_speed");
  return p;
}

ArmTaskParams arm_task_params(const Config& c) {
  ArmTaskParams p;
  for (const auto& w : c.table("arm.waypoints"))
    p.waypoints.push_back(Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size())));
  p.durations = c.numbers("arm.durations");
  p.kp = c.numbers("arm.kp");
  p.kd = c.numbers("arm.kd");
  p.nmse_threshold = c.number("arm.nmse_threshold");
  p.eval_every = c.integer("arm.eval_every");
  return p;
}

explore::Params explore_params(const Config& c) {
  explore::Params p;
  p.cloud.size = c.integer("explore.cloud_size");
  p.cloud.until_confident = c.flag("explore.until_confident");
  p.cloud.max = c.integer("explore.cloud_max");
  p.cloud.spread = c.number("explore.cloud_std");
  p.cloud.reset = c.text("explore.return") == "reset";
  p.cloud.return_steps = c.integer("explore.return_steps");
  p.cloud.return_kp = c.number("explore.return_kp");
  p.cloud.return_kd = c.number("explore.return_kd");
  p.completion.kp = c.numbers("explore.completion_kp");
  p.completion.kd = c.numbers("explore.completion_kd");
  p.completion.feedforward = c.flag("explore.completion_feedforward");
  p.completion.resume = c.flag("explore.completion_resume");
  p.random.every = c.integer("random.every");
  p.random.spread = c.number("random.std");
  p.random.retrain_points = c.integer("random.retrain_points");
  p.random.flail_steps = c.integer("arm.flail_steps");
  p.random.flail_budget = c.integer("arm.flail_budget");
  p.random.eval_every = c.integer("arm.eval_every");
  p.random.gains = p.completion;
  p.shift.random_actions = c.integer("shift.random_actions");
  p.shift.spread = c.number("shift.spread");
  p.shift.lq_actions = c.integer("shift.lq_actions");
  p.shift.perturb = c.number("shift.perturb");
  p.shift.lq_spread = c.number("shift.lq_spread");
  p.shift.shift_rate = c.number("shift.rate");
  p.shift.max_shifts = c.integer("shift.max_shifts");
  p.shift.max_rounds = c.integer("shift.max_rounds");
  p.shift.tolerance = c.number("shift.tolerance");
  p.shift.width_q = c.number("shift.width_q");
  p.shift.width_qd = c.number("shift.width_qd");
  p.shift.width_tau = c.number("shift.width_tau");
  p.shift.ridge = c.number("shift.ridge");
  p.shift.prior_sd = c.number("shift.prior_sd");
  return p;
}

explore::TaskKind task_kind(const Config& c) { return c.text("task") == "arm" ? explore::TaskKind::track : explore::TaskKind::reach; }

std::unique_ptr<explore::Explorer> make_explorer(const Config& c) {
  std::unique_ptr<explore::Explorer> e;
  try {
    e = explore::make_explorer(c.text("strategy"), explore_params(c));
  } catch (const std::invalid_argument& err) {  // the schema checks every key first: a defect if reached
    throw ConfigError(c.origin("strategy") + ": key 'strategy': " + err.what());
  }
  const auto kind = task_kind(c);
  if (!e->supports(kind)) {
    std::string usable;
    for (const auto& n : explore::strategy_names())
      if (explore::make_explorer(n, explore_params(c))->supports(kind)) usable += (usable.empty() ? "" : ", ") + n;
    throw ConfigError(c.origin("strategy") + ": key 'strategy': " + e->name() + " cannot explore the " + c.text("task") + " task (a " +
                      explore::task_kind_name(kind) + " task); it takes " + usable);
  }
  return e;
}

lwpr::Params learner_params(const Config& c, int dof) {
  lwpr::Params p(3 * dof, dof);
  p.conf_rate = kExperimentConfRate;
  for (const auto& [k, v] : c.lwpr()) p.set(k, v);
  return p;
}

std::unique_ptr<learn::Learner> make_learner(const Config& c, int dof) {
  const std::string& kind = c.text("learner");
  if (kind == "lwpr") return std::make_unique<learn::LwprLearner>(learner_params(c, dof));
  if (kind == "ssgp") {
    ssgp::Params p;
    p.n_in = 3 * dof;
    p.n_out = dof;
    for (const auto& [k, v] : c.ssgp()) p.set(k, v);
    return std::make_unique<learn::SsgpLearner>(p);
  }
  throw ConfigError(c.origin("learner") + ": key 'learner': no learner '" + kind + "'");
}

}  // namespace alm::experiment
