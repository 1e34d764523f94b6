#include "alm/experiment/run.hpp"

#include "params.hpp"
#include "alm/experiment/manifest.hpp"
#include "alm/experiment/resolve.hpp"
#include "session.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

namespace alm::experiment {

namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;  // JSON has no NaN
}

nlohmann::ordered_json summary_of(Session& s, double wall_seconds) {
  nlohmann::ordered_json j;
  bool reached = false;
  for (const auto& t : s.trials()) reached |= t.reached;
  j["task"] = s.spec().task;
  j["strategy"] = s.spec().strategy;
  j["seed"] = s.spec().seed;
  j["reached_goal"] = reached;
  j["trials"] = s.trials().size();
  j["samples_total"] = s.samples_total();
  j["samples_initial"] = s.samples(Mode::initial);
  j["samples_controlled"] = s.samples(Mode::controlled);
  j["samples_exploration"] = s.samples(Mode::exploring);
  j["setpoints"] = s.setpoints();
  // the thesis's case for active exploration is compliance: high gains only where the model is
  // not trusted
  j["samples_high_gain"] = s.scorer().samples_high_gain();
  const Eigen::VectorXd& peak = s.scorer().peak_torque();
  j["peak_torque"] = std::vector<double>(peak.data(), peak.data() + peak.size());
  auto rfs = nlohmann::ordered_json::array();
  for (int k : s.learner().size()) rfs.push_back(k);
  j["n_rfs"] = rfs;
  const auto visited = s.score_visited();
  j["nmse_all"] = number(visited.nmse_all);
  j["nmse_controlled"] = number(visited.nmse_controlled);
  if (s.spec().task == "particle") j["exploration_in_x_-1_3"] = number(visited.exploring_in_region);
  // nMSE on the task's own states after every trial, the same states for every strategy: the
  // arm's desired movement; the particle's plan from the start to the goal.
  auto task = nlohmann::ordered_json::array();
  for (const auto& t : s.trials()) task.push_back(number(t.nmse_task));
  j["nmse_task"] = task;
  if (s.spec().task != "particle") {
    auto rmse = nlohmann::ordered_json::array();
    for (const auto& t : s.trials()) rmse.push_back(number(t.tracking_rmse));
    j["tracking_rmse"] = rmse;
    // the last tracked trial's, per joint (a random-flailing run's gathering trial has none)
    for (auto t = s.trials().rbegin(); t != s.trials().rend(); ++t) {
      if (t->tracking_rmse_joint.size() == 0) continue;
      j["tracking_rmse_per_joint"] =
          std::vector<double>(t->tracking_rmse_joint.data(), t->tracking_rmse_joint.data() + t->tracking_rmse_joint.size());
      break;
    }
    if (s.has_heldout()) {  // the model on a movement of the same family it never saw
      auto held = nlohmann::ordered_json::array();
      for (const auto& t : s.trials()) held.push_back(number(t.nmse_heldout));
      j["nmse_heldout"] = held;
    }
    auto curve = nlohmann::ordered_json::array();
    for (const auto& [n, e] : s.task_curve()) curve.push_back({n, number(e)});
    j["task_curve"] = curve;
    if (s.samples_to_threshold() >= 0)
      j["samples_to_threshold"] = s.samples_to_threshold();
    else
      j["samples_to_threshold"] = nullptr;
  }
  if (s.has_family()) {  // the model on K movements of the family it never practised
    auto median = nlohmann::ordered_json::array(), worst = nlohmann::ordered_json::array(), fc = nlohmann::ordered_json::array();
    for (const auto& t : s.trials()) median.push_back(number(t.nmse_family)), worst.push_back(number(t.nmse_family_worst));
    for (const auto& c : s.family_curve()) fc.push_back({static_cast<long>(c[0]), number(c[1]), number(c[2])});
    j["curriculum"] = s.spec().curriculum;
    j["family_threshold"] = s.spec().family.threshold;  // median and worst over the held-out movements
    j["family_worst_threshold"] = s.spec().family.worst_threshold;
    j["nmse_family"] = median;
    j["nmse_family_worst"] = worst;
    j["family_curve"] = fc;
    if (s.samples_to_family_threshold() >= 0)
      j["samples_to_family_threshold"] = s.samples_to_family_threshold();
    else
      j["samples_to_family_threshold"] = nullptr;
    if (s.tracks_family()) {  // the held-out movements followed with the learned model (after each trial), the true one and the PD alone
      auto tracking = nlohmann::ordered_json::array();
      for (const auto& t : s.trials()) tracking.push_back(number(t.tracking_family));  // null where not tracked
      j["tracking_family"] = tracking;
      j["tracking_family_true"] = number(s.tracking_family_true());
      j["tracking_family_pid"] = number(s.tracking_family_pid());
    }
    // the bound on movements never practised, with the final model
    const auto cal = s.family_calibration();
    j["coverage_family"] = {{"bounded", number(cal.bounded)}, {"1sigma", number(cal.within_1sigma)}, {"2sigma", number(cal.within_2sigma)}};
    // the family point each trial practised (empty: the configured movement)
    auto points = nlohmann::ordered_json::array();
    for (const auto& t : s.trials()) points.push_back(t.family_point);
    j["family_points"] = points;
    // wall time (not a result: it varies from run to run): choosing each trial's movement, and the trial's own steps
    auto choose = nlohmann::ordered_json::array(), member = nlohmann::ordered_json::array(), trial = nlohmann::ordered_json::array();
    for (const auto& t : s.trials()) choose.push_back(t.choose_seconds), member.push_back(t.member_seconds), trial.push_back(number(t.trial_seconds));
    j["choose_seconds"] = choose;
    j["member_seconds"] = member;
    j["trial_seconds"] = trial;
  }
  // How the bound held where the controller trusted it: the fraction of (step, joint)
  // pairs whose true error lies within 1 and 2 sigma, and of steps with an error above theta.
  const auto& c = s.scorer().trusted_calibration();
  const auto frac = [](long a, long b) { return b > 0 ? number(static_cast<double>(a) / static_cast<double>(b)) : nullptr; };
  j["trusted_steps"] = c.steps;
  j["coverage_trusted"] = {{"1sigma", frac(c.within_1sigma, c.pairs)}, {"2sigma", frac(c.within_2sigma, c.pairs)}};
  j["false_trust"] = frac(c.over_theta, c.steps);
  j["rejected_updates"] = s.learner().diagnostics().rejected_updates;
  auto ends = nlohmann::ordered_json::array();
  for (const auto& t : s.trials()) ends.push_back(t.end);
  j["trial_ends"] = ends;
  const Eigen::VectorXd q = s.plant().q(), qd = s.plant().qd();
  j["final_q"] = std::vector<double>(q.data(), q.data() + q.size());
  j["final_qd"] = std::vector<double>(qd.data(), qd.data() + qd.size());
  j["wall_seconds"] = wall_seconds;
  const double simulated = static_cast<double>(s.samples_total()) * s.spec().dt;
  j["simulated_seconds"] = simulated;
  j["x_realtime"] = wall_seconds > 0 ? number(simulated / wall_seconds) : nullptr;
  j["complete"] = true;
  return j;
}

}  // namespace

