#include "alm/viewer/view.hpp"

#include "plot.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/experiment/run.hpp>
#include <alm/explore/explorer.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/sim/mujoco_plant.hpp>
#include <alm/sim/particle.hpp>
#include <alm/sim/two_link_arm.hpp>

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb_image_write.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace alm::viewer {

namespace {

using Clock = std::chrono::steady_clock;

// Mode colours, shared by every panel and the legend.
constexpr ImU32 kInitial = IM_COL32(120, 120, 120, 255);
constexpr ImU32 kControlled = IM_COL32(40, 110, 220, 255);
constexpr ImU32 kExploring = IM_COL32(230, 90, 30, 255);
ImU32 mode_colour(char m) { return m == 'i' ? kInitial : m == 'c' ? kControlled : kExploring; }

// What the window knows of the run: copies of the records, a model snapshot, and the controls
// the run's thread obeys. Guarded by `m`.
struct Shared {
  std::mutex m;
  std::condition_variable cv;
  int dof = 1;
  std::vector<double> time, q, qd, qdd, tau, tau_pred, conf, tau_before;  // per step; q etc. flattened (dof)
  std::vector<char> mode;
  std::vector<int> trial, rfs;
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
};

void observe(Shared& s, const experiment::StepRecord& r, double after, bool want_shot, Clock::time_point start) {
  std::unique_lock lock(s.m);
  s.dof = static_cast<int>(r.q.size());
  s.time.push_back(r.time);
  for (int i = 0; i < s.dof; ++i) {
    s.q.push_back(r.q[i]);
    s.qd.push_back(r.qd[i]);
    s.qdd.push_back(r.qdd_observed[i]);
    s.tau.push_back(r.tau[i]);
    s.tau_pred.push_back(r.tau_predicted[i]);
    s.conf.push_back(r.conf[i]);
    s.tau_before.push_back(r.tau_before[i]);
  }
  s.mode.push_back(r.mode[0]);
  s.trial.push_back(r.trial);
  s.rfs.push_back(r.rfs);
  const auto now = Clock::now();
  if (!s.model || now - s.last_snapshot > std::chrono::milliseconds(100)) {
    s.model = r.model->clone();
    s.last_snapshot = now;
  }
  if (want_shot && !s.shot_done && r.time >= after) {
    s.model = r.model->clone();
    s.shot_pending = true;
    s.cv.wait(lock, [&] { return s.shot_done || s.stop.load(); });
    return;
  }
  s.cv.wait(lock, [&] { return !s.paused || s.step_requests > 0 || s.stop.load(); });
  if (s.step_requests > 0) --s.step_requests;
  if (s.speed > 0) {  // real time times speed
    const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(r.time / s.speed));
    lock.unlock();
    std::this_thread::sleep_until(due);
  }
}

// MuJoCo's own renderer for MJCF plants: the viewer's copy of the model with its own data, set to
// the latest recorded state and drawn into the arm panel before ImGui draws over it.
class MujocoView {
 public:
  explicit MujocoView(const mjModel* m) : m_(m), d_(mj_makeData(m)) {
    mjv_defaultCamera(&cam_);
    mjv_defaultOption(&opt_);
    mjv_defaultScene(&scn_);
    mjr_defaultContext(&con_);
    mjv_makeScene(m_, &scn_, 2000);
    // software rendering (Mesa llvmpipe under Xvfb) is slow: no shadows, reflections or skybox
    scn_.flags[mjRND_SHADOW] = 0;
    scn_.flags[mjRND_REFLECTION] = 0;
    scn_.flags[mjRND_SKYBOX] = 0;
    mjr_makeContext(m_, &con_, mjFONTSCALE_100);
    cam_.type = mjCAMERA_FREE;
    cam_.lookat[0] = 0.0, cam_.lookat[1] = 0.0, cam_.lookat[2] = 0.0;
    cam_.distance = 2.6;
    cam_.azimuth = 90;  // looking along +y at the x-z plane of the arm
    cam_.elevation = 0;
  }
  ~MujocoView() {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    mj_deleteData(d_);
  }
  MujocoView(const MujocoView&) = delete;
  MujocoView& operator=(const MujocoView&) = delete;

  void render(const double* q, int nq_given, int x, int y, int w, int h) {
    for (int i = 0; i < m_->nq && i < nq_given; ++i) d_->qpos[i] = q[i];
    mj_forward(m_, d_);
    mjv_updateScene(m_, d_, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
    mjr_render(mjrRect{x, y, w, h}, &scn_, &con_);
  }

 private:
  const mjModel* m_;
  mjData* d_;
  mjvCamera cam_;
  mjvOption opt_;
  mjvScene scn_;
  mjrContext con_;
};

// One of the four fixed panels: quadrant 0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right.
void begin_panel(const char* title, int quadrant, float w, float h, ImGuiWindowFlags extra = 0) {
  ImGui::SetNextWindowPos(ImVec2(quadrant % 2 ? w * 0.5f : 0.0f, quadrant / 2 ? h * 0.5f : 0.0f));
  ImGui::SetNextWindowSize(ImVec2(w * 0.5f, h * 0.5f));
  ImGui::Begin(title, nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | extra);
}

void mode_legend(Plot& p) {
  p.legend("initial cloud", kInitial);
  p.legend("controlled", kControlled);
  p.legend("exploring", kExploring);
}

struct Scene {
  const experiment::Config& config;
  std::unique_ptr<sim::Plant> truth;  // the viewer's own plant, for the true inverse dynamics
  bool particle;
  sim::ArmParams arm;
  std::vector<control::TrajectoryPoint> movement;
  std::unique_ptr<MujocoView> mujoco;  ///< MJCF plants: MuJoCo's renderer (made once there is a GL context)
};

void draw_particle(Shared& s, Scene& sc, float w, float h) {
  const std::size_t n = s.time.size();
  const double theta = sc.config.number("theta");
  begin_panel("Particle on the surface", 0, w, h);
  {
    std::vector<double> xs, fs;
    for (double x = -8; x <= 8; x += 0.05) {
      xs.push_back(x);
      fs.push_back(dynamic_cast<const sim::Particle&>(*sc.truth).surface().height(x));
    }
    Plot p("surface f(x) (eq. 4.7), the particle, the goal and the setpoint", "x (m)", "f (m)", Range{-8, 8}, Range::of(fs, 0.15));
    p.line(xs, fs, IM_COL32(60, 60, 60, 255));
    const double gx = sc.config.number("goal.x");
    p.marker(gx, dynamic_cast<const sim::Particle&>(*sc.truth).surface().height(gx), IM_COL32(30, 160, 60, 255), 8);
    if (n) {
      const double x = s.q[n - 1];
      const auto& surf = dynamic_cast<const sim::Particle&>(*sc.truth).surface();
      p.point(x, surf.height(x), mode_colour(s.mode[n - 1]), 8);
      if (s.mode[n - 1] == 'e') p.vline(x, kExploring);
    }
    p.legend("goal", IM_COL32(30, 160, 60, 255));
    p.legend("particle (colour: mode)", kControlled);
  }
  ImGui::End();

  begin_panel("Explored space", 1, w, h);
  {
    // (x, xdot) above, (x, xddot) below; exploring samples drawn last, so that clouds around a
    // setpoint (which all start from it) stay visible on top of the path
    const std::size_t stride = std::max<std::size_t>(1, n / 6000);
    const float half = ImGui::GetContentRegionAvail().y / 2 - 4;
    for (int panel = 0; panel < 2; ++panel) {
      const std::vector<double>& ys = panel == 0 ? s.qd : s.qdd;
      const char* title = s.density
                              ? (panel == 0 ? "density of visited (x, xdot) (thesis Figs. 5.1a, 5.5)" : "density of visited (x, observed xddot)")
                              : (panel == 0 ? "visited (x, xdot) by mode (thesis Fig. 5.1a)" : "visited (x, observed xddot) by mode");
      Plot p(title, "x (m)", panel == 0 ? "xdot (m/s)" : "xddot (m/s^2)", Range{-8, 8}, Range::of(ys), half);
      if (s.density) {
        p.density(s.q, ys, 1);
        p.legend("samples per cell (log shade)", IM_COL32(60, 60, 60, 255));
        continue;
      }
      for (char pass : {'i', 'c', 'e'})
        for (std::size_t i = 0; i < n; i += (pass == 'e' ? 1 : stride))
          if (s.mode[i] == pass) p.point(s.q[i], ys[i], mode_colour(pass), pass == 'e' ? 2.2f : 1.6f);
      mode_legend(p);
    }
  }
  ImGui::End();

  begin_panel("Learned model and confidence", 2, w, h);
  {
    std::vector<double> xs, truth, y, lo, hi, lo_t, hi_t;
    for (double x = -8; x <= 8; x += 0.05) {
      xs.push_back(x);
      truth.push_back(sc.truth->inverse_dynamics(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1))[0]);
      if (s.model) {
        const auto pr = s.model->predict(Eigen::Vector3d(x, 0, 0));
        const bool finite = std::isfinite(pr.conf[0]);
        y.push_back(finite ? pr.y[0] : NAN);
        lo.push_back(finite ? pr.y[0] - pr.conf[0] : NAN);
        hi.push_back(finite ? pr.y[0] + pr.conf[0] : NAN);
      }
    }
    Range yr = Range::of(truth, 0.3);
    Plot p("g(x, xdot = 0, xddot = 0): learned +- sigma (the model's bound) and true (Figs. 5.2, 5.3a)", "x (m)", "u (N)", Range{-8, 8}, yr);
    if (s.model) {
      // the band is drawn green where sigma < theta (trusted) and orange where it is not
      std::vector<double> trusted_lo(lo.size(), NAN), trusted_hi(hi.size(), NAN);
      for (std::size_t i = 0; i < lo.size(); ++i)
        if (hi[i] - lo[i] < 2 * theta) trusted_lo[i] = lo[i], trusted_hi[i] = hi[i];
      p.band(xs, lo, hi, IM_COL32(230, 90, 30, 70));
      p.band(xs, trusted_lo, trusted_hi, IM_COL32(40, 170, 80, 90));
      p.line(xs, y, kControlled);
    }
    p.line(xs, truth, IM_COL32(20, 20, 20, 255), 1.5f);
    p.legend("learned g", kControlled);
    p.legend("+- sigma, sigma < theta", IM_COL32(40, 170, 80, 160));
    p.legend("+- sigma, sigma >= theta", IM_COL32(230, 90, 30, 160));
    p.legend("true g (eq. 5.1)", IM_COL32(20, 20, 20, 255));
  }
  ImGui::End();
}

void draw_arm(Shared& s, Scene& sc, float w, float h) {
  const std::size_t n = s.time.size();
  const int d = s.dof;
  sim::TwoLinkArm arm(sc.arm);
  if (sc.mujoco) {
    // MuJoCo draws the arm itself in this panel (see view()); only a caption here
    begin_panel("Arm (MuJoCo's renderer)", 0, w, h, ImGuiWindowFlags_NoBackground);
    ImGui::Text("the MJCF model at the last recorded state, seen along +y; the desired movement is in the joint-space panel");
    ImGui::End();
  } else {
    begin_panel("Arm", 0, w, h);
    {
      const double reach = sc.arm.l1 + sc.arm.l2 + 0.1;
      Plot p("the arm, the desired hand path (grey) and the hand's path by mode", "x (m)", "z (m)", Range{-reach, reach}, Range{-reach, reach});
      std::vector<double> hx, hz;
      for (const auto& t : sc.movement) {
        const auto hand = arm.hand(t.q);
        hx.push_back(hand[0]);
        hz.push_back(hand[1]);
      }
      p.line(hx, hz, IM_COL32(150, 150, 150, 255), 3);
      const int current = n ? s.trial[n - 1] : 0;
      for (std::size_t i = 0; i < n; i += 5) {
        if (s.trial[i] != current) continue;
        const auto hand = arm.hand(Eigen::Vector2d(s.q[i * d], s.q[i * d + 1]));
        p.point(hand[0], hand[1], mode_colour(s.mode[i]), 1.5f);
      }
      if (n) {
        const Eigen::Vector2d q(s.q[(n - 1) * d], s.q[(n - 1) * d + 1]);
        const auto e = arm.elbow(q), hand = arm.hand(q);
        p.draw_list()->AddLine(p.at(0, 0), p.at(e[0], e[1]), IM_COL32(60, 60, 80, 255), 8);
        p.draw_list()->AddLine(p.at(e[0], e[1]), p.at(hand[0], hand[1]), IM_COL32(60, 60, 80, 255), 8);
        p.point(0, 0, IM_COL32(0, 0, 0, 255), 6);
        p.point(e[0], e[1], IM_COL32(0, 0, 0, 255), 5);
      }
      p.legend("desired path", IM_COL32(150, 150, 150, 255));
      p.legend("controlled (model + low-gain PID)", kControlled);
      p.legend("exploring (PID completion / flailing)", kExploring);
    }
    ImGui::End();
  }

  begin_panel("Explored space", 1, w, h);
  {
    // the first two joints' angles (one joint: its angle and velocity)
    const bool two = sc.truth->dof() >= 2;
    Plot p("visited joint states by mode", "q1 (rad)", two ? "q2 (rad)" : "q1dot (rad/s)", Range{-M_PI, M_PI},
           two ? Range{-M_PI, M_PI} : Range{-10, 10});
    std::vector<double> dx, dz;
    for (const auto& t : sc.movement) dx.push_back(t.q[0]), dz.push_back(two ? t.q[1] : t.qd[0]);
    const std::size_t stride = std::max<std::size_t>(1, n / 6000);
    for (std::size_t i = 0; i < n; i += stride) p.point(s.q[i * d], two ? s.q[i * d + 1] : s.qd[i * d], mode_colour(s.mode[i]), 1.8f);
    p.line(dx, dz, IM_COL32(20, 20, 20, 255), 2);
    p.legend("desired movement", IM_COL32(20, 20, 20, 255));
    mode_legend(p);
  }
  ImGui::End();

  begin_panel("Torques along the movement", 2, w, h);
  const int shown = std::min(sc.truth->dof(), 4);                                // the first four joints
  const std::size_t every = std::max<std::size_t>(1, sc.movement.size() / 400);  // about 400 points a curve
  for (int j = 0; j < shown; ++j) {
    std::vector<double> ts, truth, y, lo, hi;
    for (std::size_t k = 0; k < sc.movement.size(); k += every) {
      const auto& t = sc.movement[k];
      ts.push_back(t.t);
      truth.push_back(sc.truth->inverse_dynamics(t.q, t.qd, t.qdd)[j]);
      if (s.model) {
        Eigen::VectorXd x(3 * t.q.size());
        x << t.q, t.qd, t.qdd;
        const auto pr = s.model->predict(x);
        const bool finite = std::isfinite(pr.conf[j]);
        y.push_back(finite ? pr.y[j] : NAN);  // no trusted field: no prediction
        lo.push_back(finite ? pr.y[j] - pr.conf[j] : NAN);
        hi.push_back(finite ? pr.y[j] + pr.conf[j] : NAN);
      }
    }
    char title[96];
    std::snprintf(title, sizeof title, "joint %d: learned tau +- sigma and the true tau on the desired movement", j + 1);
    Plot p(title, "t (s)", "tau (N m)", Range::of(ts, 0), Range::of(truth, 0.4),
           ImGui::GetContentRegionAvail().y / static_cast<float>(shown - j) - 4);
    if (s.model) {
      p.band(ts, lo, hi, IM_COL32(230, 90, 30, 70));
      p.line(ts, y, kControlled);
    }
    p.line(ts, truth, IM_COL32(20, 20, 20, 255), 1.5f);
    // the torque applied so far in the current trial, against the movement's clock
    if (n) {
      const int current = s.trial[n - 1];
      std::size_t first = n;
      while (first > 0 && s.trial[first - 1] == current && s.mode[first - 1] != 'i') --first;
      std::vector<double> at, applied;
      for (std::size_t i = first; i < n; i += 3) {
        at.push_back(static_cast<double>(i - first) * sc.config.number("dt"));
        applied.push_back(s.tau[i * d + j]);
      }
      p.line(at, applied, IM_COL32(40, 160, 70, 255), 1.0f);
    }
    p.legend("learned", kControlled);
    p.legend("applied (this trial)", IM_COL32(40, 160, 70, 255));
    p.legend("+- sigma", IM_COL32(230, 90, 30, 160));
    p.legend(sc.mujoco ? "true (mj_inverse)" : "true (closed form)", IM_COL32(20, 20, 20, 255));
  }
  ImGui::End();
}

void draw_status(Shared& s, Scene& sc, float w, float h, double fps, double sim_rate) {
  const std::size_t n = s.time.size();
  begin_panel("Run", 3, w, h);
  ImGui::Text("%s, strategy %s, theta %.3g, seed %lld", sc.config.text("task").c_str(), sc.config.text("strategy").c_str(), sc.config.number("theta"),
              static_cast<long long>(sc.config.integer("seed")));
  long counts[3] = {0, 0, 0};
  for (char m : s.mode) ++counts[m == 'i' ? 0 : m == 'c' ? 1 : 2];
  ImGui::Text("t = %.2f s   trial %d   samples %zu (initial %ld, controlled %ld, exploring %ld)   fields %d", n ? s.time[n - 1] : 0.0,
              n ? s.trial[n - 1] : 0, n, counts[0], counts[1], counts[2], n ? s.rfs[n - 1] : 0);
  if (sim_rate > 0) ImGui::Text("%.0f frames/s, %.0f steps/s simulated", fps, sim_rate);
  if (s.finished)
    ImGui::Text("%s", s.complete ? "run finished: the run directory is written" : "run stopped: the run directory is marked INCOMPLETE");
  if (!s.error.empty()) ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "error: %s", s.error.c_str());
  if (ImGui::Button(s.paused ? "Run" : "Pause")) s.paused = !s.paused;
  ImGui::SameLine();
  if (ImGui::Button("Step")) ++s.step_requests;
  ImGui::SameLine();
  float speed = static_cast<float>(s.speed);
  ImGui::SetNextItemWidth(220);
  if (ImGui::SliderFloat("speed (x real time, 0 = fastest)", &speed, 0.0f, 100.0f, "%.1f", ImGuiSliderFlags_Logarithmic)) s.speed = speed;
  // theta and the strategy apply from the next trial (recorded in trials.csv)
  const auto& strategies = explore::switchable_strategies(sc.particle ? explore::TaskKind::reach : explore::TaskKind::track);
  std::vector<const char*> items;
  for (const auto& name : strategies) items.push_back(name.c_str());
  ImGui::SetNextItemWidth(160);
  if (ImGui::SliderFloat("theta", &s.theta, 0.05f, 10.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) {
    s.pending.push_back("theta=" + std::to_string(s.theta));
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(160);
  if (ImGui::Combo("strategy (next trial)", &s.strategy, items.data(), static_cast<int>(items.size())) && s.strategy >= 0) {
    s.pending.push_back("strategy=" + strategies[static_cast<std::size_t>(s.strategy)]);
  }
  ImGui::SameLine();
  ImGui::Checkbox("density", &s.density);
  if (ImGui::Button("Save screenshot")) s.save_screenshot = true;
  ImGui::SameLine();
  if (ImGui::Button("Save model")) s.save_model = true;
  ImGui::SameLine();
  if (ImGui::Button("Restart with a new seed")) s.restart = true;
  if (!s.message.empty()) {
    ImGui::SameLine();
    ImGui::TextUnformatted(s.message.c_str());
  }
  s.cv.notify_all();
  // receptive fields and mode over the samples
  const float half = ImGui::GetContentRegionAvail().y / 2 - 4;
  std::vector<double> idx, fields;
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);
  for (std::size_t i = 0; i < n; i += stride) idx.push_back(static_cast<double>(i)), fields.push_back(s.rfs[i]);
  {
    const double top = std::max(2.0, 1.15 * (n ? double(s.rfs[n - 1]) : 1.0));
    Plot p("receptive fields; the mode strip below; trial boundaries: lines", "sample", "fields", Range{0, std::max(1.0, double(n))}, Range{0, top},
           half);
    for (std::size_t i = 0; i < n; i += stride) p.point(double(i), 0.04 * top, mode_colour(s.mode[i]), 2.5f);
    for (std::size_t i = 1; i < n; ++i)
      if (s.trial[i] != s.trial[i - 1]) p.vline(double(i), IM_COL32(120, 120, 120, 255));
    p.line(idx, fields, IM_COL32(20, 20, 20, 255));
  }
  // nMSE of the predictions before each update over the last 200 samples (eq. 5.2), all and
  // controlled (first joint); tracking errors per trial are in trials.csv and alm plot
  {
    const int d = s.dof;
    std::vector<double> xs, all, ctrl, track;
    double var = 0, mean = 0;
    for (std::size_t i = 0; i < n; ++i) mean += s.tau[i * d];
    if (n) mean /= double(n);
    for (std::size_t i = 0; i < n; ++i) var += (s.tau[i * d] - mean) * (s.tau[i * d] - mean);
    var = n > 1 ? var / double(n) : 1.0;
    const std::size_t window = 200;
    for (std::size_t i = window; i < n; i += stride) {
      double e_all = 0, e_ctrl = 0;
      int k_ctrl = 0;
      for (std::size_t j = i - window; j < i; ++j) {
        const double e = s.tau_before[j * d] - s.tau[j * d];
        e_all += e * e;
        if (s.mode[j] == 'c') e_ctrl += e * e, ++k_ctrl;
      }
      xs.push_back(double(i));
      all.push_back(var > 0 ? std::log10(e_all / window / var + 1e-12) : NAN);
      ctrl.push_back(k_ctrl > 20 && var > 0 ? std::log10(e_ctrl / k_ctrl / var + 1e-12) : NAN);
    }
    Plot p("log10 nMSE of the predictions before each update (last 200 samples)", "sample", "log10 nMSE", Range{0, std::max(1.0, double(n))},
           Range{-6, 1}, half);
    p.line(xs, all, IM_COL32(60, 60, 60, 255));
    p.line(xs, ctrl, kControlled);
    for (std::size_t i = 1; i < n; ++i)
      if (s.trial[i] != s.trial[i - 1]) p.vline(double(i), IM_COL32(120, 120, 120, 255));
    p.legend("all actions", IM_COL32(60, 60, 60, 255));
    p.legend("controlled actions", kControlled);
  }
  ImGui::End();
}

void write_png(const std::string& path, int w, int h) {
  std::vector<unsigned char> pixels(static_cast<std::size_t>(w) * h * 4), flipped(pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  for (int y = 0; y < h; ++y) std::copy_n(&pixels[static_cast<std::size_t>(h - 1 - y) * w * 4], w * 4, &flipped[static_cast<std::size_t>(y) * w * 4]);
  std::string bytes;
  auto append = [](void* out, void* data, int size) {
    static_cast<std::string*>(out)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, w, h, 4, flipped.data(), w * 4)) throw std::runtime_error(path + ": cannot encode the screenshot");
  io::write_atomically(path, bytes);
}

}  // namespace

