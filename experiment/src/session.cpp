#include "session.hpp"

#include <alm/io/csv_row.hpp>
#include <alm/learn/nmse.hpp>
#include "stability.hpp"

#include <alm/sim/mujoco_plant.hpp>
#include <alm/sim/ode_arm.hpp>
#include <alm/sim/particle.hpp>
#include <alm/sim/two_link_arm.hpp>

#include <alm/io/atomic_file.hpp>

#include <charconv>
#include <fstream>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

namespace alm::experiment {

namespace {

void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string resolve(const Config& c, const std::string& file) {
  namespace fs = std::filesystem;
  if (file.empty() || fs::path(file).is_absolute() || c.path().empty()) return file;
  return (fs::path(c.path()).parent_path() / file).lexically_normal().string();
}

}  // namespace

std::unique_ptr<sim::Plant> make_plant(const Config& c) {
  const std::string engine = c.text("plant.engine");
  const std::string task = c.text("task");
  auto wrong = [&](const std::string& why) { throw ConfigError(c.origin("plant.engine") + ": key 'plant.engine': " + why); };
  if (engine == "particle") {
    if (task != "particle") wrong("the particle is the plant of task = \"particle\"");
    sim::ParticleParams p;
    p.mass = c.number("plant.mass");
    p.drag = c.number("plant.drag");
    p.surface = c.text("plant.surface");
    p.slope = c.text("plant.slope");
    p.x0 = c.number("plant.x0");
    p.v0 = c.number("plant.v0");
    p.torque_limit = c.number("plant.max_force");
    try {
      return std::make_unique<sim::Particle>(p);
    } catch (const sim::Error& e) {
      // the slope's own key when the slope is what failed
      const std::string key = std::string(e.what()).find("slope") != std::string::npos ? "plant.slope" : "plant.surface";
      throw ConfigError(c.origin(key) + ": key '" + key + "': " + e.what());
    }
  }
  if (task != "arm") wrong("'" + engine + "' is a plant of task = \"arm\"");
  // The arm has as many joints as the waypoints have angles, or for a Cartesian movement as
  // plant.q0 (Config checked they agree).
  const auto& q0 = c.numbers("plant.q0");
  const bool cartesian = c.text("arm.movement") != "waypoints";
  const std::string joints_key = cartesian ? "plant.q0" : "arm.waypoints";
  const auto joints = static_cast<int>(cartesian ? q0.size() : c.table("arm.waypoints").front().size());
  const std::string integ = c.text("plant.integrator");
  if (engine == "mujoco") {
    sim::MujocoParams mp;
    mp.model = resolve(c, c.text("plant.model"));
    if (integ != "model") {
      if (integ != "euler" && integ != "rk4")
        throw ConfigError(c.origin("plant.integrator") + ": key 'plant.integrator': MuJoCo offers model, euler or rk4");
      mp.integrator = integ;
    }
    if (c.origin("plant.gravity") != "default") mp.gravity = c.number("plant.gravity");
    if (std::isfinite(c.number("plant.max_force"))) mp.torque_limit = c.number("plant.max_force");
    auto motors_differ = [&](int motors) {
      return ConfigError(c.origin("plant.model") + ": key 'plant.model': " + mp.model + " has " + std::to_string(motors) + " motors; " + joints_key +
                         " (" + c.origin(joints_key) + ") has " + std::to_string(joints) + " angles (one per joint)");
    };
    if (!q0.empty()) mp.q0 = Eigen::Map<const Eigen::VectorXd>(q0.data(), static_cast<Eigen::Index>(q0.size()));
    std::unique_ptr<sim::MujocoPlant> p;
    try {
      p = std::make_unique<sim::MujocoPlant>(mp);
    } catch (const sim::Error& e) {
      if (mp.q0) {  // a model whose motors do not match the waypoints is the likelier cause: say so
        mp.q0.reset();
        std::unique_ptr<sim::MujocoPlant> bare;
        try {
          bare = std::make_unique<sim::MujocoPlant>(mp);
        } catch (const sim::Error&) {
        }
        if (bare && bare->dof() != joints) throw motors_differ(bare->dof());
      }
      throw ConfigError(c.origin("plant.model") + ": key 'plant.model': " + e.what());
    }
    if (p->dof() != joints) throw motors_differ(p->dof());
    return p;
  }
  // the closed-form and ODE arms are the thesis's two-link arm
  if (joints != 2) {
    wrong("'" + engine + "' is the two-link arm; arm.waypoints (" + c.origin("arm.waypoints") + ") have " + std::to_string(joints) +
          " angles (an arm with other joints: engine = \"mujoco\" with its MJCF model)");
  }
  sim::ArmParams arm;
  arm.gravity = c.number("plant.gravity");
  arm.torque_limit = Eigen::Vector2d::Constant(c.number("plant.max_force"));
  if (!q0.empty()) arm.q0 = Eigen::Vector2d(q0[0], q0[1]);
  if (engine == "ode") return std::make_unique<sim::OdeArm>(arm);
  sim::Integrator i = sim::Integrator::rk4;
  if (integ == "euler")
    i = sim::Integrator::euler;
  else if (integ == "semi_implicit_euler")
    i = sim::Integrator::semi_implicit_euler;
  return std::make_unique<sim::AnalyticArm>(arm, i);
}

Session::Session(const Config& c, std::unique_ptr<sim::Plant> p, const RunOptions& options, const std::string& run_dir)
    : config(c),
      params(run_params(c)),
      progress(options.progress),
      plant(std::move(p)),
      learner(make_learner(c, plant->dof())),
      random(static_cast<std::uint64_t>(c.integer("seed"))),
      kind_(task_kind(c)),
      explorer_(make_explorer(c)),
      last_task_nmse_(std::numeric_limits<double>::quiet_NaN()),
      stop_(options.stop),
      on_step_(options.on_step),
      between_trials_(options.between_trials),
      run_dir_(run_dir),
      log_((std::filesystem::path(run_dir) / "steps.csv").string()) {
  const int n = plant->dof();
  std::string header = "step,trial,time";
  auto cols = [&](const char* name) {
    for (int i = 0; i < n; ++i) header += std::string(",") + name + std::to_string(i);
  };
  cols("q");
  cols("qd");
  cols("qdd_desired");
  cols("qdd_observed");
  cols("tau");
  cols("tau_predicted");
  cols("conf");
  cols("tau_before");
  cols("tau_true");
  header += ",trusted,mode,setpoint,rfs\n";
  log_.append(header);
}

Prediction Session::predict(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
  const int n = plant->dof();
  Eigen::VectorXd x(3 * n);
  x << q, qd, qdd;
  auto p = learner->predict(x);
  const bool finite = p.conf.allFinite();
  return {std::move(p.y), std::move(p.conf), finite};
}

bool Session::trusted(const Prediction& p) const { return params.trust.trusted(p.conf); }

void Session::act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd& qdd_desired, const Prediction* p, Gains gains) {
  if (interrupted()) throw Interrupted{};
  const int n = plant->dof();
  const Eigen::VectorXd q = plant->q(), qd = plant->qd();
  try {
    plant->step(tau, params.dt);
  } catch (const sim::Diverged& e) {  // say what the run can check of its causes
    throw sim::Diverged(std::string(e.what()) + "; " + divergence_causes(config, *plant, q, gains));
  }
  const Eigen::VectorXd& a = plant->observed_acceleration();
  const Eigen::VectorXd& applied = plant->applied_torque();
  Eigen::VectorXd x(3 * n);
  x << q, qd, a;
  const Eigen::VectorXd before = learner->update(x, applied);  // the model's guess for this sample
  ++counts_[static_cast<int>(mode)];
  high_gain_ += gains == Gains::high;
  if (peak_torque_.size() != n) peak_torque_ = Eigen::VectorXd::Zero(n);
  peak_torque_ = peak_torque_.cwiseMax(applied.cwiseAbs());

  // Scoring only: the truth where the model was asked, and whether the bound held there.
  const Eigen::VectorXd nan = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  const bool asked = p && qdd_desired.size() == n;
  const Eigen::VectorXd truth = asked ? plant->inverse_dynamics(q, qd, qdd_desired) : nan;
  const bool trust = asked && mode == Mode::controlled && trusted(*p);
  if (trust) {
    const double theta = params.trust.theta;
    ++calib_.steps;
    bool over = false;
    for (int i = 0; i < n; ++i) {
      const double err = std::abs(truth[i] - p->tau[i]);
      ++calib_.pairs;
      calib_.within_1sigma += err <= p->conf[i];
      calib_.within_2sigma += err <= 2.0 * p->conf[i];
      over |= err > theta;
    }
    calib_.over_theta += over;
  }

  std::string& r = row_;
  r.clear();
  r += std::to_string(step_++);
  r += ',';
  r += std::to_string(trial);
  r += ',';
  put(r, plant->time());
  auto vec = [&](const Eigen::VectorXd& v) {
    for (int i = 0; i < n; ++i) {
      r += ',';
      put(r, v[i]);
    }
  };
  vec(q);
  vec(qd);
  vec(qdd_desired.size() == n ? qdd_desired : nan);
  vec(a);
  vec(applied);
  vec(p ? p->tau : nan);
  vec(p ? p->conf : nan);
  vec(before);
  vec(truth);
  r += trust ? ",1," : ",0,";
  r += explore::mode_name(mode);
  r += ',';
  r += std::to_string(mode == Mode::exploring ? setpoint : -1);
  r += ',';
  const int fields = learner->total_size();
  r += std::to_string(fields);
  r += '\n';
  log_.append(r);
  if (on_step_) {
    StepRecord rec;
    rec.step = step_ - 1;
    rec.trial = trial;
    rec.time = plant->time();
    rec.q = q;
    rec.qd = qd;
    rec.qdd_desired = qdd_desired.size() == n ? qdd_desired : nan;
    rec.qdd_observed = a;
    rec.tau = applied;
    rec.tau_predicted = p ? p->tau : nan;
    rec.conf = p ? p->conf : nan;
    rec.tau_before = before;
    rec.tau_true = truth;
    rec.trusted = trust;
    rec.mode = explore::mode_name(mode);
    rec.setpoint = mode == Mode::exploring ? setpoint : -1;
    rec.rfs = fields;
    rec.model = learner.get();
    rec.plant = plant.get();
    on_step_(rec);
  }
}

