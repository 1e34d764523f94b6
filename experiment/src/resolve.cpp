#include "alm/experiment/resolve.hpp"

#include "alm/experiment/parts.hpp"
#include "learner_defaults.hpp"
#include "curriculum.hpp"
#include "family.hpp"
#include "params.hpp"
#include "stability.hpp"
#include "wording.hpp"

#include <alm/explore/rng.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>

namespace alm::experiment {

namespace {

std::string num(double v) { return short_number(v, 4); }

// dt: the model's timestep where the plant integrates at one of its own, and then a whole
// multiple of it where the configuration sets it.
void derive_control_step(Config& c, const sim::Plant& plant, std::vector<std::string>& checks) {
  const std::string& engine = c.spec().plant.engine;
  const double h = plant.integration_step();
  if (h > 0) {
    c.derive("dt", h, "derived from the model: the timestep of " + c.spec().plant.model);
    const double dt = c.spec().dt;
    if (sim::substeps(dt, h) == 0)
      throw ConfigError(c.key_at("dt") + ": " + num(dt) + " s is not a whole multiple of the model's timestep " + num(h) + " s (" +
                        c.spec().plant.model + "): set dt to one (" + num(h) + ", " + num(2 * h) +
                        ", ...), or leave dt out to control at the model's timestep");
    checks.push_back("control step: dt = " + num(dt) + " s, " + std::to_string(sim::substeps(dt, h)) + " of the model's timestep " + num(h) +
                     " s with the torque held");
  } else if (engine == "ode" || engine == "analytic") {
    c.derive("dt", 0.001, "derived from the plant: the two-link arm's step, 1 ms");
  }
}

// Every segment of the movement must span control steps: fewer than two and the sampled movement
// skips it (an error), fewer than twenty and the feedback cannot follow its accelerations.
void check_segments(const Config& c, std::vector<std::string>& warnings, std::vector<std::string>& checks) {
  const std::string& kind = c.spec().arm.movement;
  const std::string key = kind == "waypoints" ? "arm.durations" : kind == "figure8" ? "arm.period" : "arm.reach_duration";
  const auto& arm = c.spec().arm;
  const std::vector<double> segments = kind == "waypoints" ? arm.durations : std::vector<double>{kind == "figure8" ? arm.period : arm.reach_duration};
  const double dt = c.spec().dt;
  std::size_t shortest = 0;
  for (std::size_t k = 1; k < segments.size(); ++k)
    if (segments[k] < segments[shortest]) shortest = k;
  const double steps = segments[shortest] / dt;
  const std::string what = kind == "waypoints" ? "segment " + std::to_string(shortest + 1) : kind == "figure8" ? "a loop" : "a leg";
  checks.push_back("control steps: the shortest movement segment (" + what + ", " + num(segments[shortest]) + " s) is " + num(steps) +
                   " control steps of dt = " + num(dt) + " s (20 or more follow it)");
  if (steps < 2)
    throw ConfigError(c.key_at(key) + ": " + what + " lasts " + num(segments[shortest]) +
                      " s, less than two control steps of dt = " + num(dt) +
                      " s: the sampled movement skips it; lengthen it or set dt <= " + num(segments[shortest] / 20) + " s");
  // the whole movement is sampled at every control step, in memory: a bound on its length
  constexpr double kMaxMovementSteps = 1e7;
  double total = 0;
  for (double s : segments) total += s;
  if (kind == "figure8") total *= static_cast<double>(c.spec().arm.loops);
  if (kind == "reach") total *= 2.0 * static_cast<double>(c.spec().arm.targets.size());
  if (total / dt > kMaxMovementSteps) {
    const std::string parts = kind == "figure8" ? " (arm.loops = " + std::to_string(c.spec().arm.loops) + " loops)"
                              : kind == "reach" ? " (to and from " + std::to_string(c.spec().arm.targets.size()) + " arm.targets)"
                                                : "";
    throw ConfigError(c.key_at(key) + ": the movement lasts " + num(total) + " s" + parts + ", " + num(total / dt) +
                      " control steps of dt = " + num(dt) + " s: more than the " + num(kMaxMovementSteps) + " a movement may have");
  }
  if (steps < 20)
    warnings.push_back(key + ": " + what + " lasts " + num(segments[shortest]) + " s, only " + num(steps) + " control steps of dt = " + num(dt) +
                       " s: the feedback cannot follow its accelerations (dt <= " + num(segments[shortest] / 20) + " s gives it 20)");
}

// A movement along which no joint moves gives nothing to learn (and no scale to derive).
void check_moves(const Config& c, const std::vector<control::TrajectoryPoint>& movement) {
  Eigen::VectorXd lo = movement.front().q, hi = lo;
  for (const auto& p : movement) lo = lo.cwiseMin(p.q), hi = hi.cwiseMax(p.q);
  if ((hi - lo).maxCoeff() > 0) return;
  const std::string& kind = c.spec().arm.movement;
  const std::string key = kind == "waypoints" ? "arm.waypoints" : kind == "figure8" ? "arm.size" : "arm.targets";
  throw ConfigError(c.key_at(key) + ": the movement does not move any joint: there is nothing to learn along it");
}

// How much of each actuator the movement itself takes, `need` (check_torques has refused more than all).
void check_headroom(const sim::Plant& plant, const Eigen::VectorXd& need, std::vector<std::string>& warnings, std::vector<std::string>& checks) {
  const Eigen::VectorXd limit = plant.torque_limit();
  std::string needs, limits, unlimited;
  for (int j = 0; j < need.size(); ++j) {
    add_item(needs, num(need[j]));
    add_item(limits, num(limit[j]));
    if (!std::isfinite(limit[j])) add_item(unlimited, std::to_string(j + 1));
    if (std::isfinite(limit[j]) && need[j] > 0.9 * limit[j])
      warnings.push_back("joint " + std::to_string(j + 1) + ": the movement needs " + num(need[j]) + " N m of its " + num(limit[j]) + " N m (" +
                         num(100 * need[j] / limit[j]) +
                         " %): little is left for feedback (plant.max_force, the model's ctrlrange or a slower movement)");
  }
  checks.push_back("torques: the movement needs up to (" + needs + ") N m; limits (" + limits + ") N m" +
                   (unlimited.empty() ? ""
                                      : "; joint " + unlimited +
                                            " unlimited (plant.max_force = inf and no ctrlrange): a diverging law is not stopped by saturation"));
}

// Held-out movements that are the same movement would count it twice: K distinct ones or an
// error naming family.heldout (a range too small to tell members apart).
void check_distinct(const Config& c, const Family& family, const std::vector<std::vector<control::TrajectoryPoint>>& movements) {
  std::vector<std::vector<double>> seen;
  for (const auto& m : movements) {
    std::vector<double> print;  // 16 states along it, to a nanoradian
    for (std::size_t k = 0; k < 16; ++k)
      for (double q : m[k * (m.size() - 1) / 15].q) print.push_back(std::round(q * 1e9));
    if (std::find(seen.begin(), seen.end(), print) == seen.end()) seen.push_back(std::move(print));
  }
  if (seen.size() < movements.size())
    throw ConfigError(c.key_at("family.heldout") + ": " + std::to_string(movements.size()) +
                      " held-out movements, but the family gives only " + std::to_string(seen.size()) +
                      (seen.size() == 1 ? " distinct one among them (" : " distinct ones among them (") + family.key() +
                      ", from " + family.origin() + "): a wider range or fewer held-out movements");
}

// info_gain's reference: family.reference members from a stream of their own (never the held-out
// ones), 16 states of each, one per column (q, qd, qdd).
Eigen::MatrixXd reference_states(const Config& c, const Family& family, const sim::Plant& plant) {
  const Spec& s = c.spec();
  explore::Rng rng((static_cast<std::uint64_t>(s.family.seed) * 0x100000001b3ULL) ^ (static_cast<std::uint64_t>(s.seed) + 0x7f4a7c15ULL) ^
                   0xc2b2ae3d27d4eb4fULL);
  std::vector<learn::Samples> parts;
  Eigen::Index cols = 0;
  for (long k = 0; k < s.family.reference; ++k) {
    std::vector<double> u(family.dims());
    for (double& x : u) x = rng.uniform();
    try {
      parts.push_back(movement_samples(make_member(family, u, "reference member " + std::to_string(k + 1), plant).movement, 16));
      cols += parts.back().x.cols();
    } catch (const ConfigError&) {  // a member the arm cannot follow is not part of the family it can learn
    }
  }
  if (parts.empty())
    throw ConfigError(family.key_at() + ": none of the " + std::to_string(s.family.reference) +
                      " reference members can be followed (a smaller range)");
  Eigen::MatrixXd out(parts.front().x.rows(), cols);
  Eigen::Index at = 0;
  for (const auto& p : parts) out.middleCols(at, p.x.cols()) = p.x, at += p.x.cols();
  return out;
}

// family.preview = linear: how far (rad, any joint) a held-out member's linearised preview may be
// from its inverse kinematics (a figure-eight family of +-3 cm: about 0.06 rad; rankings of
// candidates by max_uncertainty from the previews and from the full movements agree to a
// Spearman 0.98 there, and not at all for a reach family 0.35 rad off).
constexpr double kLinearTolerance = 0.1;

// A family's held-out movements, and what each trial practises: every member checked as the
// movement is, before anything is written.
// The curriculum the configuration names (one written in Python: the one `given` makes).
std::shared_ptr<Curriculum> curriculum_for(const Config& c, std::size_t dims, const CurriculumFactory& given) {
  const std::string& name = c.spec().curriculum;
  if (!explore::is_python_strategy(name)) return make_curriculum(c.spec(), dims);
  if (!given) {
    throw ConfigError(c.key_at("curriculum") + ": " + name + " is a curriculum written in Python: run it from Python, alm.run(config, out_dir, curriculum=" +
                      name.substr(std::string(explore::kPythonStrategyPrefix).size()) + "()), which supplies it");
  }
  std::shared_ptr<Curriculum> made = given(c, dims);
  if (!made || made->name() != name) throw ConfigError(c.key_at("curriculum") + ": the curriculum supplied for " + name + " is called " + (made ? made->name() : "nothing"));
  return made;
}

void plan_family(Config& c, const sim::Plant& plant, Resolved& r, const CurriculumFactory& given) {
  Family family(c, plant);
  if (!family.varies()) return;
  family.linearize(r.movement, plant);  // family.preview = linear: candidates previewed about the movement
  if (c.spec().family.preview == "linear" && !family.linearization())
    r.warnings.push_back(c.origin("family.preview") +
                         ": key 'family.preview': linear applies to a figure8 or reach family; this one's members need no inverse kinematics and are "
                         "previewed in full");
  if (c.spec().family.threshold == 0) {  // left out (or 0): the task's
    const bool arm = c.spec().task == "arm";
    c.derive("family.threshold", arm ? c.spec().arm.nmse_threshold : 0.01,
             arm ? "derived from arm.nmse_threshold" : "derived: the particle's default");
  }
  auto f = std::make_shared<const Family>(family);
  const auto preview_states = static_cast<std::size_t>(c.spec().family.score_states);  // the states of a candidate's preview
  {  // its own plant, made when first asked (a replay's candidates)
    auto own = std::make_shared<std::unique_ptr<sim::Plant>>();
    const Config base = c;
    r.preview = [f, own, base, preview_states](const std::vector<double>& u) -> std::vector<control::TrajectoryPoint> {
      if (!*own) *own = make_plant(base);
      try {
        return preview_member(*f, u, "candidate", **own, preview_states).movement;
      } catch (const ConfigError&) {
        return {};
      }
    };
  }
  const auto points = heldout_points(c.spec(), family.dims());
  for (std::size_t k = 0; k < points.size(); ++k)
    r.family_heldout.push_back(make_member(family, points[k], "held-out member " + std::to_string(k + 1), plant).movement);
  check_distinct(c, family, r.family_heldout);
  if (const auto* lin = family.linearization()) {  // its previews must hold where the family is judged
    auto rad = [](double v) {
      char t[32];
      std::snprintf(t, sizeof t, "%.3g rad", v);
      return std::string(t);
    };
    double worst = 0;
    std::size_t at = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double e = linear_error(family, points[k], r.family_heldout[k], plant, preview_states);
      if (e > worst) worst = e, at = k;
    }
    char b[320];
    std::snprintf(b, sizeof b, "the linearised previews' postures are within %.3g rad of the inverse kinematics' on the held-out movements", worst);
    if (worst > kLinearTolerance) {
      std::snprintf(b, sizeof b,
                    ": key 'family.preview': linear: held-out member %zu's previewed posture is %s from its inverse kinematics' (at most %.3g rad): "
                    "the family is too wide to linearise about the movement (family.preview = ik)",
                    at + 1, std::isinf(worst) ? "outside a joint's range, far" : rad(worst).c_str(), kLinearTolerance);
      throw ConfigError(c.origin("family.preview") + b);
    }
    r.checks.push_back(std::string("family: ") + b + " (" + std::to_string(lin->q.size()) + " states of the movement)");
  }
  std::shared_ptr<Curriculum> curriculum = curriculum_for(c, family.dims(), given);
  if (curriculum->adaptive()) {  // chosen by the model before each trial, among fresh candidates
    if (curriculum->wants_reference()) curriculum->set_reference(reference_states(c, family, plant));
    const long m = c.spec().family.candidates;
    r.choose = [f, curriculum, m, preview_states](int trial, const learn::Learner& model, const sim::Plant& on, double last_error, FamilyChoice& seen,
                                                  bool watched) {
      if (trial > 1) curriculum->practised(last_error);
      // previews to choose among (a Cartesian path solved at a few hundred points), then the one chosen in full
      std::vector<Candidate> candidates;
      for (long k = 0; k < m; ++k) {
        if (!curriculum->reads_movements()) {  // only the points: the movement of the one chosen is made below
          candidates.push_back({curriculum->next(trial), {}, nullptr, 0});
          continue;
        }
        try {
          candidates.push_back(preview_member(*f, curriculum->next(trial), "candidate " + std::to_string(k + 1), on, preview_states));
        } catch (const ConfigError&) {  // a candidate the arm cannot follow is not a candidate
        }
      }
      while (!candidates.empty()) {
        const Choice choice = curriculum->choose(candidates, model);
        try {
          const auto t0 = std::chrono::steady_clock::now();
          FamilyMember member = make_member(*f, candidates[choice.index].u, "candidate chosen for trial " + std::to_string(trial), on);
          seen =
              FamilyChoice{trial, {}, choice.scores, {}, choice.index, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
          for (auto& c : candidates) {
            if (c.movement.empty() && watched) {  // a preview for the window only: the choice is made
              try {
                c.movement = preview_member(*f, c.u, "candidate", on, preview_states).movement;
              } catch (const ConfigError&) {
              }
            }
            seen.points.push_back(std::move(c.u));
            seen.previews.push_back(std::move(c.movement));
          }
          return member;
        } catch (const ConfigError&) {  // followed at a few hundred points but not at every step: the next best
          candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(choice.index));
        }
      }
      throw ConfigError(f->key_at() + ": none of the " + std::to_string(m) + " candidates for trial " +
                        std::to_string(trial) + " can be followed (a smaller range)");
    };
    r.checks.push_back("family: " + std::to_string(points.size()) + " distinct held-out movements, each checked as the movement is; " +
                       std::to_string(m) + " candidates before each trial (" + curriculum->name() + ")");
    return;
  }
  // one more than max_trials: a strategy that gathers first tracks in trial 2
  for (int t = 1; t <= static_cast<int>(c.spec().max_trials) + 1; ++t) {
    const auto u = curriculum->next(t);
    r.practice.push_back(u.empty() ? FamilyMember{} : make_member(family, u, "member practised in trial " + std::to_string(t), plant));
  }
  r.checks.push_back("family: " + std::to_string(points.size()) + " distinct held-out movements and " + std::to_string(r.practice.size()) +
                     " practised ones (" + curriculum->name() + "), each checked as the movement is");
}

}  // namespace

