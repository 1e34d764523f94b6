// The curricula on their own (make_curriculum, choose, practised), without a run: what each
// prefers among given candidates. Whole runs that choose by them: family_test.cpp.
#include "experiment_fixture.hpp"

#include <alm/experiment/resolve.hpp>

#include <map>
#include <string>
#include <vector>

#include "curriculum.hpp"  // experiment/src: make_curriculum, Candidate, Choice

namespace {

class Curricula : public Experiment {};

const std::string kArm = kConfigs + "/arm2.toml";

// learning_progress practises where the robot's error changes: a region whose error keeps falling
// is chosen far more often than one whose error stands still, once each has been tried.
TEST_F(Curricula, LearningProgressPractisesWhereTheErrorChanges) {
  Spec s;
  s.curriculum = "learning_progress";
  s.family.regions = 2;  // anchors: the Halton points 1/2 and 1/4
  auto lp = make_curriculum(s, 1);
  ASSERT_TRUE(lp->adaptive());
  const std::vector<Candidate> candidates{{{0.1}, {}, nullptr}, {{0.9}, {}, nullptr}};  // in the regions of 1/4 and 1/2
  const auto model = make_learner(Config::load(kArm, {}), 2);
  double falling = 1.0;
  int chose_falling = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t k = lp->choose(candidates, *model).index;
    if (k == 1) {
      falling *= 0.7;
      lp->practised(falling);
      if (trial >= 4) ++chose_falling;
    } else {
      lp->practised(0.3);
    }
  }
  EXPECT_GT(chose_falling, 40);  // of 56: the random share goes to the first candidate
}

// info_gain_rate weighs what a candidate would teach against what practising it costs: of two
// candidates with the same states, the one that stands for twice the samples teaches more
// (info_gain takes it) but less per sample (the variance it removes grows less than its samples:
// info_gain_rate takes the other).
TEST_F(Curricula, InfoGainRateWeighsWhatACandidateTeachesByItsSamples) {
  const Resolved r = resolve(Config::load(kArm, {"learner=ssgp", "family.waypoint_range=0.3", "family.heldout=2"}));
  auto model = make_learner(r.config, 2);
  auto state = [](const alm::control::TrajectoryPoint& p) {
    Eigen::VectorXd x(6);
    x << p.q, p.qd, p.qdd;
    return x;
  };
  for (std::size_t k = 0; k < r.movement.size(); k += 10) model->update(state(r.movement[k]), r.plant->inverse_dynamics(r.movement[k].q, r.movement[k].qd, r.movement[k].qdd));
  const auto& member = r.family_heldout[0];
  Eigen::MatrixXd reference(6, 40);
  for (Eigen::Index c = 0; c < reference.cols(); ++c) reference.col(c) = state(member[static_cast<std::size_t>(c) * member.size() / 40]);
  const std::size_t n = member.size();
  const std::vector<Candidate> candidates{{{0.2, 0.2}, member, nullptr, n}, {{0.8, 0.8}, member, nullptr, 2 * n}};
  std::map<std::string, std::size_t> chosen;
  std::map<std::string, std::vector<double>> scores;
  for (const char* name : {"info_gain", "info_gain_rate"}) {
    Spec s = r.config.spec();
    s.curriculum = name;
    auto curriculum = make_curriculum(s, 2);
    ASSERT_EQ(curriculum->name(), name);
    curriculum->set_reference(reference);
    const Choice choice = curriculum->choose(candidates, *model);
    chosen[name] = choice.index;
    scores[name] = choice.scores;
  }
  EXPECT_EQ(chosen["info_gain"], 1u) << scores["info_gain"][0] << " " << scores["info_gain"][1];
  EXPECT_EQ(chosen["info_gain_rate"], 0u) << scores["info_gain_rate"][0] << " " << scores["info_gain_rate"][1];
  EXPECT_GT(scores["info_gain"][1], scores["info_gain"][0]);  // a real difference either way, not a tie
  EXPECT_GT(scores["info_gain_rate"][0], scores["info_gain_rate"][1]);
}

}  // namespace
