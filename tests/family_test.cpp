// Task families: a configuration may describe movements around its own; K held-out members are
// scored after every trial and never practised; a curriculum chooses what each trial practises.
// A family adds scoring only: with the fixed curriculum a run does what it did without one. The
// curricula alone: curricula_test.cpp; family_choices.csv's reader: family_choices_test.cpp.
#include "experiment_fixture.hpp"

#include <alm/experiment/family_choices.hpp>
#include <alm/experiment/resolve.hpp>
#include <alm/learn/lwpr_learner.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "curricula/curricula.hpp"  // experiment/src: the screening
#include "curriculum.hpp"           // experiment/src: the scores the curricula choose by
#include "family.hpp"               // experiment/src: members and their previews
#include "tracking.hpp"             // experiment/src: the held-out movements followed on a twin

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
  for (const auto& m : f1.practice) EXPECT_TRUE(m.movement.empty());
  for (const Resolved* r : {&r1, &c1}) {
    ASSERT_GE(r->practice.size(), 3u);
    EXPECT_FALSE(r->practice[0].movement.empty());
    EXPECT_FALSE(same(r->practice[0].movement, r->practice[1].movement));
    EXPECT_FALSE(same(r->practice[0].movement, r1.movement));
  }
  EXPECT_FALSE(same(r1.practice[0].movement, r2.practice[0].movement));  // the run's seed varies what is practised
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
  // the choice is one of the family's members, the candidate of the largest score among those
  // it saw, and a run makes it the same way twice
  FamilyChoice seen;
  const auto chosen = r.choose(1, *taught, *r.plant, NAN, seen, false).movement;
  EXPECT_FALSE(same(chosen, r.movement));
  ASSERT_EQ(seen.points.size(), 6u);
  ASSERT_EQ(seen.scores.size(), 6u);
  ASSERT_EQ(seen.previews.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_LE(seen.scores[k], seen.scores[seen.chosen]) << k;
    EXPECT_DOUBLE_EQ(seen.scores[k], uncertainty(seen.previews[k], *taught)) << k;
  }
  EXPECT_LT(*std::min_element(seen.scores.begin(), seen.scores.end()), seen.scores[seen.chosen]);  // a real choice, not a tie
  EXPECT_NEAR(chosen.front().q[0], seen.previews[seen.chosen].front().q[0], 1e-12);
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

// The held-out movements are followed on a twin of the plant: the true model with the low gains
// is the limit, the high-gain PD alone is worse, and the low gains without a model worse still;
// a run reports all three and the bound's coverage on the held-out states.
TEST_F(Family, HeldOutMovementsAreTrackedWithTheLearnedModelTheTrueOneAndThePdAlone) {
  const auto c = Config::load(kArm, {"max_trials=2", "family.waypoint_range=0.2", "family.heldout=3", "curriculum=random"});
  const Resolved r = resolve(c);
  const Spec& s = r.config.spec();
  const TrackingGains gains{alm::control::PidGains::pd(2, s.arm.kp, s.arm.kd),
                            alm::control::PidGains::pd(2, s.explore.completion.kp, s.explore.completion.kd)};
  auto twin = make_plant(r.config);
  const auto empty = make_learner(r.config, 2);
  const double truth = track(*twin, r.family_heldout[0], s.dt, TrackingLaw::truth, gains, nullptr);
  const double pd = track(*twin, r.family_heldout[0], s.dt, TrackingLaw::pid, gains, nullptr);
  const double unlearned = track(*twin, r.family_heldout[0], s.dt, TrackingLaw::learned, gains, empty.get());
  EXPECT_LT(truth, 0.01);
  EXPECT_LT(truth, pd);
  EXPECT_LT(pd, unlearned);
  EXPECT_EQ(track(*twin, r.family_heldout[0], s.dt, TrackingLaw::truth, gains, nullptr), truth);  // the twin starts afresh each time

  const auto a = run_in(path("tracked"), c);
  const auto& j = a.summary;
  ASSERT_EQ(j["tracking_family"].size(), j["trials"].get<std::size_t>());
  for (const auto& t : j["tracking_family"]) EXPECT_GT(t.get<double>(), j["tracking_family_true"].get<double>());
  EXPECT_LT(j["tracking_family_true"].get<double>(), j["tracking_family_pid"].get<double>());
  for (const char* k : {"bounded", "1sigma", "2sigma"}) {
    EXPECT_GE(j["coverage_family"][k].get<double>(), 0.0) << k;
    EXPECT_LE(j["coverage_family"][k].get<double>(), 1.0) << k;
  }
  EXPECT_LE(j["coverage_family"]["1sigma"].get<double>(), j["coverage_family"]["2sigma"].get<double>());
  ASSERT_EQ(j["family_points"].size(), j["trials"].get<std::size_t>());
  for (const auto& u : j["family_points"]) EXPECT_EQ(u.size(), 6u);  // three waypoints of two angles
}