namespace {

class RecordedStrategy final : public explore::Explorer {
 public:
  explicit RecordedStrategy(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  bool supports(explore::TaskKind) const override { return true; }
  bool step(explore::Context&, const explore::Step&) override { throw std::logic_error(name_ + " is only recorded here: it cannot act"); }

 private:
  std::string name_;
};

}  // namespace

namespace {

class RecordedCurriculum final : public Curriculum {
 public:
  explicit RecordedCurriculum(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  bool adaptive() const override { return true; }  // nothing is planned ahead
  std::vector<double> next(int) override { throw std::logic_error(name_ + " is only recorded here: it cannot choose"); }

 private:
  std::string name_;
};

}  // namespace

CurriculumFactory recorded_curriculum() {
  return [](const Config& c, std::size_t) -> std::unique_ptr<Curriculum> { return std::make_unique<RecordedCurriculum>(c.spec().curriculum); };
}

ExplorerFactory recorded_strategy() {
  return [](const Config& c) -> std::unique_ptr<explore::Explorer> { return std::make_unique<RecordedStrategy>(c.spec().strategy); };
}

Resolved resolve(const Config& config, const ExplorerFactory& explorer, const CurriculumFactory& curriculum) {
  Resolved r{config, make_plant(config), {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  Config& c = r.config;
  derive_control_step(c, *r.plant, r.checks);
  if (c.spec().task == "arm") {
    check_segments(c, r.warnings, r.checks);
    r.movement = arm_movement(c, *r.plant);
    check_moves(c, r.movement);
    const Eigen::VectorXd need = check_torques(c, *r.plant, r.movement, "movement", &r.movement_truth);
    r.heldout = arm_movement(c, *r.plant, true);
    check_torques(c, *r.plant, r.heldout, "held-out movement", &r.heldout_truth);
    check_headroom(*r.plant, need, r.warnings, r.checks);
    derive_gains(c, *r.plant, r.movement, r.warnings);
    derive_learner_defaults(c, r.movement);
    plan_family(c, *r.plant, r, curriculum);
  } else {
    derive_learner_defaults(c, particle_plan(c));
    plan_family(c, *r.plant, r, curriculum);
  }
  check_feedback(c, *r.plant, r.movement, r.warnings, r.checks);
  // the model file in the learner's own format (so that config.toml repeats the run as it was)
  // the run's strategy (it must suit the task; its completion gains may be derived) and learner
  r.explorer = make_explorer(c, explorer);
  r.learner = make_learner(c, r.plant->dof());
  c.derive("output.model_format", r.learner->formats().front().first, "derived from the learner: its own format");
  return r;
}

}  // namespace alm::experiment
