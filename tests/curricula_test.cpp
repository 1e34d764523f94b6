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

// family.score_states is what a score reads of each candidate: info_gain scores every candidate
// on that many of its states, and with family.screen first on an eighth of them against every
// fourth reference state, then the finalists on all of them against the whole reference.
class Recording final : public alm::learn::Learner {
 public:
  explicit Recording(std::unique_ptr<alm::learn::Learner> l) : l_(std::move(l)) {}
  std::string kind() const override { return l_->kind(); }
  int n_in() const override { return l_->n_in(); }
  int n_out() const override { return l_->n_out(); }
  Eigen::VectorXd update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) override { return l_->update(x, y); }
  alm::learn::Prediction predict(const Eigen::VectorXd& x) const override { return l_->predict(x); }
  std::vector<int> size() const override { return l_->size(); }
  int total_size() const override { return l_->total_size(); }
  std::string size_unit() const override { return l_->size_unit(); }
  alm::learn::Diagnostics diagnostics() const override { return l_->diagnostics(); }
  void save(const std::string& path, const std::string& format) const override { l_->save(path, format); }
  std::vector<std::pair<std::string, std::string>> formats() const override { return l_->formats(); }
  std::unique_ptr<alm::learn::Learner> clone() const override { return std::make_unique<Recording>(l_->clone()); }
  std::vector<alm::learn::InformationGain> information_gain(const std::vector<alm::learn::Samples>& c,
                                                            const Eigen::MatrixXd& reference) const override {
    std::vector<long> columns;
    for (const auto& b : c) columns.push_back(static_cast<long>(b.x.cols()));
    calls.push_back({columns, static_cast<long>(reference.cols())});
    return l_->information_gain(c, reference);
  }
  struct Call {
    std::vector<long> batch_columns;
    long reference_columns;
  };
  mutable std::vector<Call> calls;

 private:
  std::unique_ptr<alm::learn::Learner> l_;
};

TEST_F(Curricula, ScoreStatesIsWhatInfoGainReadsOfEachCandidate) {
  const Resolved r = resolve(Config::load(kArm, {"learner=ssgp", "family.waypoint_range=0.3", "family.heldout=12"}));
  Recording model(make_learner(r.config, 2));
  for (std::size_t k = 0; k < r.movement.size(); k += 10) {
    const auto& p = r.movement[k];
    Eigen::VectorXd x(6);
    x << p.q, p.qd, p.qdd;
    model.update(x, r.plant->inverse_dynamics(p.q, p.qd, p.qdd));
  }
  std::vector<Candidate> candidates;
  for (std::size_t k = 0; k < r.family_heldout.size(); ++k) candidates.push_back({{0.1 * static_cast<double>(k)}, r.family_heldout[k], nullptr, 0});
  const Eigen::MatrixXd reference = Eigen::MatrixXd::Random(6, 40) * 0.1;
  for (const long states : {64L, 32L}) {
    Spec s = r.config.spec();
    s.curriculum = "info_gain";
    s.family.score_states = states;
    s.family.screen = 0;
    auto full = make_curriculum(s, 1);
    full->set_reference(reference);
    model.calls.clear();
    full->choose(candidates, model);
    ASSERT_EQ(model.calls.size(), 1u);
    EXPECT_EQ(model.calls[0].batch_columns, std::vector<long>(candidates.size(), states));
    EXPECT_EQ(model.calls[0].reference_columns, 40);
    s.family.screen = 4;
    auto screened = make_curriculum(s, 1);
    screened->set_reference(reference);
    model.calls.clear();
    const Choice choice = screened->choose(candidates, model);
    ASSERT_EQ(model.calls.size(), 2u);
    EXPECT_EQ(model.calls[0].batch_columns, std::vector<long>(candidates.size(), states / 8));
    EXPECT_EQ(model.calls[0].reference_columns, 10);
    EXPECT_EQ(model.calls[1].batch_columns, std::vector<long>(4, states));
    EXPECT_EQ(model.calls[1].reference_columns, 40);
    EXPECT_LT(choice.index, candidates.size());
  }
}

}  // namespace
