#include "alm/viewer/view.hpp"

#include "mujoco_view.hpp"
#include "window_state.hpp"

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
