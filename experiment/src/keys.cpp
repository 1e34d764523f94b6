// Every configuration key: its type, help, check and where it lives in Spec. One table on
// purpose (a key is found, listed and documented from one place: `alm config-keys`), so it stays
// one file however many keys there are.
#include "keys.hpp"

#include <alm/explore/explorer.hpp>
#include <alm/learn/learner.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace alm::experiment {

namespace {

auto positive = [](const Value& v) -> std::string {
  const double x = std::holds_alternative<double>(v) ? std::get<double>(v) : static_cast<double>(std::get<std::int64_t>(v));
  return x > 0 ? "" : "must be > 0";
};
auto non_negative = [](const Value& v) -> std::string {
  const double x = std::holds_alternative<double>(v) ? std::get<double>(v) : static_cast<double>(std::get<std::int64_t>(v));
  return x >= 0 ? "" : "must be >= 0";
};
auto positive_finite = [](const Value& v) -> std::string {
  const double x = std::holds_alternative<double>(v) ? std::get<double>(v) : static_cast<double>(std::get<std::int64_t>(v));
  return x > 0 && std::isfinite(x) ? "" : "must be > 0 and finite";
};
auto non_negative_finite = [](const Value& v) -> std::string {
  const double x = std::get<double>(v);
  return x >= 0 && std::isfinite(x) ? "" : "must be >= 0 and finite";
};
auto fraction = [](const Value& v) -> std::string {
  const double x = std::get<double>(v);
  return x > 0 && x <= 1 ? "" : "must be in (0, 1]";
};
auto finite = [](const Value& v) -> std::string { return std::isfinite(std::get<double>(v)) ? "" : "must be finite"; };
auto gains = [](const Value& v) -> std::string {
  const auto& g = std::get<NumberList>(v);
  if (g.empty()) return "needs one gain for every joint or one per joint";
  for (double x : g)
    if (!(x >= 0) || !std::isfinite(x)) return "must be >= 0 and finite (every entry)";
  return "";
};
auto one_of(std::vector<std::string> options) {
  return [options](const Value& v) -> std::string {
    const auto& s = std::get<std::string>(v);
    if (std::find(options.begin(), options.end(), s) != options.end()) return "";
    std::string all;
    for (const auto& o : options) all += (all.empty() ? "" : ", ") + o;
    return "must be one of " + all + " (got '" + s + "')";
  };
}

// A built-in strategy or curriculum, or one written in Python ("python:NAME": the run's caller
// supplies it).
auto or_python(std::vector<std::string> builtin, std::string what) {
  return [builtin = one_of(std::move(builtin)), what](const Value& v) -> std::string {
    const auto& s = std::get<std::string>(v);
    if (explore::is_python_strategy(s)) return "";
    if (s.rfind(explore::kPythonStrategyPrefix, 0) == 0) return "must name a Python " + what + " as python:NAME, NAME a Python identifier (got '" + s + "')";
    return builtin(v);
  };
}

auto in_range(std::int64_t lo, std::int64_t hi) {
  return [lo, hi](const Value& v) -> std::string {
    const auto x = std::get<std::int64_t>(v);
    return x >= lo && x <= hi ? "" : "must be from " + std::to_string(lo) + " to " + std::to_string(hi);
  };
}
// Empty, or n half-widths, each >= 0 and finite.
auto ranges(std::size_t n) {
  return [n](const Value& v) -> std::string {
    const auto& r = std::get<NumberList>(v);
    if (r.empty()) return "";
    if (r.size() != n) return "needs " + std::to_string(n) + " half-widths (or none), got " + std::to_string(r.size());
    for (double x : r)
      if (!(x >= 0) || !std::isfinite(x)) return "must be >= 0 and finite (every entry)";
    return "";
  };
}
// Empty, or a box: three lower bounds, then three upper bounds above them.
auto box = [](const Value& v) -> std::string {
  const auto& b = std::get<NumberList>(v);
  if (b.empty()) return "";
  if (b.size() != 6) return "needs (x, y, z) low then (x, y, z) high: 6 numbers, got " + std::to_string(b.size());
  for (double x : b)
    if (!std::isfinite(x)) return "must be finite (every entry)";
  for (int i = 0; i < 3; ++i)
    if (!(b[static_cast<std::size_t>(i)] < b[static_cast<std::size_t>(i + 3)]))
      return "is an empty box: along " + std::string(1, "xyz"[i]) + " the low bound is not below the high one";
  return "";
};

// A key whose value is the member `access` returns, of the type the member has (long: integer,
// double: number, bool, std::string: text, NumberList: numbers, NumberTable: table).
template <class Access>
Key key(std::string name, Access access, std::string help, std::function<std::string(const Value&)> check = {}) {
  using M = std::remove_reference_t<decltype(access(std::declval<Spec&>()))>;
  Type type;
  if constexpr (std::is_same_v<M, long>)
    type = Type::integer;
  else if constexpr (std::is_same_v<M, double>)
    type = Type::number;
  else if constexpr (std::is_same_v<M, bool>)
    type = Type::boolean;
  else if constexpr (std::is_same_v<M, std::string>)
    type = Type::text;
  else if constexpr (std::is_same_v<M, NumberList>)
    type = Type::numbers;
  else {
    static_assert(std::is_same_v<M, NumberTable>, "a key's member is long, double, bool, std::string, NumberList or NumberTable");
    type = Type::table;
  }
  auto get = [access](const Spec& s) -> Value {
    const M& m = access(const_cast<Spec&>(s));
    if constexpr (std::is_same_v<M, long>)
      return Value(static_cast<std::int64_t>(m));
    else
      return Value(m);
  };
  auto set = [access](Spec& s, const Value& v) {
    if constexpr (std::is_same_v<M, long>)
      access(s) = static_cast<long>(std::get<std::int64_t>(v));
    else
      access(s) = std::get<M>(v);
  };
  return Key{std::move(name), type, std::move(help), std::move(check), get, set};
}

// Gains: one for every joint (a number) or one per joint (an array).
template <class Access>
Key gains_key(std::string name, Access access, std::string help, std::function<std::string(const Value&)> check) {
  Key k = key(std::move(name), access, std::move(help), std::move(check));
  k.type = Type::gains;
  return k;
}

// A choice of two words kept as a flag: `when_true` sets it.
template <class Access>
Key choice(std::string name, Access access, std::vector<std::string> options, std::string when_true, std::string help) {
  const std::string when_false = options[0] == when_true ? options[1] : options[0];
  auto get = [access, when_true, when_false](const Spec& s) -> Value { return Value(access(const_cast<Spec&>(s)) ? when_true : when_false); };
  auto set = [access, when_true](Spec& s, const Value& v) { access(s) = std::get<std::string>(v) == when_true; };
  return Key{std::move(name), Type::text, std::move(help), one_of(std::move(options)), get, set};
}

}  // namespace

