// The window's state and the run thread's side of it.
#include "window_state.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/learn/nmse.hpp>

#include <GLFW/glfw3.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace alm::viewer {

void set_family(Scene& sc, const std::vector<std::vector<control::TrajectoryPoint>>& heldout) {
  FamilyView& f = sc.family;
  f.threshold = sc.config.spec().family.threshold;
  f.worst_threshold = sc.config.spec().family.worst_threshold;
  for (const auto& m : heldout) {
    const std::size_t n = std::min<std::size_t>(100, m.size());
    std::vector<control::TrajectoryPoint> pts;
    std::vector<Eigen::VectorXd> truth;
    for (std::size_t k = 0; k < n; ++k) {
      pts.push_back(m[k * m.size() / n]);
      truth.push_back(sc.truth->inverse_dynamics(pts.back().q, pts.back().qd, pts.back().qdd));
    }
    f.members.push_back(std::move(pts));
    f.truth.push_back(std::move(truth));
  }
  f.nmse.assign(f.members.size(), NAN);
}

void score_family(Shared& s, Scene& sc) {
  FamilyView& f = sc.family;
  if (f.members.empty() || !s.model || Clock::now() - f.scored < std::chrono::milliseconds(500)) return;
  f.scored = Clock::now();
  for (std::size_t m = 0; m < f.members.size(); ++m) {
    learn::Nmse e;
    for (std::size_t k = 0; k < f.members[m].size(); ++k) {
      const auto& p = f.members[m][k];
      Eigen::VectorXd x(3 * p.q.size());
      x << p.q, p.qd, p.qdd;
      e.add(f.truth[m][k], s.model->predict(x).y);
    }
    f.nmse[m] = e.value();
  }
}

void observe_choice(Shared& s, const experiment::FamilyChoice& choice) {
  experiment::FamilyChoice thin{choice.trial, choice.points, choice.scores, {}, choice.chosen};
  for (const auto& p : choice.previews) {
    std::vector<control::TrajectoryPoint> few;
    const std::size_t n = std::min<std::size_t>(64, p.size());
    for (std::size_t k = 0; k < n; ++k) few.push_back(p[k * (p.size() - 1) / std::max<std::size_t>(1, n - 1)]);
    thin.previews.push_back(std::move(few));
  }
  std::lock_guard lock(s.m);
  const int trial = thin.trial;
  s.choices[trial] = std::move(thin);
}

const experiment::FamilyChoice& Shared::shown_choice() const {
  static const experiment::FamilyChoice none;
  const std::size_t n = visible();
  if (choices.empty() || n == 0 || trial.size() < n) return none;
  auto it = choices.upper_bound(trial[n - 1]);
  return it == choices.begin() ? none : std::prev(it)->second;
}

ImU32 candidate_colour(const std::vector<double>& scores, double score) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : scores)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const double t = !std::isfinite(score) ? (score > 0 ? 1.0 : 0.0) : hi > lo ? (score - lo) / (hi - lo) : 0.5;
  auto mix = [t](int a, int b) { return static_cast<int>(std::lround(a + t * (b - a))); };
  return IM_COL32(mix(205, 70), mix(200, 20), mix(235, 140), 230);
}

void draw_family_paths(Plot& p, const FamilyView& fam, const experiment::FamilyChoice& choice, const StateProjection& at) {
  auto line = [&](const std::vector<control::TrajectoryPoint>& m, ImU32 colour, float width) {
    std::vector<double> mx, mz;
    for (const auto& t : m) {
      const auto [x, z] = at(t);
      mx.push_back(x), mz.push_back(z);
    }
    p.line(mx, mz, colour, width);
  };
  for (std::size_t k = 0; k < choice.previews.size() && k < choice.scores.size(); ++k)  // the candidates by their score, the chosen one last
    if (k != choice.chosen) line(choice.previews[k], candidate_colour(choice.scores, choice.scores[k]), 1.0f);
  for (std::size_t m = 0; m < fam.members.size(); ++m) line(fam.members[m], family_colour(fam, fam.nmse[m]), 1.2f);  // never practised
  if (choice.chosen < choice.previews.size()) line(choice.previews[choice.chosen], kChosen, 3.0f);
}

void family_legend(Plot& p, const FamilyView& fam, const experiment::FamilyChoice& choice) {
  if (!fam.members.empty()) {
    p.legend("held-out: learned (nMSE <= family.threshold)", family_colour(fam, 0));
    p.legend("held-out: at most family.worst_threshold", family_colour(fam, 0.5 * (fam.threshold + fam.worst_threshold)));
    p.legend("held-out: above family.worst_threshold", family_colour(fam, 1e300));
  }
  if (!choice.previews.empty()) {
    p.legend(("trial " + std::to_string(choice.trial) + "'s candidates: pale, least preferred").c_str(), candidate_colour({0, 1}, 0));
    p.legend("... dark, most preferred by the curriculum", candidate_colour({0, 1}, 1));
    p.legend("the candidate chosen", kChosen);
  }
}

ImU32 family_colour(const FamilyView& f, double nmse) {
  if (!std::isfinite(nmse)) return IM_COL32(150, 150, 150, 200);
  if (nmse <= f.threshold) return IM_COL32(40, 160, 70, 220);
  if (nmse <= f.worst_threshold) return IM_COL32(230, 150, 30, 220);
  return IM_COL32(210, 40, 40, 220);
}

void keep_bounded(Shared& s) {
  const std::size_t rows = s.time.size();
  if (rows < Shared::kRows) return;
  // the recent window: the current trial's last rows, every one
  std::size_t recent = rows;
  while (recent > 0 && s.trial[recent - 1] == s.trial.back() && rows - recent < Shared::kRecent) --recent;
  // the rows before it: those at the stride (the rows that have left the recent window since the
  // last time are thinned to it), the stride doubled until they fit
  std::vector<char> keep(rows, 1);
  for (std::size_t kept = rows;; s.stride *= 2) {
    kept = rows - recent;
    for (std::size_t i = 0; i < recent; ++i) kept += keep[i] = s.sample[i] % s.stride == 0;
    if (kept <= Shared::kRows * 3 / 4) break;
  }
  const auto d = static_cast<std::size_t>(s.dof);
  auto compact = [&](auto& v, std::size_t width) {
    std::size_t to = 0;
    for (std::size_t i = 0; i < rows; ++i) {
      if (!keep[i]) continue;
      if (to != i) std::copy_n(v.begin() + static_cast<long>(i * width), width, v.begin() + static_cast<long>(to * width));
      ++to;
    }
    v.resize(to * width);
  };
  for (auto* v : {&s.q, &s.qd, &s.qdd, &s.tau, &s.tau_pred, &s.conf, &s.tau_before}) compact(*v, d);
  compact(s.time, 1), compact(s.mode, 1), compact(s.trial, 1), compact(s.rfs, 1), compact(s.sample, 1), compact(s.count, 1);
}

void record(Shared& s, const experiment::StepRecord& r) {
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
  std::array<long, 3> c = s.count.empty() ? std::array<long, 3>{0, 0, 0} : s.count.back();
  ++c[r.mode[0] == 'i' ? 0 : r.mode[0] == 'c' ? 1 : 2];
  s.count.push_back(c);
  s.sample.push_back(s.samples++);
  keep_bounded(s);
}

void observe(Shared& s, const experiment::StepRecord& r, double after, bool want_shot, Clock::time_point start) {
  std::unique_lock lock(s.m);
  record(s, r);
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