namespace {

// What a run (and a sweep, beside its runs) writes: a directory holding only these may be replaced.
bool written_by_runs(const std::string& name) {
  static const char* exact[] = {"config.toml", "steps.csv", "trials.csv", "summary.json", "INCOMPLETE", "slurm.json", "family_tracking.csv", "family_choices.csv", "visited.csv", "visited.csv.gz", "trusted.csv.gz", "learning.csv.gz", "manifest.json"};
  for (const char* e : exact)
    if (name == e) return true;
  auto ends = [&](const std::string& s) { return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0; };
  if (const auto t = name.find(".tmp."); t != std::string::npos && t > 0) return written_by_runs(name.substr(0, t));  // a write cut short
  for (const auto& ext : learn::model_extensions())  // the final model, and the viewer's saved ones (model-T.EXT)
    if (name == "model." + ext || (name.rfind("model-", 0) == 0 && ends("." + ext))) return true;
  return name.rfind("screenshot-", 0) == 0 && ends(".png");
}

}  // namespace

std::string model_file(const std::string& run_dir) {
  for (const auto& ext : learn::model_extensions())
    if (const fs::path f = fs::path(run_dir) / ("model." + ext); fs::exists(f)) return f.string();
  return {};
}

namespace {

std::string first_foreign(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || !written_by_runs(name)) return name;
  }
  return "";
}

}  // namespace