int view(const ViewOptions& o) {
  Scene scene{o.config, experiment::make_plant(o.config), o.config.text("task") == "particle", {}, {}, nullptr};
  if (!scene.particle) {
    if (auto* mj = dynamic_cast<const sim::MujocoPlant*>(scene.truth.get()))
      if (auto p = mj->two_link_params()) scene.arm = *p;
    scene.movement = experiment::arm_movement(o.config);
  }

  if (!glfwInit()) {
    throw std::runtime_error("no display: alm view needs a window (try: xvfb-run -a alm view ..., or alm run for no window)");
  }
  const bool shot = !o.screenshot.empty();
  glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "ALM: active learning in motor control", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw std::runtime_error("no OpenGL context: alm view needs one (try: xvfb-run -a alm view ..., or alm run for no window)");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(shot ? 0 : 1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui::GetStyle().AntiAliasedFill = false;  // bands of many quads show no seams
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 130");
  if (auto* mj = dynamic_cast<const sim::MujocoPlant*>(scene.truth.get())) scene.mujoco = std::make_unique<MujocoView>(mj->model());

  // One run at a time; "Restart with a new seed" replaces it. The run's thread only calls back.
  struct Runner {
    Shared s;
    experiment::Config config;
    std::string out_dir;
    experiment::RunOptions ro;
    Clock::time_point start;
    std::thread thread;
  };
  auto launch = [&](experiment::Config config, std::string out_dir, double speed) {
    auto r = std::make_unique<Runner>();
    r->config = std::move(config);
    r->out_dir = std::move(out_dir);
    r->s.speed = speed;
    r->s.theta = static_cast<float>(r->config.number("theta"));
    {  // the strategy the run starts with (-1: one that cannot be switched to later)
      const auto& names = explore::switchable_strategies(experiment::task_kind(r->config));
      const auto it = std::find(names.begin(), names.end(), r->config.text("strategy"));
      r->s.strategy = it == names.end() ? -1 : static_cast<int>(it - names.begin());
    }
    r->s.density = o.density;
    r->ro.out_dir = r->out_dir;
    r->ro.stop = &r->s.stop;
    r->start = Clock::now();
    Runner* self = r.get();
    r->ro.on_step = [self, &o, shot](const experiment::StepRecord& rec) { observe(self->s, rec, o.after, shot, self->start); };
    r->ro.between_trials = [self](int) {
      std::lock_guard lock(self->s.m);
      auto p = std::move(self->s.pending);
      self->s.pending.clear();
      return p;
    };
    r->thread = std::thread([self] {
      try {
        const auto result = experiment::run(self->config, self->ro);
        std::lock_guard lock(self->s.m);
        self->s.complete = result.complete;
      } catch (const std::exception& e) {
        std::lock_guard lock(self->s.m);
        self->s.error = e.what();
      }
      std::lock_guard lock(self->s.m);
      self->s.finished = true;
      self->s.cv.notify_all();
    });
    return r;
  };
  auto finish = [](Runner& r, bool interrupt) {
    {
      std::lock_guard lock(r.s.m);
      if (interrupt && !r.s.finished) r.s.stop = true;
      r.s.shot_done = true;
      r.s.paused = false;
      r.s.speed = 0;  // finish as fast as possible
      r.s.cv.notify_all();
    }
    r.thread.join();
  };
  std::unique_ptr<Runner> runner = launch(o.config, o.out_dir, shot ? 0.0 : o.speed);
  const auto start = runner->start;

  bool shot_written = false;
  bool resized = false;  // the scripted user (--close-after) resizes once
  long frames = 0;
  auto last = Clock::now();
  std::size_t last_steps = 0;
  double sim_rate = 0;
  while (!glfwWindowShouldClose(window)) {
    Shared& s = runner->s;
    glfwPollEvents();
    if (o.close_after > 0) {  // a scripted user: resizes the window half-way, then closes it
      const double since = std::chrono::duration<double>(Clock::now() - start).count();
      if (!resized && since > o.close_after / 2) {
        glfwSetWindowSize(window, o.width * 3 / 4, o.height * 3 / 4);
        resized = true;
      }
      if (since > o.close_after) glfwSetWindowShouldClose(window, GLFW_TRUE);
    }
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    bool take = false;
    {
      std::lock_guard lock(s.m);
      const auto now = Clock::now();
      const double dt = std::chrono::duration<double>(now - last).count();
      if (dt > 0.5) {
        sim_rate = static_cast<double>(s.time.size() - last_steps) / dt;
        last_steps = s.time.size();
        last = now;
      }
      take = shot && !shot_written && (s.shot_pending || s.finished);
      if (!shot || take) {
        if (scene.particle)
          draw_particle(s, scene, float(w), float(h));
        else
          draw_arm(s, scene, float(w), float(h));
        draw_status(s, scene, float(w), float(h), ImGui::GetIO().Framerate, sim_rate);
      }
    }
    ImGui::Render();
    glViewport(0, 0, w, h);
    glClearColor(0.12f, 0.12f, 0.14f, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    if (scene.mujoco && (!shot || take)) {
      std::lock_guard lock(s.m);
      const std::size_t n = s.time.size();
      std::vector<double> q =
          n ? std::vector<double>(s.q.end() - s.dof, s.q.end()) : std::vector<double>(static_cast<std::size_t>(scene.truth->dof()), 0.0);
      if (!n && !scene.movement.empty()) q.assign(scene.movement.front().q.data(), scene.movement.front().q.data() + scene.movement.front().q.size());
      const int title = 42;  // the panel's title bar and caption, in pixels
      scene.mujoco->render(q.data(), static_cast<int>(q.size()), 0, h / 2, w / 2, h / 2 - title);
    }
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (take) {
      write_png(o.screenshot, w, h);
      shot_written = true;
      std::lock_guard lock(s.m);
      s.shot_done = true;
      s.cv.notify_all();
    }
    bool restart = false;
    {
      std::lock_guard lock(s.m);
      const std::size_t step = s.time.size();
      try {
        if (s.save_screenshot) {
          const std::string path = runner->out_dir + "/screenshot-" + std::to_string(step) + ".png";
          write_png(path, w, h);
          s.message = "saved " + path;
        }
        if (s.save_model && s.model) {
          const std::string path = runner->out_dir + "/model-" + std::to_string(step) + "." + s.model->formats().front().second;
          s.model->save(path);
          s.message = "saved " + path;
        }
      } catch (const std::exception& e) {
        s.message = std::string("error: ") + e.what();
      }
      s.save_screenshot = s.save_model = false;
      restart = s.restart;
      s.restart = false;
    }
    glfwSwapBuffers(window);
    ++frames;
    if (restart) {
      finish(*runner, true);
      experiment::Config next = runner->config;
      const auto seed = next.integer("seed") + 1;
      next.set("seed=" + std::to_string(seed));
      const std::string out = o.out_dir + "-seed" + std::to_string(seed);
      runner = launch(next, out, runner->s.speed);
      continue;
    }
    std::lock_guard lock(s.m);
    if (shot && shot_written) break;  // the run finishes without a window
    if (s.finished && shot) break;
  }
  Shared& s = runner->s;
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  {
    std::lock_guard lock(s.m);
    const double simulated = s.time.empty() ? 0.0 : s.time.back();
    std::fprintf(stderr, "viewer: %ld frames in %.1f s (%.1f frames/s); %zu steps, %.1f s simulated (%.2fx real time)\n", frames, wall, frames / wall,
                 s.time.size(), simulated, simulated / wall);
  }
  scene.mujoco.reset();  // needs the GL context
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  finish(*runner, !shot);  // window closed mid-run: stop; the run directory is written
  if (!s.error.empty()) throw std::runtime_error(s.error);
  if (shot) std::fprintf(stderr, "screenshot: %s at t = %.2f s; run directory: %s\n", o.screenshot.c_str(), o.after, runner->out_dir.c_str());
  return s.complete ? 0 : 130;
}

}  // namespace alm::viewer
