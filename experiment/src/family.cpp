#include "family.hpp"

#include "alm/experiment/parts.hpp"

#include <alm/explore/rng.hpp>
#include <alm/sim/mujoco_plant.hpp>

#include <alm/control/cartesian.hpp>
#include <alm/sim/ik.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace alm::experiment {

namespace {

bool nonzero(const NumberList& v) {
  for (double x : v)
    if (x != 0) return true;
  return false;
}

// The configured movement's states a linearised preview is made about (Family::linearize).
constexpr std::size_t kLinearStates = 512;

// A preview of about `states` states of a movement lasting `duration` s: the step between two
// of them (a whole number of control steps dt) and the full movement's samples at dt.
struct PreviewStep {
  double dt;
  std::size_t samples;
};
PreviewStep preview_step(double duration, double dt, std::size_t states) {
  const double steps = duration / dt;
  return {std::max(1.0, std::floor(steps / static_cast<double>(states))) * dt, static_cast<std::size_t>(std::floor(steps + 1e-9)) + 1};
}

// (2u - 1) r: u in [0, 1] across +- r
double spread(double u, double r) { return (2.0 * u - 1.0) * r; }

}  // namespace

Family::Family(const Config& base, const sim::Plant& plant) : base_(base) {
  const Spec& s = base.spec();
  const FamilySpec& f = s.family;
  if (!f.varies()) return;
  if (s.task == "particle") {
    kind_ = "particle";
    key_ = f.start_range > 0 ? "family.start_range" : "family.goal_range";
    dims_ = (f.start_range > 0 ? 1 : 0) + (f.goal_range > 0 ? 1 : 0);
    return;
  }
  kind_ = s.arm.movement;
  if (kind_ == "waypoints") {
    key_ = "family.waypoint_range";
    dims_ = s.arm.waypoints.size() * s.arm.waypoints.front().size();
  } else if (kind_ == "figure8") {
    key_ = nonzero(f.center_range) ? "family.center_range" : nonzero(f.size_range) ? "family.size_range" : "family.period_range";
    dims_ = (nonzero(f.center_range) ? 3 : 0) + (nonzero(f.size_range) ? 2 : 0) + (f.period_range > 0 ? 1 : 0);
    center_ = s.arm.center;
    if (center_.empty()) {  // the tip at plant.q0, as the movement itself is centred
      const auto* mj = dynamic_cast<const sim::MujocoPlant*>(&plant);
      if (mj) {
        const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(s.plant.q0.data(), static_cast<Eigen::Index>(s.plant.q0.size()));
        const Eigen::Vector3d home = mj->site_position(mj->site(s.arm.site), q0);
        center_ = {home[0], home[1], home[2]};
      }
    }
  } else {
    key_ = "family.target_box";
    dims_ = 3 * std::max<std::size_t>(1, s.arm.targets.size());
  }
}

Config Family::member(const std::vector<double>& u, const std::string& name) const { return base_.with(values(u, name), name + " of " + key_); }

std::vector<std::pair<std::string, Value>> Family::values(const std::vector<double>& u, const std::string& name) const {
  if (u.size() != dims_)
    throw ConfigError(key_at() + ": " + name + " has a point of " + std::to_string(u.size()) + " numbers; the family has " +
                      std::to_string(dims_));
  const Spec& s = base_.spec();
  const FamilySpec& f = s.family;
  std::vector<std::pair<std::string, Value>> values;
  std::size_t k = 0;
  if (kind_ == "particle") {
    if (f.start_range > 0) values.emplace_back("plant.x0", s.plant.x0 + spread(u[k++], f.start_range));
    if (f.goal_range > 0) values.emplace_back("goal.x", s.goal.x + spread(u[k++], f.goal_range));
  } else if (kind_ == "waypoints") {
    NumberTable w = s.arm.waypoints;
    for (auto& row : w)
      for (double& a : row) a += spread(u[k++], f.waypoint_range);
    values.emplace_back("arm.waypoints", w);
  } else if (kind_ == "figure8") {
    if (nonzero(f.center_range)) {
      NumberList c = center_;
      for (std::size_t i = 0; i < 3; ++i) c[i] += spread(u[k++], f.center_range[i]);
      values.emplace_back("arm.center", c);
    }
    if (nonzero(f.size_range)) {
      NumberList z = s.arm.size;
      for (std::size_t i = 0; i < 2; ++i) z[i] += spread(u[k++], f.size_range[i]);
      values.emplace_back("arm.size", z);
    }
    if (f.period_range > 0) values.emplace_back("arm.period", s.arm.period + spread(u[k++], f.period_range));
  } else if (kind_ == "reach") {
    NumberTable targets;
    for (std::size_t t = 0; t < dims_ / 3; ++t) {
      NumberList p(3);
      for (std::size_t i = 0; i < 3; ++i) p[i] = f.target_box[i] + u[k++] * (f.target_box[i + 3] - f.target_box[i]);
      targets.push_back(p);
    }
    values.emplace_back("arm.targets", targets);
  }
  return values;
}

