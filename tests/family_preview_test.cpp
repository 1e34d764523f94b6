// Choosing among a family's candidates from previews: by inverse kinematics at 64 states, or
// linearised about the configured movement (family.preview = linear), and screened
// (family.screen); each must choose as the candidates' full movements would.
#include "experiment_fixture.hpp"

#include <alm/experiment/resolve.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "curricula/curricula.hpp"  // experiment/src: the screening
#include "curriculum.hpp"           // experiment/src: the scores the curricula choose by
#include "family.hpp"               // experiment/src: members and their previews

namespace {

class Family : public Experiment {};

const std::string kArm = kConfigs + "/arm2.toml";

// What a curriculum chooses by, a preview of 64 states scores the candidates as their full
// movements do: with a model taught the configured movement, max_uncertainty's scores of eight
// 7-DOF figure-eights rank them the same way from their previews as from every step.
TEST_F(Family, CandidatesRankTheSameFromTheirPreviews) {
  const auto c =
      Config::load(kConfigs + "/arm7.toml", {"family.center_range=[0.03, 0.03, 0.03]", "family.size_range=[0.03, 0.02]", "family.heldout=2"});
  const Resolved r = resolve(c);
  const alm::experiment::Family family(r.config, *r.plant);
  auto model = make_learner(r.config, 7);
  for (std::size_t k = 0; k < r.movement.size(); k += 2) {
    const auto& p = r.movement[k];
    Eigen::VectorXd x(21);
    x << p.q, p.qd, p.qdd;
    model->update(x, r.plant->inverse_dynamics(p.q, p.qd, p.qdd));
  }
  std::vector<double> full, preview;
  for (int m = 0; m < 8; ++m) {
    std::vector<double> u(family.dims());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::fmod(0.137 + 0.618034 * (m * 7 + static_cast<int>(i)), 1.0);
    full.push_back(uncertainty(make_member(family, u, "candidate", *r.plant).movement, *model));
    preview.push_back(uncertainty(preview_member(family, u, "candidate", *r.plant, 64).movement, *model));
  }
  auto ranks = [](const std::vector<double>& v) {
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      for (std::size_t j = 0; j < v.size(); ++j) r[i] += v[j] < v[i];
    return r;
  };
  const auto a = ranks(full), b = ranks(preview);
  double d2 = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d2 += (a[i] - b[i]) * (a[i] - b[i]);
  const double n = static_cast<double>(a.size()), spearman = 1 - 6 * d2 / (n * (n * n - 1));
  std::printf("max_uncertainty from 64-state previews against full movements: Spearman %.3f, the best %s\n", spearman,
              std::max_element(full.begin(), full.end()) - full.begin() == std::max_element(preview.begin(), preview.end()) - preview.begin()
                  ? "the same"
                  : "differs");
  EXPECT_GT(spearman, 0.8);
  EXPECT_EQ(std::max_element(full.begin(), full.end()) - full.begin(), std::max_element(preview.begin(), preview.end()) - preview.begin());
}

// Previews without inverse kinematics (family.preview = linear) and screened scores
// (family.screen) choose nearly as the full movements do: on the 7-DOF arm's figure-eight family,
// with a model taught the configured movement and three members, over three sets of 20
// candidates, max_uncertainty's scores from linearised 64-state previews rank the candidates as
// the full movements' scores do, and its choice screened on 8 states to the best 8 is near the
// top of the full movements' scores (its shortfall from the best as a share of the scores' range;
// a choice at random falls about half of it short); so is the choice from 32-state previews
// screened on 4 (family.score_states = 32). A family too wide to
// linearise (the reach family: targets in a 15 x 35 x 25 cm box) is refused.
TEST_F(Family, LinearisedPreviewsChooseAsTheFullMovementsDo) {
  const Resolved r = resolve(Config::load(kConfigs + "/arm7.toml", {"family.center_range=[0.03, 0.03, 0.03]", "family.size_range=[0.03, 0.02]",
                                                                    "family.period_range=0.4", "family.heldout=2", "family.preview=linear"}));
  alm::experiment::Family family(r.config, *r.plant);
  family.linearize(r.movement, *r.plant);
  ASSERT_NE(family.linearization(), nullptr);
  const alm::experiment::Family ik(r.config, *r.plant);  // the same family, previewed by inverse kinematics
  auto point = [&](double a, double b, int m) {
    std::vector<double> u(family.dims());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::fmod(a + b * (m * 7 + static_cast<int>(i)), 1.0);
    return u;
  };
  auto model = make_learner(r.config, 7);
  std::vector<std::vector<alm::control::TrajectoryPoint>> taught = {r.movement};
  for (int m = 0; m < 3; ++m) taught.push_back(make_member(family, point(0.71, 0.414214, m), "taught", *r.plant).movement);
  for (const auto& movement : taught)
    for (std::size_t k = 0; k < movement.size(); k += 2) {
      const auto& p = movement[k];
      Eigen::VectorXd x(21);
      x << p.q, p.qd, p.qdd;
      model->update(x, r.plant->inverse_dynamics(p.q, p.qd, p.qdd));
    }
  auto ranks = [](const std::vector<double>& v) {
    std::vector<double> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      for (std::size_t j = 0; j < v.size(); ++j) out[i] += v[j] < v[i];
    return out;
  };
  double spearman = 0, gap_ik = 0, gap_linear = 0, gap_screened = 0, gap_half = 0, worst_q = 0;
  Config half_config = r.config;
  half_config.set("family.score_states=32");
  const std::size_t screen64 = alm::experiment::curricula::screen_states(r.config.spec()),
                    screen32 = alm::experiment::curricula::screen_states(half_config.spec());
  ASSERT_EQ(screen64, 8u);
  ASSERT_EQ(screen32, 4u);
  const int sets = 3, n = 20;
  for (int set = 0; set < sets; ++set) {
    std::vector<double> full, by_ik, linear, screening, half, half_screening;
    for (int m = 0; m < n; ++m) {
      const auto u = point(0.137 + 0.25 * set, 0.618034, m);
      const auto exact = make_member(family, u, "candidate", *r.plant).movement;
      const auto preview = preview_member(family, u, "candidate", *r.plant, 64).movement;
      worst_q = std::max(worst_q, linear_error(family, u, exact, *r.plant, 64));  // against the inverse kinematics' postures
      full.push_back(uncertainty(exact, *model));
      by_ik.push_back(uncertainty(preview_member(ik, u, "candidate", *r.plant, 64).movement, *model));
      linear.push_back(uncertainty(preview, *model));
      screening.push_back(uncertainty(preview, *model, screen64));
      const auto preview32 = preview_member(family, u, "candidate", *r.plant, 32).movement;
      half.push_back(uncertainty(preview32, *model));
      half_screening.push_back(uncertainty(preview32, *model, screen32));
    }
    const double best = *std::max_element(full.begin(), full.end()), low = *std::min_element(full.begin(), full.end());
    auto gap = [&](std::size_t chosen) { return (best - full[chosen]) / (best - low) / sets; };
    auto argmax = [](const std::vector<double>& v) { return static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin()); };
    const auto kept = alm::experiment::curricula::finalists(screening, 8);
    std::size_t chosen = kept.front();  // the screened choice: the best of the 8 best by the screening states
    for (std::size_t k : kept)
      if (linear[k] > linear[chosen]) chosen = k;
    const auto kept32 = alm::experiment::curricula::finalists(half_screening, 8);
    std::size_t chosen32 = kept32.front();
    for (std::size_t k : kept32)
      if (half[k] > half[chosen32]) chosen32 = k;
    gap_ik += gap(argmax(by_ik)), gap_linear += gap(argmax(linear)), gap_screened += gap(chosen), gap_half += gap(chosen32);
    const auto a = ranks(full), b = ranks(linear);
    double d2 = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d2 += (a[i] - b[i]) * (a[i] - b[i]);
    spearman += (1 - 6 * d2 / (n * (static_cast<double>(n) * n - 1))) / sets;
  }
  std::printf(
      "max_uncertainty, %d sets of %d 7-DOF figure-eights: linearised previews against full movements Spearman %.3f (mean); the choice "
      "falls short of the full movements' best by %.3f of their range from previews by inverse kinematics, %.3f linearised, %.3f "
      "linearised and screened, %.3f from 32-state previews screened on 4; postures within %.2g rad of the inverse kinematics'\n",
      sets, n, spearman, gap_ik, gap_linear, gap_screened, gap_half, worst_q);
  EXPECT_GT(spearman, 0.8);
  EXPECT_LT(gap_screened, 0.25);
  EXPECT_LT(gap_half, 0.25);
  // a waypoint family needs no inverse kinematics: linear changes nothing, and says so
  const Resolved waypoints = resolve(Config::load(kArm, {"family.waypoint_range=0.3", "family.preview=linear", "curriculum=max_uncertainty"}));
  EXPECT_TRUE(std::any_of(waypoints.warnings.begin(), waypoints.warnings.end(),
                          [](const std::string& w) { return w.find("key 'family.preview'") != std::string::npos; }));
  const auto wide = Config::load(kConfigs + "/arm7-reach.toml", {"family.target_box=[0.35, -0.2, 0.35, 0.5, 0.15, 0.6]", "family.preview=linear"});
  const std::string m = config_error([&] { resolve(wide); });
  std::printf("%s\n", m.c_str());
  EXPECT_NE(m.find("key 'family.preview'"), std::string::npos) << m;
}

// family.screen's finalists: the largest screening scores, equals in candidate order, NaN last,
// returned in candidate order.
TEST_F(Family, ScreeningKeepsTheLargestScoresInCandidateOrder) {
  using alm::experiment::curricula::finalists;
  const std::vector<double> s = {0.2, std::nan(""), 0.9, 0.5, 0.9, 0.1};
  EXPECT_EQ(finalists(s, 2), (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(finalists(s, 3), (std::vector<std::size_t>{2, 3, 4}));
  EXPECT_EQ(finalists(s, 6), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(finalists(s, 10).size(), 6u);
  EXPECT_EQ(finalists({0.3, 0.3, 0.3}, 2), (std::vector<std::size_t>{0, 1}));
}

}  // namespace