std::string type_name(Type t) {
  switch (t) {
    case Type::integer:
      return "integer";
    case Type::number:
      return "number";
    case Type::boolean:
      return "boolean";
    case Type::text:
      return "string";
    case Type::numbers:
      return "array of numbers";
    case Type::table:
      return "array of arrays of numbers";
    case Type::gains:
      return "number or array of numbers";
  }
  return "?";
}

std::string a_type_name(Type t) {
  const std::string n = type_name(t);
  return (n[0] == 'a' || n[0] == 'i' ? "an " : "a ") + n;
}

const std::vector<Key>& keys() {
  static const std::vector<Key> k = {
      key("seed", [](Spec& s) -> auto& { return s.seed; },
          "seed of the run's random generator", non_negative),
      key("task", [](Spec& s) -> auto& { return s.task; },
          "particle (reach a goal) or arm (track a movement)", one_of({"particle", "arm"})),
      key("strategy", [](Spec& s) -> auto& { return s.strategy; },
          "exploration (alm::explore): setpoint_cloud or shifting_setpoint (particle), pid_completion or pid_always (arm), random (baseline) or none "
       "(pure exploitation); python:NAME, a strategy written in Python (alm.run(..., strategy=...))", or_python(explore::strategy_names(), "strategy")),
      key("learner", [](Spec& s) -> auto& { return s.learner; },
          "the learner (alm::learn); its parameters are in the section of its name", one_of(learn::learner_kinds())),
      key("theta", [](Spec& s) -> auto& { return s.trust.theta; },
          "confidence threshold: the model is trusted while its bound is below it (N or N m)", positive),
      choice("confidence", [](Spec& s) -> bool& { return s.trust.interval; }, {"sigma", "interval"}, "interval",
             "what is compared with theta: sigma (the model's one-sigma bound) or interval (its width, 2 sigma)"),
      key("max_trials", [](Spec& s) -> auto& { return s.max_trials; },
          "trials before the run gives up", positive),
      key("max_steps", [](Spec& s) -> auto& { return s.max_steps; },
          "samples per trial (all modes) before it is abandoned", positive),
      key("dt", [](Spec& s) -> auto& { return s.dt; },
          "control step, s: the torque is held over it; a whole multiple of an MJCF model's timestep (left out: the model's timestep on mujoco, 0.001 "
       "on ode and analytic, 0.01 on the particle)", positive),
      key("initial_cloud", [](Spec& s) -> auto& { return s.initial_cloud; },
          "random actions that initialise the model at the start (thesis: 100)", non_negative),
      key("initial_std", [](Spec& s) -> auto& { return s.initial_std; },
          "their standard deviation, N or N m (thesis: N(0, 1))", positive_finite),
      key("plant.engine", [](Spec& s) -> auto& { return s.plant.engine; },
          "particle, mujoco, ode or analytic", one_of({"particle", "mujoco", "ode", "analytic"})),
      key("plant.mass", [](Spec& s) -> auto& { return s.plant.mass; },
          "particle mass m, kg", positive_finite),
      key("plant.drag", [](Spec& s) -> auto& { return s.plant.drag; },
          "particle drag coefficient c, N s/m", non_negative),
      key("plant.surface", [](Spec& s) -> auto& { return s.plant.surface; },
          "surface f(x) (muParser formula in x; eq. 4.7)"),
      key("plant.slope", [](Spec& s) -> auto& { return s.plant.slope; },
          "its derivative f'(x); empty: numeric"),
      key("plant.x0", [](Spec& s) -> auto& { return s.plant.x0; },
          "particle start position, m", finite),
      key("plant.v0", [](Spec& s) -> auto& { return s.plant.v0; },
          "particle start velocity, m/s", finite),
      key("plant.max_force", [](Spec& s) -> auto& { return s.plant.max_force; },
          "|tau| limit per degree of freedom, N or N m (inf: none)", positive),
      key("plant.model", [](Spec& s) -> auto& { return s.plant.model; },
          "MJCF file (mujoco), relative to the config file"),
      key("plant.integrator", [](Spec& s) -> auto& { return s.plant.integrator; },
          "mujoco: model, euler or rk4; analytic: rk4, euler or semi_implicit_euler", one_of({"model", "euler", "rk4", "semi_implicit_euler"})),
      key("plant.gravity", [](Spec& s) -> auto& { return s.plant.gravity; },
          "gravity for the arms, m/s^2", finite),
      key("plant.q0", [](Spec& s) -> auto& { return s.plant.q0; },
          "arm start angles, rad (empty: the model's / hanging down)"),
      key("goal.x", [](Spec& s) -> auto& { return s.goal.x; },
          "particle goal position, m", finite),
      key("goal.v", [](Spec& s) -> auto& { return s.goal.v; },
          "particle goal velocity, m/s", finite),
      key("goal.tol_x", [](Spec& s) -> auto& { return s.goal.tol_x; },
          "reached within this distance, m", positive),
      key("goal.tol_v", [](Spec& s) -> auto& { return s.goal.tol_v; },
          "and this speed difference, m/s", positive),
      key("goal.duration", [](Spec& s) -> auto& { return s.goal.duration; },
          "bang-bang time to the goal from the start of a trial, s", positive_finite),
      key("goal.min_horizon", [](Spec& s) -> auto& { return s.goal.min_horizon; },
          "the re-planned bang-bang never looks less far ahead than this, s", positive_finite),
      key("goal.max_accel", [](Spec& s) -> auto& { return s.goal.max_accel; },
          "a re-planned bang-bang asking more than this acceleration is stretched in time, m/s^2", positive),
      key("explore.cloud_size", [](Spec& s) -> auto& { return s.explore.cloud.size; },
          "random actions per setpoint (thesis: 100)", positive),
      key("explore.until_confident", [](Spec& s) -> auto& { return s.explore.cloud.until_confident; },
          "variable cloud: stop once the bound at the setpoint is below theta"),
      key("explore.cloud_max", [](Spec& s) -> auto& { return s.explore.cloud.max; },
          "most actions of a variable cloud", positive),
      key("explore.cloud_std", [](Spec& s) -> auto& { return s.explore.cloud.spread; },
          "spread of the random actions around the setpoint's torque, N or N m", positive_finite),
      choice("explore.return", [](Spec& s) -> bool& { return s.explore.cloud.reset; }, {"reset", "pid"}, "reset",
             "after each action: reset (put the simulated plant back on the setpoint) or pid (drive it back)"),
      key("explore.return_steps", [](Spec& s) -> auto& { return s.explore.cloud.return_steps; },
          "pid return: steps per return", positive),
      key("explore.return_kp", [](Spec& s) -> auto& { return s.explore.cloud.return_kp; },
          "pid return gain, N/m or N m/rad", non_negative),
      key("explore.return_kd", [](Spec& s) -> auto& { return s.explore.cloud.return_kd; },
          "pid return damping, N s/m or N m s/rad", non_negative),
      gains_key("explore.completion_kp", [](Spec& s) -> auto& { return s.explore.completion.kp; },
          "pid_completion and flailing: high gain, N m/rad, one or one per joint (left out: from the model's inertia, omega 20 rad/s)", gains),
      gains_key("explore.completion_kd", [](Spec& s) -> auto& { return s.explore.completion.kd; },
          "pid_completion and flailing: high damping, N m s/rad, one or one per joint (left out: from the model's inertia, zeta 1)", gains),
      key("explore.completion_feedforward", [](Spec& s) -> auto& { return s.explore.completion.feedforward; },
          "pid_completion (ALM's variant): the high-gain PD adds to the model's torque instead of replacing it"),
      key("explore.completion_resume", [](Spec& s) -> auto& { return s.explore.completion.resume; },
          "pid_completion (ALM's variant): the composite controller takes over again wherever the bound passes theta"),
      key("shift.random_actions", [](Spec& s) -> auto& { return s.explore.shift.random_actions; },
          "shifting_setpoint step 1: one-step random actions where a stage starts unsupported", positive),
      key("shift.spread", [](Spec& s) -> auto& { return s.explore.shift.spread; },
          "shifting_setpoint step 1: std of those actions around the last stage's torque, N or N m", positive_finite),
      key("shift.lq_actions", [](Spec& s) -> auto& { return s.explore.shift.lq_actions; },
          "shifting_setpoint steps 4, 6: one-step actions with the LQ controller per cloud", positive),
      key("shift.perturb", [](Spec& s) -> auto& { return s.explore.shift.perturb; },
          "shifting_setpoint steps 4, 6: std of their start states around the setpoint, m (rad) and m/s (rad/s)", non_negative_finite),
      key("shift.lq_spread", [](Spec& s) -> auto& { return s.explore.shift.lq_spread; },
          "shifting_setpoint steps 4, 6: std added to the LQ controller's torque, N or N m", non_negative_finite),
      key("shift.rate", [](Spec& s) -> auto& { return s.explore.shift.shift_rate; },
          "shifting_setpoint step 5: fraction of the Gauss-Newton step towards the goal per shift, (0, 1]", fraction),
      key("shift.max_shifts", [](Spec& s) -> auto& { return s.explore.shift.max_shifts; },
          "shifting_setpoint step 5: most shifts per round", positive),
      key("shift.max_rounds", [](Spec& s) -> auto& { return s.explore.shift.max_rounds; },
          "shifting_setpoint steps 5-6: most rounds before a stage acts on the model as it is", positive),
      key("shift.tolerance", [](Spec& s) -> auto& { return s.explore.shift.tolerance; },
          "shifting_setpoint step 5: goal reached when a shift would move the torque less, N or N m", positive_finite),
      key("shift.width_q", [](Spec& s) -> auto& { return s.explore.shift.width_q; },
          "shifting_setpoint forward model: kernel width in position, m or rad", positive_finite),
      key("shift.width_qd", [](Spec& s) -> auto& { return s.explore.shift.width_qd; },
          "shifting_setpoint forward model: kernel width in velocity, m/s or rad/s", positive_finite),
      key("shift.width_tau", [](Spec& s) -> auto& { return s.explore.shift.width_tau; },
          "shifting_setpoint forward model: kernel width in torque, N or N m", positive_finite),
      key("shift.ridge", [](Spec& s) -> auto& { return s.explore.shift.ridge; },
          "shifting_setpoint forward model: ridge on the local slopes, per kernel width", non_negative_finite),
      key("shift.prior_sd", [](Spec& s) -> auto& { return s.explore.shift.prior_sd; },
          "shifting_setpoint confidence: one pseudo-sample of this error, N or N m", non_negative_finite),
      key("random.every", [](Spec& s) -> auto& { return s.explore.random.every; },
          "baseline: one random action after every this many controlled ones (thesis: 3)", positive),
      key("random.std", [](Spec& s) -> auto& { return s.explore.random.spread; },
          "baseline: spread of the random actions (thesis: N(0, 1))", positive_finite),
      key("random.stuck_steps", [](Spec& s) -> auto& { return s.goal.stuck_steps; },
          "stuck: this many steps slower than stuck_speed away from the goal", positive),
      key("random.stuck_speed", [](Spec& s) -> auto& { return s.goal.stuck_speed; },
          "stuck speed, m/s", positive_finite),
      key("random.retrain_points", [](Spec& s) -> auto& { return s.explore.random.retrain_points; },
          "random actions where the particle got stuck or overshot (thesis: 100)", non_negative),
      key("arm.movement", [](Spec& s) -> auto& { return s.arm.movement; },
          "waypoints (minimum jerk in joint space), figure8 or reach (the tip's Cartesian path, by inverse kinematics from plant.q0)", one_of({"waypoints", "figure8", "reach"})),
      key("arm.waypoints", [](Spec& s) -> auto& { return s.arm.waypoints; },
          "joint-space waypoints, rad"),
      key("arm.durations", [](Spec& s) -> auto& { return s.arm.durations; },
          "minimum-jerk segment durations, s"),
      key("arm.site", [](Spec& s) -> auto& { return s.arm.site; },
          "figure8, reach: the MJCF site that follows the path (empty: the model's last site)"),
      key("arm.center", [](Spec& s) -> auto& { return s.arm.center; },
          "figure8: its centre; reach: home, m, world frame (empty: the tip at plant.q0)"),
      key("arm.size", [](Spec& s) -> auto& { return s.arm.size; },
          "figure8: half-width and half-height, m"),
      key("arm.plane", [](Spec& s) -> auto& { return s.arm.plane; },
          "figure8: the plane it lies in (width along the first axis)", one_of({"yz", "xz", "xy"})),
      key("arm.loops", [](Spec& s) -> auto& { return s.arm.loops; },
          "figure8: loops in one movement", positive),
      key("arm.period", [](Spec& s) -> auto& { return s.arm.period; },
          "figure8: seconds per loop (minimum-jerk timing over all loops)", positive_finite),
      key("arm.targets", [](Spec& s) -> auto& { return s.arm.targets; },
          "reach: targets (x, y, z), m, world frame, each reached from home and back"),
      key("arm.reach_duration", [](Spec& s) -> auto& { return s.arm.reach_duration; },
          "reach: seconds per straight leg, rest to rest", positive_finite),
      gains_key("arm.kp", [](Spec& s) -> auto& { return s.arm.kp; },
          "low-gain feedback on the learned model, N m/rad, one or one per joint (left out: from the model's inertia, omega 5 rad/s)", gains),
      gains_key("arm.kd", [](Spec& s) -> auto& { return s.arm.kd; },
          "low-gain damping, N m s/rad, one or one per joint (left out: from the model's inertia, zeta 0.5)", gains),
      key("arm.nmse_threshold", [](Spec& s) -> auto& { return s.arm.nmse_threshold; },
          "stop once the model's nMSE on the movement is below this", positive),
      key("arm.flail_steps", [](Spec& s) -> auto& { return s.explore.random.flail_steps; },
          "random flailing: steps per random target", positive),
      key("arm.flail_budget", [](Spec& s) -> auto& { return s.explore.random.flail_budget; },
          "random flailing: most samples", positive),
      key("arm.eval_every", [](Spec& s) -> auto& { return s.arm.eval_every; },
          "samples between two checks of the nMSE on the movement (flailing, and within every trial)", positive),
      key("heldout.center", [](Spec& s) -> auto& { return s.heldout.center; },
          "held-out movement of the same family: arm.center replaced (empty: not replaced)"),
      key("heldout.size", [](Spec& s) -> auto& { return s.heldout.size; },
          "held-out movement: arm.size replaced"),
      key("heldout.period", [](Spec& s) -> auto& { return s.heldout.period; },
          "held-out movement: arm.period replaced (0: not)", non_negative_finite),
      key("heldout.targets", [](Spec& s) -> auto& { return s.heldout.targets; },
          "held-out movement: arm.targets replaced"),
      key("heldout.waypoints", [](Spec& s) -> auto& { return s.heldout.waypoints; },
          "held-out movement: arm.waypoints replaced (arm.durations kept)"),
      key("curriculum", [](Spec& s) -> auto& { return s.curriculum; },
          "what each trial practises: fixed (the movement), random (a fresh member of [family]), cover (a low-discrepancy sequence over "
          "it); of family.candidates fresh members: max_uncertainty (the one the model knows least), info_gain (the one whose samples would "
          "most reduce the predictive variance over the family), info_gain_weighted (the same with each state's reduction weighted by its "
          "variance: the least-known count most), info_gain_rate (info_gain per sample of the candidate's movement) or learning_progress (one "
          "where the robot's error changed fastest lately); python:NAME, one written in Python (alm.run(..., curriculum=...))",
          or_python({"fixed", "random", "cover", "max_uncertainty", "info_gain", "info_gain_weighted", "info_gain_rate", "learning_progress"}, "curriculum")),
      key("family.seed", [](Spec& s) -> auto& { return s.family.seed; },
          "the family's seed: its held-out movements depend on it alone (the run's seed varies what is practised)", non_negative),
      key("family.heldout", [](Spec& s) -> auto& { return s.family.heldout; },
          "K held-out movements of the family, never practised, scored after every trial (family.* ranges set)", in_range(1, 1000)),
      key("family.waypoint_range", [](Spec& s) -> auto& { return s.family.waypoint_range; },
          "waypoints family: each angle of each waypoint within +- this, rad (0: the movement alone)", non_negative_finite),
      key("family.center_range", [](Spec& s) -> auto& { return s.family.center_range; },
          "figure8 family: the centre within +- (x, y, z), m (empty: fixed)", ranges(3)),
      key("family.size_range", [](Spec& s) -> auto& { return s.family.size_range; },
          "figure8 family: half-width and half-height within +- these, m (empty: fixed)", ranges(2)),
      key("family.period_range", [](Spec& s) -> auto& { return s.family.period_range; },
          "figure8 family: the period within +- this, s", non_negative_finite),
      key("family.target_box", [](Spec& s) -> auto& { return s.family.target_box; },
          "reach family: targets drawn in this box, (x, y, z) low then high, m (empty: arm.targets)", box),
      key("family.start_range", [](Spec& s) -> auto& { return s.family.start_range; },
          "particle family: the start plant.x0 within +- this, m", non_negative_finite),
      key("family.goal_range", [](Spec& s) -> auto& { return s.family.goal_range; },
          "particle family: the goal goal.x within +- this, m", non_negative_finite),
      key("family.candidates", [](Spec& s) -> auto& { return s.family.candidates; },
          "adaptive curricula (max_uncertainty, info_gain, learning_progress): members drawn before each trial, of which one is practised",
          in_range(1, 4096)),
      key("family.preview", [](Spec& s) -> auto& { return s.family.preview; },
          "adaptive curricula on a figure8 or reach family: each candidate's postures at family.score_states states by inverse kinematics (ik), or "
          "linearised about the configured movement's, its tip's offset through the pseudo-inverse of its Jacobian (linear: no inverse "
          "kinematics per candidate; the one chosen is made in full either way)",
          one_of({"ik", "linear"})),
      key("family.screen", [](Spec& s) -> auto& { return s.family.screen; },
          "max_uncertainty, info_gain: every candidate scored on an eighth of its states (family.score_states) first, info_gain against every fourth "
          "reference state, then this many of the best on all of them, the "
          "choice among those (0: every candidate on all its states)",
          in_range(0, 4096)),
      key("family.score_states", [](Spec& s) -> auto& { return s.family.score_states; },
          "adaptive curricula: the states of each candidate that its score reads (a figure8 or reach family's previews; info_gain's states "
          "of any member); family.screen scores an eighth of them first",
          in_range(8, 4096)),
      key("family.reference", [](Spec& s) -> auto& { return s.family.reference; },
          "info_gain: members drawn once (never the held-out ones), 16 states each, over which it sums the variance removed", in_range(1, 1000)),
      key("family.regions", [](Spec& s) -> auto& { return s.family.regions; },
          "learning_progress: regions of the family's parameters, each with its own history of errors", in_range(1, 1000)),
      key("family.track_every", [](Spec& s) -> auto& { return s.family.track_every; },
          "trials between two trackings of the held-out movements on a twin of the plant (0: only after the last trial)", in_range(0, 1000000)),
      key("family.threshold", [](Spec& s) -> auto& { return s.family.threshold; },
          "the family is learned when the held-out median nMSE <= this (left out: arm.nmse_threshold for the arm, 0.01 for the particle)",
          non_negative_finite),
      key("family.worst_threshold", [](Spec& s) -> auto& { return s.family.worst_threshold; },
          "and the worst <= this", positive_finite),
      key("novelty.rate", [](Spec& s) -> auto& { return s.novelty.rate; },
          "the bound on data new to the learner: eta of its scale nu per bin of novelty, learned from copies of the learner scored on "
          "the samples after them (0: off, the learner's own bound)",
          [](const Value& v) -> std::string {
            const double x = std::get<double>(v);
            return x >= 0 && x <= 1 ? "" : "must be in [0, 1]";
          }),
      key("novelty.segment", [](Spec& s) -> auto& { return s.novelty.segment; },
          "samples between two copies of the learner (0: a copy at the start of every trial, so that every sample scored is one of "
          "a movement the copy never practised)",
          in_range(0, 1000000000)),
      key("novelty.every", [](Spec& s) -> auto& { return s.novelty.every; }, "every this-many-th sample after a copy is scored against it",
          in_range(1, 1000000000)),
      key("novelty.bins", [](Spec& s) -> auto& { return s.novelty.bins; }, "bins of the learner's novelty (equal in its log-odds, 1e-4 to 1e2), each with its own scale",
          in_range(1, 100)),
      key("novelty.max", [](Spec& s) -> auto& { return s.novelty.max; }, "the scale's ceiling",
          [](const Value& v) -> std::string {
            const double x = std::get<double>(v);
            return x >= 1 && x <= 1e6 ? "" : "must be in [1, 1e6]";
          }),
      key("output.model_format", [](Spec& s) -> auto& { return s.model_format; },
          "final model file: alm or xml (LWPR), ssgp (SSGP); left at the default, the learner's own", one_of({"alm", "xml", "ssgp"})),
      key("output.compress_model", [](Spec& s) -> auto& { return s.compress_model; },
          "store the final model file gzip-compressed, about a third of its size (every ALM reader takes either; zcat shows its text)"),
  };
  return k;
}

const Key* find_key(const std::string& name) {
  for (const auto& k : keys())
    if (k.name == name) return &k;
  return nullptr;
}

Value as_written(const Key& k, const Value& v) {
  if (k.type == Type::gains && std::get<NumberList>(v).size() == 1) return std::get<NumberList>(v)[0];
  return v;
}

}  // namespace alm::experiment