void Family::linearize(const std::vector<control::TrajectoryPoint>& movement, const sim::Plant& plant) {
  const Spec& s = base_.spec();
  if ((kind_ != "figure8" && kind_ != "reach") || s.family.preview != "linear" || movement.empty()) return;
  const ArmTip tip = arm_tip(base_, plant, s.dt);  // the path the movement's postures follow, step by step
  auto lin = std::make_shared<Linearization>();
  const std::size_t n = std::min(movement.size(), tip.path.size());
  const std::size_t every = std::max<std::size_t>(1, n / kLinearStates);
  lin->duration = arm_movement_duration(s);
  lin->step = static_cast<double>(every) * s.dt;
  lin->ranges = tip.plant->joint_ranges();
  const double lambda2 = sim::IkParams{}.damping * sim::IkParams{}.damping;  // the inverse kinematics' own damping
  for (std::size_t k = 0; k < n; k += every) {
    Eigen::MatrixXd J;
    tip.plant->site_position(tip.site, movement[k].q, &J);
    const Eigen::Matrix3d JJt = J * J.transpose() + lambda2 * Eigen::Matrix3d::Identity();
    lin->q.push_back(movement[k].q);
    lin->x.push_back(tip.path[k]);
    lin->pinv.push_back(J.transpose() * JJt.inverse());
  }
  linear_ = std::move(lin);
}

std::vector<std::vector<double>> heldout_points(const Spec& s, std::size_t dims) {
  // family.seed's own stream (a constant apart from the practice streams, which mix in the run's seed)
  explore::Rng rng(0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(s.family.seed));
  std::vector<std::vector<double>> out(static_cast<std::size_t>(s.family.heldout), std::vector<double>(dims));
  for (auto& u : out)
    for (double& x : u) x = rng.uniform();
  return out;
}

