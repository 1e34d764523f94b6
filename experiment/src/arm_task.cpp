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

#include <alm/control/cartesian.hpp>
#include <alm/control/min_jerk.hpp>
#include <alm/control/composite.hpp>
#include <alm/sim/ik.hpp>
#include <alm/sim/mujoco_plant.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

namespace alm::experiment {

namespace {

Eigen::Vector3d point(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// What a movement is made of: the arm's values, or the held-out movement's where it replaces
// them, each with the key it came from (for errors).
struct MovementParts {
  const NumberList* center;
  const NumberList* size;
  double period;
  const NumberTable* targets;
  const NumberTable* waypoints;
  std::string center_key = "arm.center", size_key = "arm.size", period_key = "arm.period", targets_key = "arm.targets";
};

MovementParts arm_parts(const Spec& s) { return {&s.arm.center, &s.arm.size, s.arm.period, &s.arm.targets, &s.arm.waypoints}; }

MovementParts heldout_parts(const Spec& s) {
  MovementParts k = arm_parts(s);
  const HeldoutSpec& h = s.heldout;
  if (!h.center.empty()) k.center = &h.center, k.center_key = "heldout.center";
  if (!h.size.empty()) k.size = &h.size, k.size_key = "heldout.size";
  if (h.period > 0) k.period = h.period, k.period_key = "heldout.period";
  if (!h.targets.empty()) k.targets = &h.targets, k.targets_key = "heldout.targets";
  if (!h.waypoints.empty()) k.waypoints = &h.waypoints;
  return k;
}

// A Cartesian movement's tip path (figure8, reach) sampled at dt, with what inverse kinematics
// needs to follow it: the plant's kinematics, the tip's site, the start posture plant.q0.
struct TipPath {
  const sim::MujocoPlant* mj = nullptr;
  int site = -1;
  Eigen::VectorXd q0;
  std::vector<Eigen::Vector3d> path;
  std::string key;  ///< the key a failure to follow it is said against
};

TipPath tip_path(const Config& c, const sim::Plant& plant, const MovementParts& k, double dt) {
  const Spec& s = c.spec();
  const std::string& kind = s.arm.movement;
  TipPath out;
  out.mj = dynamic_cast<const sim::MujocoPlant*>(&plant);
  if (!out.mj) throw ConfigError(c.key_at("arm.movement") + ": " + kind + " needs plant.engine = mujoco");
  try {
    out.site = out.mj->site(s.arm.site);
  } catch (const sim::Error& e) {
    throw ConfigError(c.key_at("arm.site") + ": " + e.what());
  }
  const auto& q0v = s.plant.q0;
  out.q0 = Eigen::Map<const Eigen::VectorXd>(q0v.data(), static_cast<Eigen::Index>(q0v.size()));
  const Eigen::Vector3d home = k.center->empty() ? out.mj->site_position(out.site, out.q0) : point(*k.center);
  out.key = k.center_key;
  try {
    if (kind == "figure8") {
      const std::string& plane = s.arm.plane;
      const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d u = plane == "yz" ? y : x, v = plane == "xy" ? y : z;
      const auto& size = *k.size;
      out.path = control::figure_eight(home, size[0], size[1], u, v, static_cast<int>(s.arm.loops), k.period, dt);
    } else {
      out.key = k.targets_key;
      std::vector<Eigen::Vector3d> targets;
      for (const auto& t : *k.targets) targets.push_back(point(t));
      out.path = control::reaches(home, targets, s.arm.reach_duration, dt);
    }
  } catch (const std::invalid_argument& e) {
    throw ConfigError(c.key_at(out.key) + ": " + e.what());
  }
  return out;
}

std::vector<control::TrajectoryPoint> movement_of(const Config& c, const sim::Plant& plant, const MovementParts& k, double dt,
                                                  const sim::IkParams& ik = {}) {
  const Spec& s = c.spec();
  const std::string& kind = s.arm.movement;
  if (kind == "waypoints") {
    std::vector<Eigen::VectorXd> w;
    for (const auto& row : *k.waypoints) w.push_back(Eigen::Map<const Eigen::VectorXd>(row.data(), static_cast<Eigen::Index>(row.size())));
    return control::min_jerk(w, s.arm.durations, dt);
  }
  // a Cartesian path of the tip, then the joints by inverse kinematics from plant.q0
  const TipPath t = tip_path(c, plant, k, dt);
  std::string key = t.key;
  try {
    return control::from_samples(sim::follow_path(*t.mj, t.site, t.path, t.q0, t.q0, ik), dt);
  } catch (const sim::IkError& e) {
    if (kind == "figure8" && c.origin(k.center_key) == "default") key = k.size_key;  // the eight around the start: its size is at fault
    throw ConfigError(c.key_at(key) + ": " + e.what() + " (inverse kinematics from plant.q0)");
  }
}

}  // namespace

std::vector<control::TrajectoryPoint> arm_movement(const Config& c, const sim::Plant& plant, bool heldout, double sample_dt) {
  const double dt = sample_dt > 0 ? sample_dt : c.spec().dt;
  if (heldout) return c.spec().heldout.any() ? movement_of(c, plant, heldout_parts(c.spec()), dt) : std::vector<control::TrajectoryPoint>{};
  if (sample_dt <= 0) return movement_of(c, plant, arm_parts(c.spec()), dt);
  // a preview, to choose by: each posture to a micrometre (its states are a few hundred of the
  // movement's; the one chosen is solved in full)
  sim::IkParams loose;
  loose.tolerance = 1e-7;
  return movement_of(c, plant, arm_parts(c.spec()), dt, loose);
}

ArmTip arm_tip(const Config& c, const sim::Plant& plant, double dt, const ArmTipParts& parts) {
  if (c.spec().arm.movement == "waypoints") return {};
  MovementParts k = arm_parts(c.spec());
  if (!parts.center.empty()) k.center = &parts.center;
  if (!parts.size.empty()) k.size = &parts.size;
  if (parts.period > 0) k.period = parts.period;
  if (!parts.targets.empty()) k.targets = &parts.targets;
  TipPath t = tip_path(c, plant, k, dt);
  return {t.mj, t.site, std::move(t.path)};
}

double arm_movement_duration(const Spec& s) {
  const ArmSpec& a = s.arm;
  if (a.movement == "figure8") return a.period * static_cast<double>(a.loops);
  if (a.movement == "reach") return 2.0 * a.reach_duration * static_cast<double>(a.targets.size());
  double total = 0;
  for (double d : a.durations) total += d;
  return total;
}

std::vector<control::TrajectoryPoint> arm_movement(const Config& c) { return arm_movement(c, *make_plant(c)); }

Eigen::VectorXd check_torques(const Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement,
                              const std::string& which, std::vector<Eigen::VectorXd>* truth) {
  const Eigen::VectorXd limit = plant.torque_limit();
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(plant.dof());
  if (truth) {
    truth->clear();
    truth->reserve(movement.size());
  }
  for (const auto& p : movement) {
    const Eigen::VectorXd tau = plant.inverse_dynamics(p.q, p.qd, p.qdd);
    if (truth) truth->push_back(tau);
    peak = peak.cwiseMax(tau.cwiseAbs());
    for (int j = 0; j < tau.size(); ++j) {
      if (std::abs(tau[j]) > limit[j]) {
        char b[256];
        std::snprintf(b, sizeof b, "the %s needs %.4g N m at joint %d (t = %.3f s), beyond its torque limit %.4g N m", which.c_str(), tau[j], j + 1,
                      p.t, limit[j]);
        const std::string& movement = c.spec().arm.movement;
        const std::string key = movement == "waypoints" ? "arm.durations" : movement == "figure8" ? "arm.period" : "arm.reach_duration";
        throw ConfigError(c.key_at(key) + ": " + b + " (slower, or plant.max_force / the model's ctrlrange)");
      }
    }
  }
  return peak;
}

void run_arm(Session& s) {
  const Spec& run = s.spec();
  const ArmSpec& t = run.arm;
  const auto& traj = s.movement();
  const int n = s.dof();
  const Eigen::VectorXd none;

  // Thesis step 1: a random data cloud at the start (of trial 1's movement).
  s.set_trial(1);
  s.practise(1);
  s.reset_plant();
  s.set_state(traj.front().q, traj.front().qd);
  for (long k = 0; k < run.initial_cloud; ++k) {
    Eigen::VectorXd u(n);
    for (int i = 0; i < n; ++i) u[i] = s.rng().normal(0.0, run.initial_std);
    s.act(u, Mode::initial, none, nullptr, Gains::low);
  }

  // the held-out movements tracked on the twin (scoring only) every family.track_every trials and after the last
  auto tracks = [&](int trial, bool final_trial) {
    const long every = run.family.track_every;
    return s.has_family() && (final_trial || (every > 0 && trial % every == 0));
  };
  int first = 1, last = run.max_trials;
  if (const auto gathered = s.explorer().gather(s)) {
    TrialRecord rec;
    rec.trial = 1;
    rec.end = gathered->learned ? "explored" : "budget";
    rec.nmse_task = s.last_task_nmse();
    std::tie(rec.nmse_family, rec.nmse_family_worst) = s.last_family_nmse();
    if (tracks(1, false)) rec.tracking_family = s.tracking_family();
    rec.family_point = s.practised_point();
    rec.exploring = gathered->samples;
    rec.initial = s.samples(Mode::initial);
    rec.steps = rec.exploring + rec.initial;
    s.trial_done(rec);
    first = last = 2;
  }

  for (int trial = first; trial <= last; ++trial) {
    s.begin_trial(trial);
    s.practise(trial);  // the movement the curriculum chose (a family), else the configured one
    explore::Explorer& explorer = s.explorer();
    s.set_state(traj.front().q, traj.front().qd);
    TrialRecord rec;
    rec.trial = trial;
    const Session::TrialStart start = s.trial_start();
    double sq = 0;
    Eigen::VectorXd sq_joint = Eigen::VectorXd::Zero(n);
    control::Composite feedback(control::PidGains::pd(n, t.kp, t.kd));  // the composite law with its low gains
    explore::Step step;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k + 1 < traj.size(); ++k) {
      const auto& d = traj[k];
      step.q = s.q();
      step.qd = s.qd();
      step.qdd_desired = d.qdd;
      step.error = d.q - step.q;
      step.error_rate = d.qd - step.qd;
      step.p = s.predict(step.q, step.qd, d.qdd);
      step.command = feedback.control(step.p.tau, step.error, step.error_rate, run.dt);  // the model's torque at (q, qd, qdd_d) + low-gain PD
      explorer.step(s, step);
      const Eigen::VectorXd e = s.q() - traj[k + 1].q;
      const double err = e.norm();
      sq += err * err;
      sq_joint += e.cwiseAbs2();
      // Scoring only, as often as the flailing baseline is scored: samples_to_threshold counts
      // the samples up to the first check below the threshold, not up to the end of its trial.
      // A family is judged after each trial (its held-out movements, not the one practised).
      if (!s.has_family() && (k + 1) % static_cast<std::size_t>(t.eval_every) == 0 && k + 2 < traj.size()) s.task_learned();
    }
    rec.trial_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rec.choose_seconds = s.choose_seconds();
    rec.member_seconds = s.member_seconds();
    rec.tracking_rmse = std::sqrt(sq / static_cast<double>(traj.size() - 1));
    rec.tracking_rmse_joint = (sq_joint / static_cast<double>(traj.size() - 1)).cwiseSqrt();
    rec.reached = s.task_learned();
    std::tie(rec.nmse_family, rec.nmse_family_worst) = s.last_family_nmse();
    if (tracks(trial, rec.reached || trial == last)) rec.tracking_family = s.tracking_family();
    rec.family_point = s.practised_point();
    rec.nmse_task = s.last_task_nmse();
    if (s.has_heldout()) rec.nmse_heldout = s.nmse_on_heldout();
    rec.end = rec.reached ? "tracked" : "continue";
    explorer.end_trial(s, rec.end);
    s.count_trial(start, rec);
    s.trial_done(rec);
    if (rec.reached) break;
  }
}

}  // namespace alm::experiment
