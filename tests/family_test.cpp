// Task families: a configuration may describe movements around its own; K held-out members are
// scored after every trial and never practised; a curriculum chooses what each trial practises.
// A family adds scoring only: with the fixed curriculum a run does what it did without one.
#include "experiment_fixture.hpp"

#include <alm/experiment/resolve.hpp>
#include <alm/learn/lwpr_learner.hpp>

#include "curriculum.hpp"  // experiment/src: the scores the curricula choose by

namespace {

class Family : public Experiment {};

bool same(const std::vector<alm::control::TrajectoryPoint>& a, const std::vector<alm::control::TrajectoryPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].q != b[k].q) return false;
  return true;
}

const std::string kArm = kConfigs + "/arm2.toml";

RunResult run_in(const std::string& dir, const Config& c) {
  RunOptions o;
  o.out_dir = dir;
  return run(c, o);
}

TEST_F(Family, KeysAreCheckedAgainstTheMovementTheyVary) {
  std::string m = config_error([&] { Config::load(kArm, {"family.center_range=[0.1, 0.1, 0.1]"}); });
  EXPECT_NE(m.find("--set family.center_range: key 'family.center_range' varies an arm movement of kind figure8"), std::string::npos) << m;
  m = config_error([&] { Config::load(kArm, {"curriculum=random"}); });
  EXPECT_NE(m.find("key 'curriculum' = random chooses among the movements of a family"), std::string::npos) << m;
  m = config_error([&] { Config::load(kArm, {"family.waypoint_range=-0.1"}); });
  EXPECT_NE(m.find("key 'family.waypoint_range' must be >= 0 and finite"), std::string::npos) << m;
  m = config_error([&] { Config::load(kArm, {"family.heldout=0", "family.waypoint_range=0.1"}); });
  EXPECT_NE(m.find("key 'family.heldout' must be from 1 to 1000"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm7-reach.toml", {"family.target_box=[0.3, 0.0, 0.5, 0.3, 0.2, 0.6]"}); });
  EXPECT_NE(m.find("key 'family.target_box' is an empty box: along x"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm7.toml", {"family.size_range=[0.1]"}); });
  EXPECT_NE(m.find("key 'family.size_range' needs 2 half-widths"), std::string::npos) << m;
}

TEST_F(Family, AFamilyOnlyAddsScoringToAFixedRun) {
  const auto plain = Config::load(kArm, {"max_trials=2", "seed=4"});
  const auto family = Config::load(kArm, {"max_trials=2", "seed=4", "family.waypoint_range=0.2", "family.heldout=5"});
  const auto a = run_in(path("plain"), plain), b = run_in(path("family"), family);
  // the same steps and model; trials.csv differs only in whether a trial learned the task (with a
  // family, the task is the family)
  for (const char* f : {"steps.csv", "model.alm"}) EXPECT_EQ(alm::io::read_file(path("plain/") + f), alm::io::read_file(path("family/") + f)) << f;
  auto without_ends = [](std::string t) {
    for (const char* e : {",1,tracked,", ",0,continue,"}) {
      for (std::size_t p = t.find(e); p != std::string::npos; p = t.find(e)) t.replace(p, std::string(e).size(), ",?,");
    }
    return t;
  };
  EXPECT_EQ(without_ends(alm::io::read_file(path("plain/trials.csv"))), without_ends(alm::io::read_file(path("family/trials.csv"))));
  EXPECT_FALSE(a.summary.contains("nmse_family"));
  ASSERT_TRUE(b.summary.contains("nmse_family"));
  ASSERT_EQ(b.summary["nmse_family"].size(), b.summary["trials"].get<std::size_t>());
  for (std::size_t t = 0; t < b.summary["nmse_family"].size(); ++t) {
    const double median = b.summary["nmse_family"][t].get<double>(), worst = b.summary["nmse_family_worst"][t].get<double>();
    EXPECT_GT(median, 0.0);
    EXPECT_LE(median, worst);
  }
  EXPECT_EQ(b.summary["curriculum"], "fixed");
  // the model learned one movement; the family around it is scored worse than the movement itself
  EXPECT_GT(b.summary["nmse_family"].back().get<double>(), b.summary["nmse_task"].back().get<double>());
}

TEST_F(Family, CurriculaPractiseMembersAndTheHeldOutSetDependsOnTheFamilySeedAlone) {
  auto config = [](const std::string& curriculum, int seed, int family_seed) {
    return Config::load(kArm, {"max_trials=3", "seed=" + std::to_string(seed), "family.waypoint_range=0.25", "family.heldout=4",
                               "curriculum=" + curriculum, "family.seed=" + std::to_string(family_seed), "arm.nmse_threshold=1e-6"});
  };
  const Resolved r1 = resolve(config("random", 1, 7)), r2 = resolve(config("random", 2, 7)), r3 = resolve(config("random", 1, 8));
  const Resolved c1 = resolve(config("cover", 1, 7)), f1 = resolve(config("fixed", 1, 7));
  ASSERT_EQ(r1.family_heldout.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_TRUE(same(r1.family_heldout[k], r2.family_heldout[k])) << k;   // the run's seed: the same held-out set
    EXPECT_TRUE(same(r1.family_heldout[k], c1.family_heldout[k])) << k;   // every curriculum: the same held-out set
    EXPECT_FALSE(same(r1.family_heldout[k], r3.family_heldout[k])) << k;  // another family seed: another set
  }
  // fixed practises the configured movement; random and cover a member per trial, each different
  for (const auto& m : f1.practice) EXPECT_TRUE(m.empty());
  for (const Resolved* r : {&r1, &c1}) {
    ASSERT_GE(r->practice.size(), 3u);
    EXPECT_FALSE(r->practice[0].empty());
    EXPECT_FALSE(same(r->practice[0], r->practice[1]));
    EXPECT_FALSE(same(r->practice[0], r1.movement));
  }
  EXPECT_FALSE(same(r1.practice[0], r2.practice[0]));  // the run's seed varies what is practised
  // a run practises them: the trials' movements start where the members start
  const auto result = run_in(path("random"), config("random", 1, 7));
  EXPECT_EQ(result.summary["trials"].get<int>(), 3);
  EXPECT_EQ(result.summary["family_curve"].size(), result.summary["task_curve"].size());
}

// max_uncertainty practises the member the model knows least: a movement it has learned scores
// below one it has never seen, a model that knows nothing scores 1 everywhere; the choice is
// made anew before every trial, the same for the same seed.
TEST_F(Family, MaxUncertaintyPractisesWhatTheModelKnowsLeast) {
  const auto c = Config::load(kArm, {"family.waypoint_range=0.4", "family.heldout=3", "curriculum=max_uncertainty", "family.candidates=6",
                                     "max_trials=2", "arm.nmse_threshold=1e-6", "seed=5"});
  const Resolved r = resolve(c);
  ASSERT_TRUE(static_cast<bool>(r.choose));
  EXPECT_TRUE(r.practice.empty());
  const auto fresh = make_learner(r.config, 2);
  EXPECT_DOUBLE_EQ(uncertainty(r.movement, *fresh), 1.0);
  // a model taught the configured movement's states knows them better than a held-out member's
  auto taught = make_learner(r.config, 2);
  for (int pass = 0; pass < 3; ++pass)
    for (std::size_t k = 0; k < r.movement.size(); k += 2) {
      const auto& p = r.movement[k];
      Eigen::VectorXd x(6);
      x << p.q, p.qd, p.qdd;
      taught->update(x, r.plant->inverse_dynamics(p.q, p.qd, p.qdd));
    }
  EXPECT_LT(uncertainty(r.movement, *taught), uncertainty(r.family_heldout[0], *taught));
  // the choice is one of the family's members, and a run makes it the same way twice
  const auto chosen = r.choose(1, *fresh, *r.plant);
  EXPECT_FALSE(same(chosen, r.movement));
  const auto a = run_in(path("mu_a"), c), b = run_in(path("mu_b"), c);
  EXPECT_EQ(alm::io::read_file(path("mu_a/steps.csv")), alm::io::read_file(path("mu_b/steps.csv")));
  EXPECT_EQ(a.summary["curriculum"], "max_uncertainty");
  EXPECT_EQ(a.summary["nmse_family"].size(), 2u);
}

TEST_F(Family, AFamilyTheArmCannotFollowIsRefusedBeforeAnythingIsWritten) {
  // figure-eights centred up to 2 m away from the 7-DOF arm's, most of them out of its reach
  const auto c = Config::load(kConfigs + "/arm7.toml", {"family.center_range=[2.0, 2.0, 2.0]"});
  const std::string m = config_error([&] { run_in(path("never"), c); });
  EXPECT_NE(m.find("--set family.center_range: key 'family.center_range': its held-out member "), std::string::npos) << m;
  EXPECT_NE(m.find("cannot be followed"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(path("never")));
}

}  // namespace
