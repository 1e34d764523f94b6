// The window's state and the run thread's side of it.
#include "window_state.hpp"

#include <alm/io/atomic_file.hpp>

#include <GLFW/glfw3.h>
#include <stb_image_write.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace alm::viewer {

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

void begin_panel(const char* title, int quadrant, float w, float h, ImGuiWindowFlags extra) {
  ImGui::SetNextWindowPos(ImVec2(quadrant % 2 ? w * 0.5f : 0.0f, quadrant / 2 ? h * 0.5f : 0.0f));
  ImGui::SetNextWindowSize(ImVec2(w * 0.5f, h * 0.5f));
  ImGui::Begin(title, nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | extra);
}

void mode_legend(Plot& p) {
  p.legend("initial cloud", kInitial);
  p.legend("controlled", kControlled);
  p.legend("exploring", kExploring);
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

}  // namespace alm::viewer