namespace {

// A Cartesian member's preview of about `states` states without inverse kinematics
// (Family::linearize), and without a configuration of its own (what a choice needs is its states).
FamilyMember linear_preview(const Family& f, const Family::Linearization& L, const std::vector<double>& u, const std::string& name,
                            const sim::Plant& plant, std::size_t states) {
  const Spec& s = f.base().spec();
  ArmTipParts parts;
  for (const auto& [key, v] : f.values(u, name)) {
    if (key == "arm.center") parts.center = std::get<NumberList>(v);
    if (key == "arm.size") parts.size = std::get<NumberList>(v);
    if (key == "arm.period") {
      parts.period = std::get<double>(v);
      if (!(parts.period > 0))
        throw ConfigError(f.key_at() + ": its " + name + " has a period that is not positive; a smaller range");
    }
    if (key == "arm.targets") parts.targets = std::get<NumberTable>(v);
  }
  const double duration =
      s.arm.movement == "figure8" && parts.period > 0 ? parts.period * static_cast<double>(s.arm.loops) : arm_movement_duration(s);
  const PreviewStep step = preview_step(duration, s.dt, states);
  const double sample_dt = step.dt;
  ArmTip tip;
  try {
    tip = arm_tip(f.base(), plant, sample_dt, parts);
  } catch (const ConfigError& e) {
    throw ConfigError(f.key_at() + ": its " + name + " cannot be followed (" + e.what() + "); a smaller range");
  }
  const long last = static_cast<long>(L.q.size()) - 1;
  std::vector<Eigen::VectorXd> q;
  q.reserve(tip.path.size());
  for (std::size_t k = 0; k < tip.path.size(); ++k) {
    const double at = static_cast<double>(k) * sample_dt / duration * L.duration;  // the same phase of the configured movement
    const auto j = static_cast<std::size_t>(std::clamp(std::lround(at / L.step), 0L, last));
    q.push_back(L.q[j] + L.pinv[j] * (tip.path[k] - L.x[j]));
    for (Eigen::Index i = 0; i < q.back().size(); ++i)
      if (q.back()[i] < L.ranges(i, 0) || q.back()[i] > L.ranges(i, 1))
        throw ConfigError(f.key_at() + ": its " + name + " needs joint " + std::to_string(i + 1) +
                          " outside its range; a smaller range");
  }
  return {u, control::from_samples(q, sample_dt), nullptr, step.samples};
}

FamilyMember member_at(const Family& f, const std::vector<double>& u, const std::string& name, const sim::Plant& plant, std::size_t preview) {
  if (const Family::Linearization* lin = preview > 0 ? f.linearization() : nullptr) return linear_preview(f, *lin, u, name, plant, preview);
  try {
    auto c = std::make_shared<const Config>(f.member(u, name));
    const Spec& s = c->spec();
    if (s.task == "particle") {
      if (std::abs(s.goal.x - s.plant.x0) <= s.goal.tol_x)
        throw ConfigError("its goal " + std::to_string(s.goal.x) + " m is within goal.tol_x of its start " + std::to_string(s.plant.x0) +
                          " m: nothing to move");
      auto plan = particle_plan(*c);
      const std::size_t n = plan.size();
      return {u, std::move(plan), c, n};
    }
    double sample_dt = 0;  // dt: the movement itself
    std::size_t samples = 0;
    if (preview > 0 && s.arm.movement != "waypoints") {
      const PreviewStep step = preview_step(arm_movement_duration(s), s.dt, preview);
      sample_dt = step.dt;
      samples = step.samples;
    }
    auto movement = arm_movement(*c, plant, false, sample_dt);
    if (preview == 0) check_torques(*c, plant, movement, "movement");  // a preview's: when it is chosen (make_member)
    if (samples == 0) samples = movement.size();
    return {u, std::move(movement), c, samples};
  } catch (const ConfigError& e) {  // said against the family's key: its range reaches where the plant cannot
    throw ConfigError(f.key_at() + ": its " + name + " cannot be followed (" + e.what() + "); a smaller range");
  }
}

}  // namespace

FamilyMember make_member(const Family& f, const std::vector<double>& u, const std::string& name, const sim::Plant& plant) {
  return member_at(f, u, name, plant, 0);
}

FamilyMember preview_member(const Family& f, const std::vector<double>& u, const std::string& name, const sim::Plant& plant, std::size_t states) {
  return member_at(f, u, name, plant, std::max<std::size_t>(1, states));
}

double linear_error(const Family& f, const std::vector<double>& u, const std::vector<control::TrajectoryPoint>& movement, const sim::Plant& plant,
                    std::size_t states) {
  std::vector<control::TrajectoryPoint> preview;
  try {
    preview = preview_member(f, u, "held-out member", plant, states).movement;
  } catch (const ConfigError&) {  // linearised outside a joint's range
    return std::numeric_limits<double>::infinity();
  }
  if (preview.size() < 2 || movement.size() < 2) return 0;
  const double dt = movement[1].t - movement[0].t;
  double worst = 0;
  for (const auto& p : preview) {
    const auto k = static_cast<std::size_t>(std::lround(p.t / dt));
    if (k < movement.size()) worst = std::max(worst, (p.q - movement[k].q).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace alm::experiment
