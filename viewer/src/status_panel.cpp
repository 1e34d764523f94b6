// The run's status and controls: pause, step, speed, theta and the strategy for the next trial,
// screenshot, model, restart; the fields and nMSE over time.
#include "window_state.hpp"

#include <alm/explore/explorer.hpp>
#include <alm/learn/nmse.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace alm::viewer {

void draw_status(Shared& s, Scene& sc, float w, float h, double fps, double sim_rate) {
  const std::size_t n = s.visible();
  begin_panel("Run", 3, w, h);
  ImGui::Text("%s, strategy %s, theta %.3g, seed %lld", sc.config.spec().task.c_str(), sc.config.spec().strategy.c_str(), sc.config.spec().trust.theta,
              static_cast<long long>(sc.config.spec().seed));
  const std::array<long, 3> counts = n ? s.count[n - 1] : std::array<long, 3>{0, 0, 0};
  const long shown = s.samples_shown(n);  // the rows are a bounded history of them (Shared)
  ImGui::Text("t = %.2f s   trial %d   samples %ld (initial %ld, controlled %ld, exploring %ld)   fields %d", n ? s.time[n - 1] : 0.0,
              n ? s.trial[n - 1] : 0, shown, counts[0], counts[1], counts[2], n ? s.rfs[n - 1] : 0);
  if (sim_rate > 0) ImGui::Text("%.0f frames/s, %.0f steps/s simulated", fps, sim_rate);
  if (!s.replay_of.empty())
    ImGui::Text("replay of %s%s; the model panels show the run's final model", s.replay_of.c_str(), s.finished ? " (to its end)" : "");
  else if (s.finished)
    ImGui::Text("%s", s.complete ? "run finished: the run directory is written" : "run stopped: the run directory is marked INCOMPLETE");
  if (!s.error.empty()) ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "error: %s", s.error.c_str());
  if (ImGui::Button(s.paused ? "Run" : "Pause")) s.paused = !s.paused;
  ImGui::SameLine();
  if (ImGui::Button("Step")) ++s.step_requests;
  ImGui::SameLine();
  float speed = static_cast<float>(s.speed);
  ImGui::SetNextItemWidth(220);
  if (ImGui::SliderFloat("speed (x real time, 0 = fastest)", &speed, 0.0f, 100.0f, "%.1f", ImGuiSliderFlags_Logarithmic)) s.speed = speed;
  if (!s.replay_of.empty()) {  // a replay has nothing to change: only what to show, and when
    ImGui::SameLine();
    ImGui::Checkbox("density", &s.density);
    if (ImGui::Button("Save screenshot")) s.save_screenshot = true;
    ImGui::SameLine();
    int at = static_cast<int>(shown);
    ImGui::SetNextItemWidth(300);
    if (ImGui::SliderInt("shown up to sample (scrub)", &at, 0, static_cast<int>(s.samples))) s.shown = at;
    ImGui::SameLine();
    if (ImGui::Button("Follow")) s.shown = -1;
  } else {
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
  }
  if (!s.message.empty()) {
    ImGui::SameLine();
    ImGui::TextUnformatted(s.message.c_str());
  }
  s.cv.notify_all();
  // receptive fields and mode over the samples
  const FamilyView& fam = sc.family;
  const experiment::FamilyChoice& choice = s.shown_choice();
  const float half = ImGui::GetContentRegionAvail().y / (fam.members.empty() && choice.scores.empty() ? 2 : 3) - 4;
  // the held-out family and the last choice share the third row
  const float row_width = ImGui::GetContentRegionAvail().x, shared_width = fam.members.empty() || choice.scores.empty() ? 0 : row_width / 2 - 4;
  std::vector<double> idx, fields;
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);
  auto at = [&](std::size_t row) { return static_cast<double>(s.sample[row]); };  // a row's sample number
  std::vector<double> boundaries;  // where trials begin; drawn while they are few enough to tell apart
  for (std::size_t i = 1; i < n; ++i)
    if (s.trial[i] != s.trial[i - 1]) boundaries.push_back(at(i));
  if (boundaries.size() > 150) boundaries.clear();
  for (std::size_t i = 0; i < n; i += stride) idx.push_back(at(i)), fields.push_back(s.rfs[i]);
  {
    const double top = std::max(2.0, 1.15 * (n ? double(s.rfs[n - 1]) : 1.0));
    Plot p(boundaries.empty() && n && s.trial[n - 1] > 150 ? "receptive fields; the mode strip below" : "receptive fields; the mode strip below; trial boundaries: lines", "sample", "fields", Range{0, std::max(1.0, double(shown))}, Range{0, top},
           half);
    for (std::size_t i = 0; i < n; i += stride) p.point(at(i), 0.04 * top, mode_colour(s.mode[i]), 2.5f);
    for (double x : boundaries) p.vline(x, IM_COL32(120, 120, 120, 255));
    p.line(idx, fields, IM_COL32(20, 20, 20, 255));
  }
  // nMSE of the predictions before each update over the last 200 samples (eq. 5.2, as alm plot
  // draws it: learn::running_nmse), all and controlled (the window over the controlled samples
  // only), first joint; tracking errors per trial are in trials.csv and alm plot. Where a long
  // run's history is thinned, over the last 200 rows kept.
  {
    const int d = s.dof;
    const std::size_t window = 200;
    std::vector<double> truth(n), pred(n), truth_c, pred_c;
    std::vector<std::size_t> at_c;  // the sample of each controlled one
    for (std::size_t i = 0; i < n; ++i) {
      truth[i] = s.tau[i * d];
      pred[i] = s.tau_before[i * d];
      if (s.mode[i] == 'c') truth_c.push_back(truth[i]), pred_c.push_back(pred[i]), at_c.push_back(i);
    }
    const std::vector<double> curve = learn::running_nmse(truth, pred, window), curve_c = learn::running_nmse(truth_c, pred_c, window);
    auto log_of = [](double v) { return std::isfinite(v) ? std::log10(v + 1e-12) : NAN; };
    std::vector<double> xs, all, xs_c, ctrl;
    for (std::size_t i = window; i < n; i += stride) xs.push_back(at(i)), all.push_back(log_of(curve[i]));
    const std::size_t stride_c = std::max<std::size_t>(1, at_c.size() / 2000);
    for (std::size_t k = window; k < at_c.size(); k += stride_c) xs_c.push_back(at(at_c[k])), ctrl.push_back(log_of(curve_c[k]));
    Plot p("log10 nMSE of the predictions before each update (last 200 samples)", "sample", "log10 nMSE", Range{0, std::max(1.0, double(shown))},
           Range{-6, 1}, half);
    p.line(xs, all, IM_COL32(60, 60, 60, 255));
    p.line(xs_c, ctrl, kControlled);
    for (double x : boundaries) p.vline(x, IM_COL32(120, 120, 120, 255));
    p.legend("all actions", IM_COL32(60, 60, 60, 255));
    p.legend("controlled actions", kControlled);
  }
  // a family: each held-out movement's nMSE with the model as it is now, and the thresholds
  if (!fam.members.empty()) {
    std::vector<double> v;
    for (double e : fam.nmse)
      if (std::isfinite(e)) v.push_back(e);
    std::sort(v.begin(), v.end());
    const double median = v.empty() ? NAN : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    char title[160];
    std::snprintf(title, sizeof title, shared_width > 0 ? "held-out (median %.3g)" : "held-out family, never practised: log10 nMSE per member (median %.3g)", median);
    Plot p(title, "held-out member", "log10 nMSE", Range{0, static_cast<double>(fam.members.size()) + 1}, Range{-5, 1}, half, shared_width);
    for (std::size_t m = 0; m < fam.nmse.size(); ++m) {
      if (!std::isfinite(fam.nmse[m])) continue;
      const double x = static_cast<double>(m) + 1, top = std::log10(fam.nmse[m] + 1e-12);
      p.draw_list()->AddRectFilled(p.at(x - 0.35, -5), p.at(x + 0.35, top), family_colour(fam, fam.nmse[m]));
    }
    p.hline(std::log10(fam.threshold), IM_COL32(40, 160, 70, 255));
    p.hline(std::log10(fam.worst_threshold), IM_COL32(210, 40, 40, 255));
    p.legend(shared_width > 0 ? "threshold" : "family.threshold (the median's)", IM_COL32(40, 160, 70, 255));
    p.legend(shared_width > 0 ? "worst" : "family.worst_threshold", IM_COL32(210, 40, 40, 255));
  }
  // an adaptive curriculum's last choice: every candidate's score, most preferred first
  if (!choice.scores.empty()) {
    if (shared_width > 0) ImGui::SameLine();
    std::vector<std::size_t> order(choice.scores.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return choice.scores[a] > choice.scores[b]; });
    double lo = INFINITY, hi = -INFINITY;
    for (double v : choice.scores)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(lo <= hi)) lo = 0, hi = 1;
    const double floor = std::min(0.0, lo), top = hi > floor ? hi + 0.08 * (hi - floor) : floor + 1;
    char title[200];
    std::snprintf(title, sizeof title, "%s, trial %d's candidates", sc.config.spec().curriculum.c_str(), choice.trial);
    Plot p(title, "candidate, most preferred first", "score", Range{0, static_cast<double>(order.size()) + 1}, Range{floor, top}, half, shared_width);
    for (std::size_t r = 0; r < order.size(); ++r) {
      const double v = choice.scores[order[r]];
      if (std::isnan(v)) continue;
      const double x = static_cast<double>(r) + 1, y = std::isfinite(v) ? v : top;
      p.draw_list()->AddRectFilled(p.at(x - 0.4, floor), p.at(x + 0.4, y), order[r] == choice.chosen ? kChosen : candidate_colour(choice.scores, v));
    }
    p.legend("chosen", kChosen);
  }
  ImGui::End();
}

}  // namespace alm::viewer
