#include "session.hpp"

#include "alm/experiment/family_choices.hpp"
#include "alm/experiment/parts.hpp"
#include "stability.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/learn/nmse.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

namespace alm::experiment {

namespace {

void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

Session::Session(Config c, std::unique_ptr<sim::Plant> plant, std::unique_ptr<learn::Learner> learner, std::unique_ptr<explore::Explorer> explorer,
                 const SessionHooks& options, const std::string& run_dir)
    : config_(std::move(c)),
      progress_(options.progress),
      plant_(std::move(plant)),
      learner_(std::move(learner)),
      random_(static_cast<std::uint64_t>(config_.spec().seed)),
      kind_(task_kind(config_)),
      explorer_(std::move(explorer)),
      on_choice_(options.on_choice),
      last_task_nmse_(std::numeric_limits<double>::quiet_NaN()),
      stop_(options.stop),
      between_trials_(options.between_trials),
      run_dir_(run_dir),
      steps_((std::filesystem::path(run_dir) / "steps.csv").string(), plant_->dof()),
      scorer_(config_.spec().trust) {
  const int n = plant_->dof();
  for (auto* v : {&record_.q, &record_.qd, &record_.qdd_desired, &record_.qdd_observed, &record_.tau, &record_.tau_predicted, &record_.conf,
                  &record_.tau_before, &record_.tau_true})
    v->resize(n);
  recorders_ = {&steps_, &scorer_};
  if (options.on_step) recorders_.push_back(&feed_.emplace(options.on_step));
}

Prediction Session::predict(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
  const int n = plant_->dof();
  Eigen::VectorXd x(3 * n);
  x << q, qd, qdd;
  auto p = learner_->predict(x);
  const bool finite = p.conf.allFinite();
  return {std::move(p.y), std::move(p.conf), finite};
}

bool Session::trusted(const Prediction& p) const { return config_.spec().trust.trusted(p.conf); }

void Session::act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd& qdd_desired, const Prediction* p, Gains gains) {
  if (interrupted()) throw Interrupted{};
  const int n = plant_->dof();
  StepRecord& r = record_;
  r.q = plant_->q();
  r.qd = plant_->qd();
  // the plant steps
  try {
    plant_->step(tau, config_.spec().dt);
  } catch (const sim::Diverged& e) {  // say what the run can check of its causes
    throw sim::Diverged(std::string(e.what()) + "; " + divergence_causes(config_, *plant_, r.q, gains));
  }
  r.qdd_observed = plant_->observed_acceleration();
  r.tau = plant_->applied_torque();
  // the learner learns the sample (q, qd, the observed qdd) -> the applied tau
  Eigen::VectorXd x(3 * n);
  x << r.q, r.qd, r.qdd_observed;
  r.tau_before = learner_->update(x, r.tau);  // the model's guess for this sample
  practice_error_.add(r.tau, r.tau_before);
  // scoring only: the truth where the model was asked, and whether the run trusted it there
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool asked = p && qdd_desired.size() == n;
  if (qdd_desired.size() == n)
    r.qdd_desired = qdd_desired;
  else
    r.qdd_desired.setConstant(nan);
  if (asked)
    r.tau_true = plant_->inverse_dynamics(r.q, r.qd, qdd_desired);
  else
    r.tau_true.setConstant(nan);
  if (p) {
    r.tau_predicted = p->tau;
    r.conf = p->conf;
  } else {
    r.tau_predicted.setConstant(nan);
    r.conf.setConstant(nan);
  }
  r.step = step_++;
  r.trial = trial_;
  r.time = plant_->time();
  r.trusted = asked && mode == Mode::controlled && trusted(*p);
  r.mode = explore::mode_name(mode);
  r.setpoint = mode == Mode::exploring ? setpoint_ : -1;
  r.rfs = learner_->total_size();
  r.high_gain = gains == Gains::high;
  r.model = learner_.get();
  r.plant = plant_.get();
  // and the step's record goes to every recorder
  for (Recorder* rec : recorders_) rec->record(r);
}

void Session::begin_trial(int t) {
  trial_ = t;
  learner_->new_movement();  // what the model knew before this trial's movement (novelty.segment = 0)
  const std::vector<std::string> overrides = t > 1 && between_trials_ ? between_trials_(t) : std::vector<std::string>{};
  if (!overrides.empty()) {
    config_.set(overrides);
    if (config_.spec().strategy != explorer_->name()) {
      auto next = make_explorer(config_);
      // a strategy that gathers before the first trial (the arm's flailing) cannot start later
      if (next->gathers(kind_)) {
        throw ConfigError(config_.key_at("strategy") + ": " + next->name() +
                          " gathers its data before the first trial; it cannot start at trial " + std::to_string(t));
      }
      explorer_ = std::move(next);
    }
  }
  explorer_->begin_trial(*this);
}

void Session::count_trial(const TrialStart& start, TrialRecord& rec) const {
  rec.initial = samples(Mode::initial) - start.samples[0];
  rec.controlled = samples(Mode::controlled) - start.samples[1];
  rec.exploring = samples(Mode::exploring) - start.samples[2];
  rec.steps = rec.initial + rec.controlled + rec.exploring;
  rec.setpoints = setpoints_ - start.setpoints;
}

void Session::trial_done(const TrialRecord& rec) {
  TrialRecord t = rec;
  t.theta = config_.spec().trust.theta;
  t.strategy = config_.spec().strategy;
  trials_.push_back(t);
  steps_.flush();
  write_trials();
  if (progress_) {
    progress_("trial " + std::to_string(t.trial) + ": " + t.end + ", " + std::to_string(t.steps) + " samples (" + std::to_string(t.exploring) +
             " exploring), " + std::to_string(learner_->total_size()) + " " + learner_->size_unit());
  }
}

namespace {
// The true inverse dynamics at every point of a movement: `given` where it has one per point.
std::vector<Eigen::VectorXd> truth_of(const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, std::vector<Eigen::VectorXd> given) {
  if (given.size() == movement.size()) return given;
  std::vector<Eigen::VectorXd> truth;
  truth.reserve(movement.size());
  for (const auto& p : movement) truth.push_back(plant.inverse_dynamics(p.q, p.qd, p.qdd));
  return truth;
}
}  // namespace

void Session::set_movement(std::vector<control::TrajectoryPoint> movement, double nmse_threshold, std::vector<Eigen::VectorXd> truth) {
  movement_ = std::move(movement);
  nmse_threshold_ = nmse_threshold;
  movement_truth_ = truth_of(*plant_, movement_, std::move(truth));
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

void Session::set_heldout(std::vector<control::TrajectoryPoint> movement, std::vector<Eigen::VectorXd> truth) {
  heldout_ = std::move(movement);
  heldout_truth_ = truth_of(*plant_, heldout_, std::move(truth));
}

double Session::nmse_on_heldout() const { return nmse_on(heldout_, heldout_truth_); }

bool Session::task_learned() {
  last_task_nmse_ = nmse_on_movement();
  task_curve_.emplace_back(samples_total(), last_task_nmse_);
  const bool learned = last_task_nmse_ < nmse_threshold_;
  if (learned && samples_to_threshold_ < 0) samples_to_threshold_ = samples_total();
  if (!has_family()) return learned;
  // with a family, the task is the family: judged on movements never practised
  last_family_ = nmse_family();
  family_curve_.push_back({static_cast<double>(samples_total()), last_family_.first, last_family_.second});
  const bool family_learned = last_family_.first <= family_threshold_ && last_family_.second <= family_worst_threshold_;
  if (family_learned && samples_to_family_threshold_ < 0) samples_to_family_threshold_ = samples_total();
  return family_learned;
}

void Session::set_family(std::vector<std::vector<control::TrajectoryPoint>> heldout, double median_threshold, double worst_threshold,
                         std::vector<FamilyMember> practice,
                         std::optional<TrackingGains> gains) {
  family_.clear();
  for (auto& m : heldout) {
    HeldOut f{std::move(m), {}, {}};
    const std::size_t n = std::min(f.points.size(), kFamilyStates);  // evenly spaced, the first included
    for (std::size_t k = 0; k < n; ++k) f.scored.push_back(f.points[k * f.points.size() / n]);
    for (const auto& p : f.scored) f.truth.push_back(plant_->inverse_dynamics(p.q, p.qd, p.qdd));
    family_.push_back(std::move(f));
  }
  family_threshold_ = median_threshold;
  family_worst_threshold_ = worst_threshold;
  practice_ = std::move(practice);
  truth_tracking_.clear();
  pid_tracking_.clear();
  twin_.reset();
  if (!gains) return;
  twin_ = make_plant(config_);
  tracking_gains_ = *gains;
  for (const auto& f : family_) {
    truth_tracking_.push_back(track(*twin_, f.points, config_.spec().dt, TrackingLaw::truth, *gains, nullptr));
    pid_tracking_.push_back(track(*twin_, f.points, config_.spec().dt, TrackingLaw::pid, *gains, nullptr));
  }
  tracking_true_ = median(truth_tracking_);
  tracking_pid_ = median(pid_tracking_);
}

std::string Session::family_tracking_csv() const {
  if (family_.empty() || !twin_) return {};
  const auto& m = family_.front().points;
  std::vector<Eigen::VectorXd> learned, truth, pid;
  const double dt = config_.spec().dt;
  track(*twin_, m, dt, TrackingLaw::learned, tracking_gains_, learner_.get(), &learned);
  track(*twin_, m, dt, TrackingLaw::truth, tracking_gains_, nullptr, &truth);
  track(*twin_, m, dt, TrackingLaw::pid, tracking_gains_, nullptr, &pid);
  const int n = plant_->dof();
  std::string out = "t";
  for (const char* what : {"q_desired", "q_learned", "q_true", "q_pid"})
    for (int j = 0; j < n; ++j) out.append(",").append(what).append(std::to_string(j));  // (not + on temporaries: a false -Wrestrict in GCC 12)
  out += "\n";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k + 1 < m.size(); ++k) {
    put(out, m[k + 1].t);
    const std::array<const std::vector<Eigen::VectorXd>*, 4> paths{nullptr, &learned, &truth, &pid};
    for (const auto* path : paths)
      for (int j = 0; j < n; ++j) {
        out += ",";
        put(out, !path ? m[k + 1].q[j] : k < path->size() ? (*path)[k][j] : nan);  // NaN past a divergence
      }
    out += "\n";
  }
  return out;
}

double Session::tracking_family() const {
  if (!twin_) return NAN;
  std::vector<double> v;
  for (const auto& f : family_) v.push_back(track(*twin_, f.points, config_.spec().dt, TrackingLaw::learned, tracking_gains_, learner_.get()));
  return median(v);
}

void Session::practise(int trial) {
  if (trial == practised_) return;
  practised_ = trial;
  const double error = practice_error();
  practice_error_ = learn::Nmse{};
  choose_seconds_ = member_seconds_ = 0;
  if (choose_) {
    const auto t0 = std::chrono::steady_clock::now();
    FamilyChoice seen;
    FamilyMember m = choose_(trial, *learner_, *plant_, error, seen, static_cast<bool>(on_choice_));
    member_seconds_ = seen.member_seconds;
    choose_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - member_seconds_;
    family_choices::append(choices_csv_, seen);
    if (on_choice_) on_choice_(seen);
    practised_point_ = std::move(m.u);
    practised_config_ = std::move(m.config);
    set_movement(std::move(m.movement), nmse_threshold_);
    return;
  }
  const auto k = static_cast<std::size_t>(trial - 1);
  if (k < practice_.size() && !practice_[k].movement.empty()) {
    practised_point_ = practice_[k].u;
    practised_config_ = practice_[k].config;
    set_movement(practice_[k].movement, nmse_threshold_);
  }
}

Session::Calibration Session::family_calibration() const {
  long pairs = 0, bounded = 0, within1 = 0, within2 = 0;
  for (const auto& f : family_) {
    for (std::size_t k = 0; k < f.scored.size(); ++k) {
      const auto& p = f.scored[k];
      const Prediction pred = predict(p.q, p.qd, p.qdd);
      for (Eigen::Index j = 0; j < pred.conf.size(); ++j) {
        ++pairs;
        if (!std::isfinite(pred.conf[j])) continue;
        ++bounded;
        const double e = std::abs(f.truth[k][j] - pred.tau[j]);
        within1 += e <= pred.conf[j];
        within2 += e <= 2 * pred.conf[j];
      }
    }
  }
  Calibration c;
  if (pairs > 0) c.bounded = static_cast<double>(bounded) / static_cast<double>(pairs);
  if (bounded > 0) c.within_1sigma = static_cast<double>(within1) / static_cast<double>(bounded), c.within_2sigma = static_cast<double>(within2) / static_cast<double>(bounded);
  return c;
}

std::pair<double, double> Session::nmse_family() const {
  std::vector<double> v;
  for (const auto& f : family_) v.push_back(nmse_on(f.scored, f.truth));
  if (v.empty()) return {NAN, NAN};
  return {median(v), *std::max_element(v.begin(), v.end())};  // NaN (a flat member) would be a defect: every member moves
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

Visited Session::score_visited() {
  steps_.flush();
  return experiment::score_visited(steps_.path(), *plant_, *learner_);
}

void Session::write_trials() const { io::write_atomically((std::filesystem::path(run_dir_) / "trials.csv").string(), trials_csv_text()); }

std::string Session::trials_csv_text() const {
  std::string out = "trial,reached,end,steps,controlled,exploring,initial,setpoints,tracking_rmse,nmse_task,theta,strategy\n";
  for (const auto& t : trials_) {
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
