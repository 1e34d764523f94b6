// alm view: the window's life. A run on its own thread (run_thread), the window drawing what it
// has recorded (the panels of window_state), and the requests the window serves between frames.
#include "alm/viewer/view.hpp"

#include "mujoco_view.hpp"
#include "replay.hpp"
#include "run_thread.hpp"
#include "window_state.hpp"

#include <alm/experiment/run.hpp>
#include <alm/experiment/resolve.hpp>
#include <alm/sim/mujoco_plant.hpp>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace alm::viewer {

namespace {

// GLFW's window with its OpenGL context and Dear ImGui's context, made and destroyed together.
class Window {
 public:
  Window(int width, int height, bool vsync) {
    if (!glfwInit()) throw std::runtime_error("no display: alm view needs a window (try: xvfb-run -a alm view ..., or alm run for no window)");
    glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
    w_ = glfwCreateWindow(width, height, "ALM: active learning in motor control", nullptr, nullptr);
    if (!w_) {
      glfwTerminate();
      throw std::runtime_error("no OpenGL context: alm view needs one (try: xvfb-run -a alm view ..., or alm run for no window)");
    }
    glfwMakeContextCurrent(w_);
    glfwSwapInterval(vsync ? 1 : 0);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui::GetStyle().AntiAliasedFill = false;  // bands of many quads show no seams
    ImGui_ImplGlfw_InitForOpenGL(w_, true);
    ImGui_ImplOpenGL3_Init("#version 130");
  }
  ~Window() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(w_);
    glfwTerminate();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  GLFWwindow* get() const { return w_; }

 private:
  GLFWwindow* w_ = nullptr;
};

// MuJoCo's renderer needs the GL context: it goes before the window does.
struct MujocoRenderer {
  Scene& scene;
  MujocoRenderer(Scene& s, const Window&) : scene(s) {
    auto* mj = dynamic_cast<const sim::MujocoPlant*>(scene.truth.get());
    if (!mj) return;
    scene.mujoco = std::make_unique<MujocoView>(mj->model());
    std::vector<std::vector<double>> postures;  // about 200 along the movement
    const std::size_t stride = std::max<std::size_t>(1, scene.movement.size() / 200);
    for (std::size_t i = 0; i < scene.movement.size(); i += stride) {
      const auto& q = scene.movement[i].q;
      postures.emplace_back(q.data(), q.data() + q.size());
    }
    scene.mujoco->set_movement(postures);
  }
  ~MujocoRenderer() { scene.mujoco.reset(); }
};

// A scripted user (--close-after, for tests and demos): resizes the window half-way, then closes it.
void scripted_user(GLFWwindow* window, const ViewOptions& o, Clock::time_point start, bool& resized) {
  if (!(o.close_after > 0)) return;
  const double since = std::chrono::duration<double>(Clock::now() - start).count();
  if (!resized && since > o.close_after / 2) {
    glfwSetWindowSize(window, o.width * 3 / 4, o.height * 3 / 4);
    resized = true;
  }
  if (since > o.close_after) glfwSetWindowShouldClose(window, GLFW_TRUE);
}

// Simulated steps per second, over windows of half a second.
struct RateMeter {
  Clock::time_point last = Clock::now();
  std::size_t last_steps = 0;
  double rate = 0;
  void update(std::size_t steps) {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    if (dt <= 0.5) return;
    rate = static_cast<double>(steps - last_steps) / dt;
    last_steps = steps;
    last = now;
  }
};

// The task's panels and the status panel, as ImGui draw lists (s locked by the caller).
void draw_panels(Shared& s, Scene& scene, int w, int h, double sim_rate) {
  if (scene.particle)
    draw_particle(s, scene, float(w), float(h));
  else
    draw_arm(s, scene, float(w), float(h));
  draw_status(s, scene, float(w), float(h), ImGui::GetIO().Framerate, sim_rate);
}

// MuJoCo's 3-D scene of the arm's last posture (its start before the first step) in the
// bottom-left panel.
void draw_mujoco(Shared& s, Scene& scene, int w, int h) {
  std::lock_guard lock(s.m);
  const std::size_t n = s.visible();
  std::vector<double> q = n ? std::vector<double>(s.q.begin() + static_cast<long>((n - 1) * s.dof), s.q.begin() + static_cast<long>(n * s.dof))
                            : std::vector<double>(static_cast<std::size_t>(scene.truth->dof()), 0.0);
  if (!n && !scene.movement.empty()) q.assign(scene.movement.front().q.data(), scene.movement.front().q.data() + scene.movement.front().q.size());
  // the tip's path in the current trial, coloured by mode (about 300 points)
  std::vector<MujocoView::TrailPoint> trail;
  const int current = n ? s.trial[n - 1] : 0;
  std::size_t first = n;
  while (first > 0 && s.trial[first - 1] == current) --first;
  const std::size_t stride = std::max<std::size_t>(1, (n - first) / 300);
  for (std::size_t i = first; i < n; i += stride) {
    MujocoView::TrailPoint t{scene.mujoco->tip(&s.q[i * s.dof], s.dof), {}};
    const ImVec4 c = ImGui::ColorConvertU32ToFloat4(mode_colour(s.mode[i]));
    t.rgba[0] = c.x, t.rgba[1] = c.y, t.rgba[2] = c.z, t.rgba[3] = c.w;
    trail.push_back(t);
  }
  const int title = 60;  // the panel's title bar and caption, in pixels
  scene.mujoco->render(q.data(), static_cast<int>(q.size()), trail, 0, h / 2, w / 2, h / 2 - title);
}

// The status panel's requests that need the drawn frame (save a screenshot, save the model);
// returns whether a restart with a new seed was asked for.
bool serve_requests(Shared& s, const std::string& out_dir, int w, int h) {
  std::lock_guard lock(s.m);
  const long step = s.samples;
  try {
    if (s.save_screenshot) {
      const std::string path = out_dir + "/screenshot-" + std::to_string(step) + ".png";
      write_png(path, w, h);
      s.message = "saved " + path;
    }
    if (s.save_model && s.model) {
      const std::string path = out_dir + "/model-" + std::to_string(step) + "." + s.model->formats().front().second;
      s.model->save(path);
      s.message = "saved " + path;
    }
  } catch (const std::exception& e) {
    s.message = std::string("error: ") + e.what();
  }
  s.save_screenshot = s.save_model = false;
  const bool restart = s.restart;
  s.restart = false;
  return restart;
}

}  // namespace

