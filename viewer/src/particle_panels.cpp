// The particle's panels: the surface and the particle, the explored space (x, xdot) and (x,
// xddot), the learned model with its band beside the true g (thesis Figs. 5.2, 5.3).
#include "band.hpp"
#include "window_state.hpp"

#include <alm/sim/particle.hpp>

#include <algorithm>
#include <cmath>

namespace alm::viewer {

void draw_particle(Shared& s, Scene& sc, float w, float h) {
  const std::size_t n = s.visible();
  const explore::TrustRule trust = experiment::trust_rule(sc.config);
  begin_panel("Particle on the surface", 0, w, h);
  {
    std::vector<double> xs, fs;
    for (double x = -8; x <= 8; x += 0.05) {
      xs.push_back(x);
      fs.push_back(dynamic_cast<const sim::Particle&>(*sc.truth).surface().height(x));
    }
    Plot p("surface f(x) (eq. 4.7), the particle, the goal and the setpoint", "x (m)", "f (m)", Range{-8, 8}, Range::of(fs, 0.15));
    p.line(xs, fs, IM_COL32(60, 60, 60, 255));
    const double gx = sc.config.spec().goal.x;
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
    score_family(s, sc);
    const FamilyView& fam = sc.family;
    const experiment::FamilyChoice& choice = s.shown_choice();
    // (x, xdot) above, (x, xddot) below; exploring samples drawn last, so that clouds around a
    // setpoint (which all start from it) stay visible on top of the path
    const std::size_t stride = std::max<std::size_t>(1, n / 6000);
    const float half = ImGui::GetContentRegionAvail().y / 2 - 4;
    for (int panel = 0; panel < 2; ++panel) {
      const std::vector<double>& ys = panel == 0 ? s.qd : s.qdd;
      const char* title = s.density
                              ? (panel == 0 ? "density of visited (x, xdot) (thesis Figs. 5.1a, 5.5)" : "density of visited (x, observed xddot)")
                              : (panel == 0 ? "visited (x, xdot) by mode (thesis Fig. 5.1a)" : "visited (x, observed xddot) by mode");
      // above, with a family: its held-out plans by their nMSE and the shown trial's candidates by
      // their score (the arm's explored space draws the same)
      const bool family = panel == 0 && (!fam.members.empty() || !choice.previews.empty());
      Range yr = Range::of(ys, 0.05, n);
      if (family) {
        for (const auto& m : fam.members)
          for (const auto& t : m) yr.include(t.qd[0]);
        for (const auto& m : choice.previews)
          for (const auto& t : m) yr.include(t.qd[0]);
      }
      Plot p(family && !s.density ? "visited (x, xdot) by mode; the held-out plans by their nMSE" : title, "x (m)",
             panel == 0 ? "xdot (m/s)" : "xddot (m/s^2)", Range{-8, 8}, yr, half);
      const auto x_xdot = [](const control::TrajectoryPoint& t) { return std::pair{t.q[0], t.qd[0]}; };
      if (s.density) {
        p.density(std::vector<double>(s.q.begin(), s.q.begin() + static_cast<long>(n)),
                  std::vector<double>(ys.begin(), ys.begin() + static_cast<long>(n)), 1);
        if (family) draw_family_paths(p, fam, choice, x_xdot);
        p.legend("samples per cell (log shade)", IM_COL32(60, 60, 60, 255));
        if (family) family_legend(p, fam, choice);
        continue;
      }
      for (char pass : {'i', 'c', 'e'})
        for (std::size_t i = 0; i < n; i += (pass == 'e' ? 1 : stride))
          if (s.mode[i] == pass) p.point(s.q[i], ys[i], mode_colour(pass), pass == 'e' ? 2.2f : 1.6f);
      if (family) {
        draw_family_paths(p, fam, choice, x_xdot);
        family_legend(p, fam, choice);
      }
      mode_legend(p);
    }
  }
  ImGui::End();

  begin_panel("Learned model and confidence", 2, w, h);
  {
    std::vector<double> xs, truth, y, lo, hi, conf;
    for (double x = -8; x <= 8; x += 0.05) {
      xs.push_back(x);
      truth.push_back(sc.truth->inverse_dynamics(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1))[0]);
      if (s.model) {
        const auto pr = s.model->predict(Eigen::Vector3d(x, 0, 0));
        const bool finite = std::isfinite(pr.conf[0]);
        y.push_back(finite ? pr.y[0] : NAN);
        lo.push_back(finite ? pr.y[0] - pr.conf[0] : NAN);
        hi.push_back(finite ? pr.y[0] + pr.conf[0] : NAN);
        conf.push_back(pr.conf[0]);
      }
    }
    Range yr = Range::of(truth, 0.3);
    Plot p("g(x, xdot = 0, xddot = 0): learned +- sigma (the model's bound) and true (Figs. 5.2, 5.3a)", "x (m)", "u (N)", Range{-8, 8}, yr);
    if (s.model) {
      // the band is drawn green where the run trusts the model (its trust rule) and orange where not
      const TrustedBand trusted = trusted_band(lo, hi, conf, trust);
      p.band(xs, lo, hi, IM_COL32(230, 90, 30, 70));
      p.band(xs, trusted.lo, trusted.hi, IM_COL32(40, 170, 80, 90));
      p.line(xs, y, kControlled);
    }
    p.line(xs, truth, IM_COL32(20, 20, 20, 255), 1.5f);
    p.legend("learned g", kControlled);
    p.legend(trust.interval ? "+- sigma, 2 sigma < theta (trusted)" : "+- sigma, sigma < theta (trusted)", IM_COL32(40, 170, 80, 160));
    p.legend(trust.interval ? "+- sigma, 2 sigma >= theta" : "+- sigma, sigma >= theta", IM_COL32(230, 90, 30, 160));
    p.legend("true g (eq. 5.1)", IM_COL32(20, 20, 20, 255));
  }
  ImGui::End();
}

}  // namespace alm::viewer