// track_every thins the trackings out; the last trial is always tracked.
TEST_F(Family, TrackEveryTracksEveryNthTrialAndTheLast) {
  const auto c = Config::load(kArm, {"max_trials=3", "family.waypoint_range=0.2", "family.heldout=2", "curriculum=random", "family.track_every=2",
                                     "arm.nmse_threshold=1e-9"});
  const auto a = run_in(path("every2"), c);
  const auto& t = a.summary["tracking_family"];
  ASSERT_EQ(t.size(), 3u);
  EXPECT_TRUE(t[0].is_null());
  EXPECT_TRUE(t[1].is_number());
  EXPECT_TRUE(t[2].is_number());
}

TEST_F(Family, HeldOutMembersThatAreTheSameMovementAreRefused) {
  // a range far below what tells two movements apart gives one movement K times
  const auto c = Config::load(kArm, {"family.waypoint_range=1e-13", "family.heldout=5"});
  const std::string m = config_error([&] { run_in(path("same"), c); });
  EXPECT_NE(m.find("--set family.heldout: key 'family.heldout': 5 held-out movements, but the family gives only 1 distinct one among them"), std::string::npos)
      << m;
  EXPECT_FALSE(fs::exists(path("same")));
  // left at its default, the key is named with the file it was not set in
  const auto d = Config::load(kArm, {"family.waypoint_range=1e-13"});
  const std::string md = config_error([&] { run_in(path("same-default"), d); });
  EXPECT_EQ(md.rfind(kArm + ": key 'family.heldout' (default): 20 held-out movements", 0), 0u) << md;
  EXPECT_FALSE(fs::exists(path("same-default")));
}

// Every adaptive choice is recorded (family_choices.csv: each candidate's score and point, the one
// chosen) and shown to an observer; a curriculum that reads no movement has its candidates
// previewed for a watcher only, and a watcher changes nothing the run computes.
TEST_F(Family, EveryAdaptiveChoiceIsRecordedWithEachCandidatesScore) {
  for (const char* curriculum : {"info_gain", "info_gain_weighted", "info_gain_rate", "learning_progress"}) {
    const auto c = Config::load(kArm, {"family.waypoint_range=0.3", "family.heldout=2", std::string("curriculum=") + curriculum,
                                       "family.candidates=5", "family.reference=2", "max_trials=3", "arm.nmse_threshold=1e-9"});
    const std::string quiet = path(std::string(curriculum) + "_quiet"), watched = path(std::string(curriculum) + "_watched");
    run_in(quiet, c);
    std::vector<FamilyChoice> seen;
    RunOptions o;
    o.out_dir = watched;
    o.on_choice = [&](const FamilyChoice& f) { seen.push_back(f); };
    run(c, o);
    EXPECT_EQ(alm::io::read_file(quiet + "/steps.csv"), alm::io::read_file(watched + "/steps.csv")) << curriculum;
    const std::string csv = alm::io::read_file(quiet + "/family_choices.csv");
    EXPECT_EQ(csv, alm::io::read_file(watched + "/family_choices.csv")) << curriculum;
    ASSERT_EQ(seen.size(), 3u) << curriculum;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "trial,candidate,chosen,score,u1,u2,u3,u4,u5,u6");
    std::vector<int> chosen(4, 0);
    int rows = 0;
    while (std::getline(in, line)) {
      int trial = 0, candidate = 0, was = 0;
      ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%d,", &trial, &candidate, &was), 3) << line;
      ASSERT_GE(trial, 1);
      ASSERT_LE(trial, 3);
      chosen[static_cast<std::size_t>(trial)] += was;
      const FamilyChoice& f = seen[static_cast<std::size_t>(trial - 1)];
      EXPECT_EQ(f.trial, trial);
      EXPECT_EQ(was == 1, static_cast<std::size_t>(candidate - 1) == f.chosen) << line;
      ++rows;
    }
    EXPECT_EQ(rows, 15) << curriculum;
    for (int t = 1; t <= 3; ++t) EXPECT_EQ(chosen[static_cast<std::size_t>(t)], 1) << curriculum << " trial " << t;
    // read back by the one reader (the replay's, alm.load_run's): every number exactly as chosen
    const auto read = family_choices::read(quiet);
    ASSERT_EQ(read.size(), 3u) << curriculum;
    for (const auto& f : seen) {
      const FamilyChoice& r = read.at(f.trial);
      EXPECT_EQ(r.chosen, f.chosen) << curriculum;
      EXPECT_EQ(r.points, f.points) << curriculum;
      ASSERT_EQ(r.scores.size(), f.scores.size());
      for (std::size_t k = 0; k < f.scores.size(); ++k)
        EXPECT_TRUE(r.scores[k] == f.scores[k] || (std::isnan(r.scores[k]) && std::isnan(f.scores[k]))) << curriculum;
    }
    for (const auto& f : seen) {
      ASSERT_EQ(f.points.size(), 5u);
      ASSERT_EQ(f.previews.size(), 5u);
      for (const auto& p : f.previews) EXPECT_GT(p.size(), 100u) << curriculum;  // drawn for the watcher
      if (std::string(curriculum) != "learning_progress") {                      // the information-driven ones take the top score
        for (double s : f.scores) EXPECT_LE(s, f.scores[f.chosen]);
      }
    }
  }
}

