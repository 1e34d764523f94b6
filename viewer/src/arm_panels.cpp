// The arm's panels: the arm (MuJoCo's renderer or a drawing of the two-link arm), the visited
// joint states, the learned torques with their band along the desired movement.
#include "mujoco_view.hpp"
#include "window_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace alm::viewer {

void draw_arm(Shared& s, Scene& sc, float w, float h) {
  const std::size_t n = s.visible();
  const int d = s.dof;
  sim::TwoLinkArm arm(sc.arm);
  if (sc.mujoco) {
    // MuJoCo draws the arm itself in this panel (see view()); only a caption here
    begin_panel("Arm (MuJoCo's renderer)", 0, w, h, ImGuiWindowFlags_NoBackground);
    ImGui::TextWrapped(
        "the MJCF model at the last recorded state (planar arms seen along +y); grey: the desired path of its tip; dots: the tip in this trial (blue "
        "controlled, "
        "orange exploring)");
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
    std::vector<double> dx, dz;
    for (const auto& t : sc.movement) dx.push_back(t.q[0]), dz.push_back(two ? t.q[1] : t.qd[0]);
    const std::size_t stride = std::max<std::size_t>(1, n / 6000);
    // the axes fit the movement and what was visited (a small movement is not lost in +-pi)
    std::vector<double> ax = dx, az = dz;
    for (std::size_t i = 0; i < n; i += stride) ax.push_back(s.q[i * d]), az.push_back(two ? s.q[i * d + 1] : s.qd[i * d]);
    Range rx = Range::of(ax, 0.15), rz = Range::of(az, 0.15);
    for (Range* r : {&rx, &rz})  // at least 0.5 rad (or rad/s) across
      if (r->hi - r->lo < 0.5) {
        const double c = 0.5 * (r->lo + r->hi);
        *r = Range{c - 0.25, c + 0.25};
      }
    score_family(s, sc);
    const FamilyView& fam = sc.family;
    const experiment::FamilyChoice& choice = s.shown_choice();
    for (const auto& m : fam.members)
      for (const auto& t : m) ax.push_back(t.q[0]), az.push_back(two ? t.q[1] : t.qd[0]);
    for (const auto& m : choice.previews)
      for (const auto& t : m) ax.push_back(t.q[0]), az.push_back(two ? t.q[1] : t.qd[0]);
    if (!fam.members.empty() || !choice.previews.empty()) rx = Range::of(ax, 0.15), rz = Range::of(az, 0.15);
    Plot p(fam.members.empty() ? "visited joint states by mode" : "visited joint states by mode; the held-out movements by their nMSE", "q1 (rad)",
           two ? "q2 (rad)" : "q1dot (rad/s)", rx, rz);
    for (std::size_t i = 0; i < n; i += stride) p.point(s.q[i * d], two ? s.q[i * d + 1] : s.qd[i * d], mode_colour(s.mode[i]), 1.8f);
    draw_family_paths(p, fam, choice, [two](const control::TrajectoryPoint& t) { return std::pair{t.q[0], two ? t.q[1] : t.qd[0]}; });
    p.line(dx, dz, IM_COL32(20, 20, 20, 255), 2);
    p.legend(fam.members.empty() ? "desired movement" : "the configured movement", IM_COL32(20, 20, 20, 255));
    family_legend(p, fam, choice);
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
        at.push_back(s.time[i] - s.time[first]);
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

}  // namespace alm::viewer