bool is_replayable(const std::string& path) { return replayable(path); }

int view(const ViewOptions& o) {
  // the configuration as the run uses it: the same control step, movement and learner
  // (a replay reads a run of a strategy or curriculum written in Python, too: it never asks them to act)
  experiment::Resolved resolved = o.replay.empty() ? experiment::resolve(o.config)
                                                   : experiment::resolve(o.config, experiment::recorded_strategy(), experiment::recorded_curriculum());
  const experiment::Config& config = resolved.config;
  Scene scene{config, std::move(resolved.plant), config.spec().task == "particle", {}, {}, nullptr, {}};
  if (!scene.particle) {
    if (auto* mj = dynamic_cast<const sim::MujocoPlant*>(scene.truth.get()))
      if (auto p = mj->two_link_params()) scene.arm = *p;
    scene.movement = std::move(resolved.movement);
  }
  set_family(scene, resolved.family_heldout);  // the arm's held-out movements, the particle's plans
  const bool shot = !o.screenshot.empty();
  std::unique_ptr<RunThread> runner;
  long frames = 0;
  Clock::time_point start;
  try {
    Window window(o.width, o.height, /*vsync=*/!shot);
    MujocoRenderer renderer(scene, window);
    runner = o.replay.empty() ? launch_run(config, o.out_dir, shot ? 0.0 : o.speed, o.density, o.after, shot, o.replace)
                              : launch_replay(o.replay, config, shot ? 0.0 : o.speed, o.density, o.after, shot, o.scrub, resolved.preview);
    start = runner->start;
    bool shot_written = false, resized = false;
    RateMeter meter;
    while (!glfwWindowShouldClose(window.get())) {
      Shared& s = runner->s;
      glfwPollEvents();
      scripted_user(window.get(), o, start, resized);
      int w = 0, h = 0;
      glfwGetFramebufferSize(window.get(), &w, &h);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      bool take = false;  // the --screenshot frame: drawn once, when the run has reached --after
      {
        std::lock_guard lock(s.m);
        meter.update(static_cast<std::size_t>(s.samples));
        take = shot && !shot_written && (s.shot_pending || s.finished);
        if (!shot || take) draw_panels(s, scene, w, h, meter.rate);
      }
      ImGui::Render();
      glViewport(0, 0, w, h);
      glClearColor(0.12f, 0.12f, 0.14f, 1);
      glClear(GL_COLOR_BUFFER_BIT);
      if (scene.mujoco && (!shot || take)) draw_mujoco(s, scene, w, h);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (take) {
        write_png(o.screenshot, w, h);
        shot_written = true;
        std::lock_guard lock(s.m);
        s.shot_done = true;
        s.cv.notify_all();
      }
      const bool restart = serve_requests(s, runner->out_dir, w, h);
      glfwSwapBuffers(window.get());
      ++frames;
      if (restart && o.replay.empty()) {
        finish_run(*runner, true);
        experiment::Config next = runner->config;
        const auto seed = next.spec().seed + 1;
        next.set("seed=" + std::to_string(seed));
        runner = launch_run(next, o.out_dir + "-seed" + std::to_string(seed), runner->s.speed, o.density, o.after, shot);
        continue;
      }
      std::lock_guard lock(s.m);
      // with a screenshot the run finishes without a window, once the shot is written (a run that
      // finished before it still gets its frame: the next one is drawn with s.finished set)
      if (shot && shot_written) break;
    }
  } catch (...) {
    if (runner) finish_run(*runner, true);  // the run directory is written, marked incomplete
    throw;
  }
  Shared& s = runner->s;
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  {
    std::lock_guard lock(s.m);
    const double simulated = s.time.empty() ? 0.0 : s.time.back();
    std::fprintf(stderr, "viewer: %ld frames in %.1f s (%.1f frames/s); %zu steps, %.1f s simulated (%.2fx real time)\n", frames, wall, frames / wall,
                 static_cast<std::size_t>(s.samples), simulated, simulated / wall);
  }
  finish_run(*runner, !shot);  // window closed mid-run: stop; the run directory is written
  if (!s.error.empty()) throw std::runtime_error(s.error);
  if (shot && o.scrub >= 0)
    std::fprintf(stderr, "screenshot: %s of the first %ld samples; run directory: %s\n", o.screenshot.c_str(), o.scrub, runner->out_dir.c_str());
  else if (shot)
    std::fprintf(stderr, "screenshot: %s at t = %.2f s; run directory: %s\n", o.screenshot.c_str(), o.after, runner->out_dir.c_str());
  return s.complete ? 0 : 130;
}

}  // namespace alm::viewer