// The adaptive curricula choose the same way on every run of a configuration.
TEST_F(Family, InfoGainAndLearningProgressRunTheSameTwice) {
  for (const char* curriculum : {"info_gain", "learning_progress"}) {
    const auto c = Config::load(kArm, {"family.waypoint_range=0.3", "family.heldout=2", std::string("curriculum=") + curriculum,
                                       "family.candidates=4", "family.reference=2", "max_trials=3", "arm.nmse_threshold=1e-9"});
    const std::string a = path(std::string(curriculum) + "_a"), b = path(std::string(curriculum) + "_b");
    const auto ra = run_in(a, c);
    run_in(b, c);
    EXPECT_EQ(alm::io::read_file(a + "/steps.csv"), alm::io::read_file(b + "/steps.csv")) << curriculum;
    EXPECT_EQ(ra.summary["curriculum"], curriculum);
    EXPECT_EQ(ra.summary["family_points"].size(), 3u);
  }
}

// The particle's family: each trial goes from its member's start; the run ends when the held-out
// members are learned; a member whose goal is its start is refused; the ranges are the particle's.
TEST_F(Family, TheParticlesStartsAndGoalsAreAFamily) {
  const std::string particle = kConfigs + "/particle.toml";
  const auto c = Config::load(particle, {"family.start_range=2", "family.goal_range=2", "family.heldout=4", "curriculum=cover", "max_trials=4"});
  const auto a = run_in(path("particle"), c);
  const auto& j = a.summary;
  ASSERT_TRUE(j.contains("nmse_family"));
  EXPECT_FALSE(j.contains("tracking_family"));  // tracking is the arm's
  EXPECT_DOUBLE_EQ(j["family_threshold"].get<double>(), 0.01);
  const auto& points = j["family_points"];
  ASSERT_EQ(points.size(), j["trials"].get<std::size_t>());
  // the first step of each trial after the first (trial 1 starts with the initial cloud) is at its member's start
  const Spec& s = c.spec();
  alm::experiment::StepsReader in(path("particle/steps.csv"));
  alm::experiment::StepRecord r;
  int seen = 1;
  while (in.next(r)) {
    if (r.trial <= seen) continue;
    seen = r.trial;
    const double u = points[static_cast<std::size_t>(r.trial - 1)][0].get<double>();
    EXPECT_NEAR(r.q[0], s.plant.x0 + (2 * u - 1) * 2.0, 1e-12) << "trial " << r.trial;
  }
  EXPECT_EQ(seen, j["trials"].get<int>());
  // goals all within goal.tol_x = 0.1 m of the start: nothing to move; ranges that are not the particle's
  std::string m = config_error([&] { run_in(path("never"), Config::load(particle, {"family.goal_range=0.04", "plant.x0=0", "goal.x=0.05"})); });
  EXPECT_NE(m.find("key 'family.goal_range': its held-out member"), std::string::npos) << m;
  EXPECT_NE(m.find("within goal.tol_x of its start"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(path("never")));
  m = config_error([&] { Config::load(kArm, {"family.start_range=1"}); });
  EXPECT_NE(m.find("key 'family.start_range' varies the particle's start or goal"), std::string::npos) << m;
}

// A candidate with a Cartesian path is previewed at about 256 states of the same movement (its
// inverse kinematics solved there only), standing for the full movement's samples.
TEST_F(Family, APreviewIsTheMovementAtFewerStates) {
  const auto c = Config::load(kConfigs + "/arm7.toml", {"family.center_range=[0.03, 0.03, 0.03]", "family.heldout=2"});
  const Resolved r = resolve(c);
  const alm::experiment::Family family(r.config, *r.plant);
  const std::vector<double> u(family.dims(), 0.3);
  const auto full = make_member(family, u, "candidate", *r.plant), preview = preview_member(family, u, "candidate", *r.plant, 256);
  EXPECT_EQ(preview.samples, full.movement.size());
  EXPECT_GE(preview.movement.size(), 256u);
  EXPECT_LE(preview.movement.size(), 300u);
  // at the same times the joints agree with the full movement's (the path is the same; the
  // redundant arm's posture may drift a little between coarser inverse-kinematics steps)
  const double dt = r.config.spec().dt;
  double worst = 0;
  for (const auto& p : preview.movement) {
    const auto k = static_cast<std::size_t>(std::lround(p.t / dt));
    if (k >= full.movement.size()) continue;  // the coarse sampling may end one coarse step past the movement's end
    worst = std::max(worst, (p.q - full.movement[k].q).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 0.05) << "rad";
}

}  // namespace