bool is_run_directory(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  if (fs::is_empty(dir, ec)) return true;
  // a run writes INCOMPLETE first and config.toml next: a run stopped between them (a full disk)
  // has only the first
  return (fs::exists(fs::path(dir) / "config.toml") || fs::exists(fs::path(dir) / "INCOMPLETE")) && first_foreign(dir).empty();
}

void clear_run_directory(const std::string& dir) {
  if (!fs::exists(dir)) return;
  if (!is_run_directory(dir)) {
    const std::string foreign = fs::is_directory(dir) ? first_foreign(dir) : "";
    throw std::runtime_error(dir + ": not replaced: it is not a run directory (" +
                             (fs::is_directory(dir)
                                  ? (foreign.empty() ? "no config.toml and no INCOMPLETE" : "it holds '" + foreign + "', which no run writes")
                                  : "not a directory") +
                             ")");
  }
  // What makes it a run directory goes last, INCOMPLETE the very last, so that a clearing cut short
  // (a SIGKILL of the sweep, a full disk) leaves one at every moment, which the next --resume
  // clears again; removed in the directory's order, a cut could leave steps.csv alone, which no
  // sweep would then touch.
  std::vector<fs::path> rest;
  for (const auto& e : fs::directory_iterator(dir))
    if (const std::string name = e.path().filename().string(); name != "config.toml" && name != "INCOMPLETE") rest.push_back(e.path());
  for (const auto& p : rest) fs::remove(p);
  fs::remove(fs::path(dir) / "config.toml");
  fs::remove(fs::path(dir) / "INCOMPLETE");
}

std::string free_run_directory(const std::string& base) {
  auto taken = [](const std::string& d) {
    std::error_code ec;
    return fs::exists(d, ec) && !(fs::is_directory(d, ec) && fs::is_empty(d, ec));
  };
  if (!taken(base)) return base;
  for (int k = 2;; ++k) {
    const std::string d = base + "-" + std::to_string(k);
    if (!taken(d)) return d;
  }
}

namespace {

// output.model_format for this learner: as set, or, left at its default ("alm", LWPR's own), the
// learner's own format. Throws ConfigError naming the key if the learner does not write it.
std::string model_format(const Config& config, const learn::Learner& learner) {
  const std::string& format = config.spec().model_format;
  std::string formats;
  for (const auto& f : learner.formats()) {
    if (f.first == format) return format;
    formats += (formats.empty() ? "" : ", ") + f.first;
  }
  if (config.origin("output.model_format") == "default") return learner.formats().front().first;
  throw ConfigError(config.key_at("output.model_format") + ": " + learner.kind() + " writes " + formats);
}

}  // namespace