void Session::begin_trial(int t) {
  trial = t;
  const std::vector<std::string> overrides = t > 1 && between_trials_ ? between_trials_(t) : std::vector<std::string>{};
  if (!overrides.empty()) {
    config.set(overrides);
    params = run_params(config);
    if (config.text("strategy") != explorer_->name()) {
      auto next = make_explorer(config);
      // a strategy that gathers before the first trial (the arm's flailing) cannot start later
      if (next->gathers(kind_)) {
        throw ConfigError(config.origin("strategy") + ": key 'strategy': " + next->name() +
                          " gathers its data before the first trial; it cannot start at trial " + std::to_string(t));
      }
      explorer_ = std::move(next);
    }
  }
  explorer_->begin_trial(*this);
}

void Session::trial_done(const TrialRecord& rec) {
  TrialRecord t = rec;
  t.theta = config.number("theta");
  t.strategy = config.text("strategy");
  trials.push_back(t);
  log_.flush();
  write_trials();
  if (progress) {
    progress("trial " + std::to_string(t.trial) + ": " + t.end + ", " + std::to_string(t.steps) + " samples (" + std::to_string(t.exploring) +
             " exploring), " + std::to_string(learner->total_size()) + " " + learner->size_unit());
  }
}

void Session::set_movement(std::vector<control::TrajectoryPoint> movement, double nmse_threshold) {
  movement_ = std::move(movement);
  nmse_threshold_ = nmse_threshold;
  movement_truth_.clear();
  for (const auto& p : movement_) movement_truth_.push_back(plant->inverse_dynamics(p.q, p.qd, p.qdd));
}

