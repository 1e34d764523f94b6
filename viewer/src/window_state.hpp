// What the live window's pieces share: the run's records as the window sees them (Shared, fed by
// observe() on the run's thread), the scene (the viewer's own plant, the movement, MuJoCo's
// renderer) and the panel helpers. Private to the viewer.
#pragma once

#include "plot.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/experiment/resolve.hpp>
#include <alm/experiment/run.hpp>
#include <alm/learn/learner.hpp>
#include <alm/sim/plant.hpp>
#include <alm/sim/two_link_arm.hpp>

#include <imgui.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace alm::viewer {

using Clock = std::chrono::steady_clock;

// Mode colours, shared by every panel and the legend.
constexpr ImU32 kInitial = IM_COL32(120, 120, 120, 255);
constexpr ImU32 kControlled = IM_COL32(40, 110, 220, 255);
constexpr ImU32 kExploring = IM_COL32(230, 90, 30, 255);
inline ImU32 mode_colour(char m) { return m == 'i' ? kInitial : m == 'c' ? kControlled : kExploring; }

// What the window knows of the run: copies of the records, a model snapshot, and the controls
// the run's thread obeys. Guarded by `m`.
struct Shared {
  std::mutex m;
  std::condition_variable cv;
  int dof = 1;
  // The recorded steps as rows (q etc. flattened, dof per row). A long run keeps a bounded
  // history: at most kRows rows, the last steps of the current trial (up to kRecent) every one,
  // the steps before them thinned evenly to those whose sample number is a multiple of `stride`
  // (doubled whenever the rows reach kRows), so that the panels show the whole run at constant
  // memory and cost per frame; the full record is steps.csv.
  std::vector<double> time, q, qd, qdd, tau, tau_pred, conf, tau_before;
  std::vector<char> mode;
  std::vector<int> trial, rfs;
  std::vector<long> sample;                ///< each row's sample number (0 for the run's first step)
  std::vector<std::array<long, 3>> count;  ///< samples by mode (initial, controlled, exploring) up to each row's, inclusive
  long samples = 0;                        ///< steps observed, every one
  long stride = 1;
  static constexpr std::size_t kRows = std::size_t{1} << 17, kRecent = std::size_t{1} << 15;
  std::unique_ptr<learn::Learner> model;  ///< a snapshot of the run's learner
  Clock::time_point last_snapshot{};
  bool paused = false;
  int step_requests = 0;
  double speed = 1.0;
  bool finished = false, complete = false;
  std::string error;
  // screenshot handshake: the run waits at `after` until the window has drawn it
  bool shot_pending = false, shot_done = false;
  std::atomic<bool> stop{false};
  // controls that act between trials, and requests the window serves after drawing
  std::vector<std::string> pending;  ///< overrides for the next trial (theta, strategy)
  float theta = 0;
  int strategy = 0;
  bool save_screenshot = false, save_model = false, restart = false;
  bool density = false;  ///< explored space as a density instead of points
  std::string message;
  /// an adaptive curriculum's choices by the trial they chose for (previews thinned to ~64 states)
  std::map<int, experiment::FamilyChoice> choices;
  std::string replay_of;  ///< a replay (alm view RUN_DIR): the run directory; empty for a live run
  long shown = -1;        ///< a replay scrubbed back: the panels show the first `shown` steps (-1: all)
  /// How many of the rows the panels show (a replay scrubbed back: those of the first `shown` samples).
  std::size_t visible() const {
    return shown < 0 ? time.size() : static_cast<std::size_t>(std::lower_bound(sample.begin(), sample.end(), shown) - sample.begin());
  }
  /// The samples up to the last row shown.
  long samples_shown(std::size_t rows) const { return rows ? sample[rows - 1] + 1 : 0; }
  /// The choice of the trial the last shown step belongs to (a replay scrubbed back shows that
  /// trial's), or of the latest trial before it that had one; trial 0: none.
  const experiment::FamilyChoice& shown_choice() const;
};

/// Appends one step's record to the rows, then keeps them within Shared::kRows (keep_bounded);
/// the caller holds s.m.
void record(Shared& s, const experiment::StepRecord& r);
void keep_bounded(Shared& s);

/// Copies one step's record into the window's state; on the run's thread. Blocks while the
/// window is paused, paces the run to real time times the speed, and waits at the screenshot's
/// time until the window has drawn it.
void observe(Shared& s, const experiment::StepRecord& r, double after, bool want_shot, Clock::time_point start);

/// Copies an adaptive curriculum's choice into the window's state; on the run's thread.
void observe_choice(Shared& s, const experiment::FamilyChoice& choice);
/// The colour of a candidate of score `score` among `scores` (pale: the least preferred, dark
/// violet: the most) and of the one chosen.
ImU32 candidate_colour(const std::vector<double>& scores, double score);
constexpr ImU32 kChosen = IM_COL32(230, 0, 190, 255);

class MujocoView;

/// A family's held-out movements as the window scores them: about 100 states of each, the true
/// torques there, and each one's nMSE with the model snapshot (refreshed twice a second).
struct FamilyView {
  std::vector<std::vector<control::TrajectoryPoint>> members;
  std::vector<std::vector<Eigen::VectorXd>> truth;
  std::vector<double> nmse;
  double threshold = 0, worst_threshold = 0;
  Clock::time_point scored{};
};

struct Scene {
  const experiment::Config& config;
  std::unique_ptr<sim::Plant> truth;  // the viewer's own plant, for the true inverse dynamics
  bool particle;
  sim::ArmParams arm;
  std::vector<control::TrajectoryPoint> movement;
  std::unique_ptr<MujocoView> mujoco;  ///< MJCF plants: MuJoCo's renderer (made once there is a GL context)
  FamilyView family;                   ///< empty without a [family]
};

/// Takes the held-out movements of a family (resolve()'s) into the scene.
void set_family(Scene& sc, const std::vector<std::vector<control::TrajectoryPoint>>& heldout);
/// Each held-out member's nMSE with the model snapshot, at most twice a second; green where it
/// is learned (at most the family's threshold), orange up to the worst's, red beyond.
void score_family(Shared& s, Scene& sc);
ImU32 family_colour(const FamilyView& f, double nmse);
/// A state of a movement as a panel plots it (the arm: q1 against q2; the particle: x against xdot).
using StateProjection = std::function<std::pair<double, double>(const control::TrajectoryPoint&)>;
/// Into a panel of visited states: the choice's candidates by their score, the family's held-out
/// movements by their nMSE, then the candidate chosen on top; and their legend.
void draw_family_paths(Plot& p, const FamilyView& fam, const experiment::FamilyChoice& choice, const StateProjection& at);
void family_legend(Plot& p, const FamilyView& fam, const experiment::FamilyChoice& choice);

/// One of the four fixed panels: quadrant 0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right.
void begin_panel(const char* title, int quadrant, float w, float h, ImGuiWindowFlags extra = 0);
void mode_legend(Plot& p);

/// The panels of each task, and the run's status and controls.
void draw_particle(Shared& s, Scene& sc, float w, float h);
void draw_arm(Shared& s, Scene& sc, float w, float h);
void draw_status(Shared& s, Scene& sc, float w, float h, double fps, double sim_rate);

/// The window's back buffer as a PNG file (crash-safe).
void write_png(const std::string& path, int w, int h);

}  // namespace alm::viewer