RunResult run(const Config& given, const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything that can be checked is checked before the run directory is touched: resolve()
  // derives what the configuration leaves to the model and the task, and checks the movement
  // and the feedback laws.
  Resolved resolved = resolve(given, o.explorer, o.curriculum);
  const Config& config = resolved.config;
  (void)model_format(config, *resolved.learner);  // the learner writes the format asked for
  const std::string task = config.spec().task;
  std::vector<control::TrajectoryPoint> movement = std::move(resolved.movement), heldout = std::move(resolved.heldout);
  if (o.warn)
    for (const auto& w : resolved.warnings) o.warn(w);
  if (o.out_dir.empty()) throw std::runtime_error("run: no output directory");
  const fs::path dir(o.out_dir);
  if (fs::exists(dir) && !fs::is_directory(dir)) throw std::runtime_error(o.out_dir + ": exists and is not a directory");
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    if (!o.replace) throw std::runtime_error(o.out_dir + ": exists and is not empty (choose another --out, or --force to replace it)");
    clear_run_directory(o.out_dir);
  }
  fs::create_directories(dir);
  if (o.progress) o.progress("run: into " + o.out_dir);
  auto file = [&](const char* name) { return (dir / name).string(); };
  io::write_atomically(file("INCOMPLETE"), "running\n");
  io::write_atomically(file("config.toml"), config.to_toml());
  if (!o.placement.is_null()) io::write_atomically(file("slurm.json"), o.placement.dump(2) + "\n");

  // INCOMPLETE says why the run stopped whenever the process can still say it.
  auto incomplete = [&](const std::string& why) noexcept {
    try {
      io::write_atomically(file("INCOMPLETE"), why + "\n");
    } catch (...) {  // the disk is gone too: nothing more to say
    }
  };
  std::optional<Session> session;
  try {
    session.emplace(config, std::move(resolved.plant), std::move(resolved.learner), std::move(resolved.explorer),
                    SessionHooks{o.stop, o.on_step, o.progress, o.between_trials, o.on_choice}, dir.string());
  } catch (const std::exception& e) {
    incomplete(std::string("failed: ") + e.what());
    throw;
  }
  Session& s = *session;
  if (task == "arm") {
    s.set_movement(std::move(movement), config.spec().arm.nmse_threshold, std::move(resolved.movement_truth));
    if (!heldout.empty()) s.set_heldout(std::move(heldout), std::move(resolved.heldout_truth));
  }
  if (!resolved.family_heldout.empty()) {  // the arm's held-out movements are tracked on a twin too
    const Spec& sp = config.spec();
    std::optional<TrackingGains> gains;
    if (task == "arm")
      gains = TrackingGains{control::PidGains::pd(s.dof(), sp.arm.kp, sp.arm.kd),
                            control::PidGains::pd(s.dof(), sp.explore.completion.kp, sp.explore.completion.kd)};
    s.set_family(std::move(resolved.family_heldout), sp.family.threshold, sp.family.worst_threshold, std::move(resolved.practice), gains);
  }
  if (resolved.choose) s.set_chooser(std::move(resolved.choose));
  bool interrupted = false;
  auto write_records = [&] {
    s.finish_steps();
    s.write_trials();
    const std::string format = model_format(config, s.learner());
    for (const auto& [name, extension] : s.learner().formats())
      if (name == format) {
        const std::string path = file(("model." + extension).c_str());
        s.learner().save(path, format);
        if (config.spec().compress_model) io::compress_file(path);  // its name kept: ALM reads either
      }
    if (s.tracks_family()) io::write_atomically(file("family_tracking.csv"), s.family_tracking_csv());  // for alm plot
    if (!s.family_choices_csv().empty()) io::write_atomically(file("family_choices.csv"), s.family_choices_csv());
  };
  try {
    try {
      if (task == "particle")
        run_particle(s);
      else
        run_arm(s);
    } catch (const Session::Interrupted&) {
      interrupted = true;
    }
    write_records();
  } catch (const std::exception& e) {
    // what was recorded is kept (steps.csv has all but what failed to be written)
    try {
      write_records();
    } catch (...) {
    }
    incomplete(std::string("failed: ") + e.what());
    throw;
  }
  RunResult r;
  if (interrupted) {
    incomplete("interrupted after " + std::to_string(s.samples_total()) + " samples");
    r.complete = false;
    return r;
  }
  try {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.summary = summary_of(s, wall);
    io::write_atomically(file("summary.json"), r.summary.dump(2) + "\n");
    write_manifest(dir.string());  // last: the run's files as they are, verifiable from now on
  } catch (const std::exception& e) {
    incomplete(std::string("failed: ") + e.what());
    throw;
  }
  r.complete = true;
  fs::remove(file("INCOMPLETE"));
  return r;
}

}  // namespace alm::experiment