double Session::nmse_on(const std::vector<control::TrajectoryPoint>& points, const std::vector<Eigen::VectorXd>& truth) const {
  learn::Nmse e;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    e.add(truth[k], predict(p.q, p.qd, p.qdd).tau);
  }
  return e.value();
}

double Session::nmse_on_movement() const { return nmse_on(movement_, movement_truth_); }

void Session::set_heldout(std::vector<control::TrajectoryPoint> movement) {
  heldout_ = std::move(movement);
  heldout_truth_.clear();
  for (const auto& p : heldout_) heldout_truth_.push_back(plant->inverse_dynamics(p.q, p.qd, p.qdd));
}

double Session::nmse_on_heldout() const { return nmse_on(heldout_, heldout_truth_); }

bool Session::task_learned() {
  last_task_nmse_ = nmse_on_movement();
  task_curve.emplace_back(samples_total(), last_task_nmse_);
  const bool learned = last_task_nmse_ < nmse_threshold_;
  if (learned && samples_to_threshold < 0) samples_to_threshold = samples_total();
  return learned;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> Session::task_range() const {
  if (movement_.empty()) return {q(), q()};
  Eigen::VectorXd lo = movement_.front().q, hi = movement_.front().q;
  for (const auto& p : movement_) {
    lo = lo.cwiseMin(p.q);
    hi = hi.cwiseMax(p.q);
  }
  return {lo, hi};
}

Session::Visited Session::score_visited() {
  log_.flush();
  const int n = plant->dof();
  // columns of steps.csv: step, trial, time, q (n), qd (n), qdd_desired (n), qdd_observed (n), ...,
  // tau, tau_predicted, conf, tau_before, tau_true (n each), then trusted, mode at 3 + 9 n and 3 + 9 n + 1
  const std::size_t q0 = 3, qd0 = q0 + n, qdd0 = q0 + 3 * static_cast<std::size_t>(n), mode_col = 3 + 9 * static_cast<std::size_t>(n) + 1;
  std::ifstream in(log_.path());
  if (!in) throw std::runtime_error(log_.path() + ": cannot read back");
  std::string line;
  std::getline(in, line);  // header
  learn::Nmse all, controlled;
  long exploring = 0, in_region = 0;
  std::vector<std::string_view> cells;
  Eigen::VectorXd q(n), qd(n), qdd(n), x(3 * n);
  while (std::getline(in, line)) {
    io::split_row(line, cells);
    if (cells.size() <= mode_col) throw std::runtime_error(log_.path() + ": a row with " + std::to_string(cells.size()) + " columns");
    auto number = [&](std::size_t c) {
      double v = 0;
      std::from_chars(cells[c].data(), cells[c].data() + cells[c].size(), v);
      return v;
    };
    for (int i = 0; i < n; ++i) {
      q[i] = number(q0 + i);
      qd[i] = number(qd0 + i);
      qdd[i] = number(qdd0 + i);
    }
    x << q, qd, qdd;
    const Eigen::VectorXd truth = plant->inverse_dynamics(q, qd, qdd), pred = learner->predict(x).y;
    all.add(truth, pred);
    const std::string_view mode = cells[mode_col];
    if (mode == "controlled") controlled.add(truth, pred);
    if (mode == "exploring") {
      ++exploring;
      in_region += q[0] >= -1.0 && q[0] <= 3.0;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {all.value(), controlled.value(), exploring ? static_cast<double>(in_region) / static_cast<double>(exploring) : nan};
}

void Session::write_trials() const { io::write_atomically((std::filesystem::path(run_dir_) / "trials.csv").string(), trials_csv_text()); }

std::string Session::trials_csv_text() const {
  std::string out = "trial,reached,end,steps,controlled,exploring,initial,setpoints,tracking_rmse,nmse_task,theta,strategy\n";
  for (const auto& t : trials) {
    out += std::to_string(t.trial) + "," + (t.reached ? "1" : "0") + "," + t.end + "," + std::to_string(t.steps) + "," +
           std::to_string(t.controlled) + "," + std::to_string(t.exploring) + "," + std::to_string(t.initial) + "," + std::to_string(t.setpoints) +
           ",";
    put(out, t.tracking_rmse);
    out += ",";
    put(out, t.nmse_task);
    out += ",";
    put(out, t.theta);
    out += "," + t.strategy + "\n";
  }
  return out;
}

}  // namespace alm::experiment
