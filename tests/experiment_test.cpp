// Experiments: configurations are checked by key, runs are reproducible byte for byte, the run
// directory tells finished from unfinished, and the particle experiment reproduces the thesis's
// qualitative result. One file over 400 lines on purpose: every test is a whole run through
// run() on the same fixture (its temporary run directories), and they are read against each other.
#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>
#include <alm/experiment/sweep.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/learn/learner.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "experiment_fixture.hpp"

#include <alm/learn/novelty_scale.hpp>

namespace {

// Same config and seed, byte-identical steps.csv; different seeds differ.
TEST_F(Experiment, SameSeedSameStepsDifferentSeedsDiffer) {
  for (const char* name : {"particle.toml", "particle-random.toml"}) {
    std::vector<std::string> steps;
    for (const char* seed : {"seed=3", "seed=3", "seed=4"}) {
      RunOptions o;
      o.out_dir = path(std::string(name) + "." + std::to_string(steps.size()));
      run(Config::load(kConfigs + "/" + name, {seed}), o);
      steps.push_back(alm::io::read_file(o.out_dir + "/steps.csv"));
    }
    EXPECT_EQ(steps[0], steps[1]) << name;
    EXPECT_NE(steps[0], steps[2]) << name;
  }
  // the arm too, on a short movement
  std::vector<std::string> steps;
  for (const char* seed : {"seed=2", "seed=2", "seed=5"}) {
    RunOptions o;
    o.out_dir = path("arm." + std::to_string(steps.size()));
    run(Config::load(kConfigs + "/arm2.toml", {seed, "max_trials=2", "arm.durations=[0.3, 0.3]", "plant.max_force=100"}), o);
    steps.push_back(alm::io::read_file(o.out_dir + "/steps.csv"));
  }
  EXPECT_EQ(steps[0], steps[1]);
  EXPECT_NE(steps[0], steps[2]);
}

TEST_F(Experiment, RunDirectoryHoldsEveryOutputAndRefusesToMix) {
  RunOptions o;
  o.out_dir = path("run");
  const auto r = run(Config::load(kConfigs + "/particle.toml"), o);
  ASSERT_TRUE(r.complete);
  for (const char* f : {"config.toml", "steps.csv", "trials.csv", "summary.json", "model.alm"}) {
    EXPECT_TRUE(fs::exists(path(std::string("run/") + f))) << f;
  }
  EXPECT_FALSE(fs::exists(path("run/INCOMPLETE")));
  for (const char* key : {"reached_goal", "trials", "samples_total", "samples_exploration", "setpoints", "n_rfs", "nmse_all", "nmse_controlled",
                          "wall_seconds", "trusted_steps", "coverage_trusted", "false_trust", "rejected_updates", "nmse_task"}) {
    EXPECT_TRUE(r.summary.contains(key)) << key;
  }
  const std::string header = alm::io::read_file(path("run/steps.csv")).substr(0, 200);
  EXPECT_EQ(header.rfind("step,trial,time,q0,qd0,qdd_desired0,qdd_observed0,tau0,tau_predicted0,conf0,tau_before0,tau_true0,"
                         "trusted,mode,setpoint,rfs\n",
                         0),
            0u);
  // The calibration counts agree with steps.csv: every trusted row is a controlled step whose
  // bound passed theta, and the coverage is recomputed from its columns.
  long trusted = 0, within1 = 0, within2 = 0, over = 0;
  std::map<std::string, long> modes;
  {
    std::istringstream in(alm::io::read_file(path("run/steps.csv")));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> c;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
      ASSERT_EQ(c.size(), 16u);
      ++modes[c[13]];
      if (c[12] != "1") continue;
      EXPECT_EQ(c[13], "controlled");
      const double err = std::abs(std::stod(c[11]) - std::stod(c[8])), conf = std::stod(c[9]);
      EXPECT_LT(conf, 2.0);  // theta of particle.toml
      ++trusted;
      within1 += err <= conf;
      within2 += err <= 2 * conf;
      over += err > 2.0;
    }
  }
  EXPECT_GT(trusted, 100);
  EXPECT_EQ(r.summary["trusted_steps"].get<long>(), trusted);
  EXPECT_DOUBLE_EQ(r.summary["coverage_trusted"]["1sigma"].get<double>(), static_cast<double>(within1) / static_cast<double>(trusted));
  EXPECT_DOUBLE_EQ(r.summary["coverage_trusted"]["2sigma"].get<double>(), static_cast<double>(within2) / static_cast<double>(trusted));
  EXPECT_DOUBLE_EQ(r.summary["false_trust"].get<double>(), static_cast<double>(over) / static_cast<double>(trusted));
  // the summary's counts are steps.csv's rows by mode
  EXPECT_EQ(r.summary["samples_initial"].get<long>(), modes["initial"]);
  EXPECT_EQ(r.summary["samples_controlled"].get<long>(), modes["controlled"]);
  EXPECT_EQ(r.summary["samples_exploration"].get<long>(), modes["exploring"]);
  EXPECT_EQ(r.summary["samples_total"].get<long>(), modes["initial"] + modes["controlled"] + modes["exploring"]);
  EXPECT_EQ(modes.size(), 3u);
  // a second run into the same directory is refused
  EXPECT_THROW(run(Config::load(kConfigs + "/particle.toml"), o), std::runtime_error);
}

TEST_F(Experiment, AnInterruptedRunIsMarkedIncomplete) {
  std::atomic<bool> stop{true};  // as if SIGINT arrived before the first step
  RunOptions o;
  o.out_dir = path("stopped");
  o.stop = &stop;
  const auto r = run(Config::load(kConfigs + "/particle.toml"), o);
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(fs::exists(path("stopped/INCOMPLETE")));
  EXPECT_FALSE(fs::exists(path("stopped/summary.json")));
  EXPECT_NE(alm::io::read_file(path("stopped/INCOMPLETE")).find("interrupted"), std::string::npos);
}

// Over 10 seeds the active controller reaches the goal in one trial in at
// least 8, exploring more where the surface is most nonlinear, x in [-1, 3], than that third
// of the way from -6 to 6 would get by itself. (With the reference bound, which trusts young
// fields on the flanks, the median was 94 %; the calibrated bound also explores there.)
TEST_F(Experiment, ParticleReproducesTheThesisQualitatively) {
  int first_trial = 0;
  std::vector<double> in_region, random_trials;
  for (int seed = 1; seed <= 10; ++seed) {
    RunOptions o;
    o.out_dir = path("p" + std::to_string(seed));
    const auto r = run(Config::load(kConfigs + "/particle.toml", {"seed=" + std::to_string(seed)}), o);
    first_trial += r.summary["reached_goal"].get<bool>() && r.summary["trials"].get<int>() == 1;
    in_region.push_back(r.summary["exploration_in_x_-1_3"].get<double>());
    RunOptions b;
    b.out_dir = path("r" + std::to_string(seed));
    const auto rr = run(Config::load(kConfigs + "/particle-random.toml", {"seed=" + std::to_string(seed)}), b);
    random_trials.push_back(rr.summary["trials"].get<double>());
  }
  EXPECT_GE(first_trial, 8);
  EXPECT_GE(quantile(in_region, 0.5), 0.4);
  EXPECT_GT(quantile(random_trials, 0.5), 1.0);  // the baseline needs more trials
}

// The shifting setpoint algorithm (thesis section 4.1.1) reaches the particle's goal in
// at least 8 of 10 seeds, exploring (its forward model's clouds), and refuses bad parameters by key.
TEST_F(Experiment, ShiftingSetpointReachesTheParticlesGoal) {
  int reached = 0;
  for (int seed = 1; seed <= 10; ++seed) {
    RunOptions o;
    o.out_dir = path("ssa" + std::to_string(seed));
    const auto r = run(Config::load(kConfigs + "/particle.toml", {"strategy=shifting_setpoint", "seed=" + std::to_string(seed)}), o);
    reached += r.summary["reached_goal"].get<bool>();
    EXPECT_GT(r.summary["samples_exploration"].get<long>(), 0) << seed;
    EXPECT_GT(r.summary["setpoints"].get<long>(), 0) << seed;
  }
  EXPECT_GE(reached, 8);
  std::string m = config_error([&] { Config::load(kConfigs + "/particle.toml", {"strategy=shifting_setpoint", "shift.rate=1.5"}); });
  EXPECT_NE(m.find("'shift.rate' must be in (0, 1]"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/particle.toml", {"shift.width_tau=0"}); });
  EXPECT_NE(m.find("'shift.width_tau'"), std::string::npos) << m;
  RunOptions o;
  o.out_dir = path("ssa_arm");
  m = config_error([&] { run(Config::load(kConfigs + "/arm2.toml", {"strategy=shifting_setpoint"}), o); });
  EXPECT_NE(m.find("shifting_setpoint cannot explore the arm task"), std::string::npos) << m;
}

// Every exploration variant finishes the particle task; pure exploitation mostly does not.
TEST_F(Experiment, StrategyVariantsOfTheParticleTask) {
  for (const char* variant : {"explore.return=pid", "explore.until_confident=true", "confidence=interval"}) {
    RunOptions o;
    o.out_dir = path(std::string("v_") + variant);
    const auto r = run(Config::load(kConfigs + "/particle.toml", {variant}), o);
    EXPECT_TRUE(r.summary["reached_goal"].get<bool>()) << variant;
    EXPECT_GT(r.summary["samples_exploration"].get<long>(), 0) << variant;
  }
  int first_trial = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    RunOptions o;
    o.out_dir = path("none" + std::to_string(seed));
    const auto r = run(Config::load(kConfigs + "/particle.toml", {"strategy=none", "seed=" + std::to_string(seed)}), o);
    EXPECT_EQ(r.summary["samples_exploration"].get<long>(), 0);
    first_trial += r.summary["reached_goal"].get<bool>() && r.summary["trials"].get<int>() == 1;
  }
  EXPECT_LE(first_trial, 1) << "pure exploitation should mostly overshoot or get stuck in its first trial";
  // the particle does not do pid_completion, the arm no setpoint clouds
  RunOptions o;
  o.out_dir = path("wrong");
  EXPECT_NE(config_error([&] { run(Config::load(kConfigs + "/particle.toml", {"strategy=pid_completion"}), o); }).find("strategy"),
            std::string::npos);
  EXPECT_NE(config_error([&] { run(Config::load(kConfigs + "/arm2.toml", {"strategy=setpoint_cloud"}), o); }).find("strategy"), std::string::npos);
}

// A quick form (the 10-seed comparison is scripts/run's): on the arm, PID
// completion reaches the movement's nMSE threshold, random flailing with three times its
// samples does not.
TEST_F(Experiment, ArmActiveExplorationNeedsFewerSamplesThanFlailing) {
  for (int seed = 1; seed <= 2; ++seed) {
    RunOptions a;
    a.out_dir = path("arm_active" + std::to_string(seed));
    const auto ra = run(Config::load(kConfigs + "/arm2.toml", {"seed=" + std::to_string(seed)}), a);
    ASSERT_TRUE(ra.summary["reached_goal"].get<bool>()) << seed;
    const long needed = ra.summary["samples_to_threshold"].get<long>();
    // the learning curve on the task, checked every arm.eval_every samples within the trials
    // too, first falls below the threshold at samples_to_threshold
    const auto& curve = ra.summary["task_curve"];
    ASSERT_FALSE(curve.empty());
    long first_below = -1;
    for (const auto& point : curve) {
      if (point[1].get<double>() < 0.01) {
        first_below = point[0].get<long>();
        break;
      }
    }
    EXPECT_EQ(first_below, needed);
    EXPECT_EQ((needed - 100) % 500, 0) << needed;  // after the initial cloud, a check every 500 samples
    EXPECT_LT(curve.back()[1].get<double>(), 0.01);
    RunOptions b;
    b.out_dir = path("arm_random" + std::to_string(seed));
    const auto rb =
        run(Config::load(kConfigs + "/arm2-random.toml", {"seed=" + std::to_string(seed), "arm.flail_budget=" + std::to_string(3 * needed)}), b);
    EXPECT_TRUE(rb.summary["samples_to_threshold"].is_null()) << "seed " << seed << ": flailing reached it within 3x";
  }
}

// A viewer may change theta and the strategy between trials; trials.csv records what was in force.
TEST_F(Experiment, ThetaAndStrategyCanChangeBetweenTrials) {
  RunOptions o;
  o.out_dir = path("switch");
  std::vector<int> asked;
  o.between_trials = [&](int trial) {
    asked.push_back(trial);
    return trial == 2 ? std::vector<std::string>{"strategy=setpoint_cloud", "theta=1.5"} : std::vector<std::string>{};
  };
  const auto r = run(Config::load(kConfigs + "/particle.toml", {"strategy=none"}), o);  // pure exploitation fails trial 1
  ASSERT_GE(asked.size(), 1u);
  EXPECT_EQ(asked.front(), 2);
  const std::string trials = alm::io::read_file(path("switch/trials.csv"));
  EXPECT_NE(trials.find(",2,none\n"), std::string::npos) << trials;
  EXPECT_NE(trials.find(",1.5,setpoint_cloud\n"), std::string::npos) << trials;
  EXPECT_TRUE(r.summary["reached_goal"].get<bool>());
  EXPECT_GT(r.summary["samples_exploration"].get<long>(), 0);
}

// A strategy must suit its task, and one that gathers before the first trial (the
// arm's flailing) cannot start later: both are errors naming the key, not a silent fallback.
TEST_F(Experiment, AStrategyMustSuitItsTask) {
  RunOptions o;
  o.out_dir = path("mismatch");
  std::string m = config_error([&] { run(Config::load(kConfigs + "/particle.toml", {"strategy=pid_completion"}), o); });
  EXPECT_NE(m.find("key 'strategy': pid_completion cannot explore the particle task"), std::string::npos) << m;
  EXPECT_NE(m.find("setpoint_cloud, shifting_setpoint, random, none"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(path("mismatch")));  // found before anything is written
  m = config_error([&] { run(Config::load(kConfigs + "/arm2.toml", {"strategy=setpoint_cloud"}), o); });
  EXPECT_NE(m.find("setpoint_cloud cannot explore the arm task"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm2.toml", {"learner=gp"}); });
  EXPECT_NE(m.find("'learner'"), std::string::npos) << m;

  RunOptions later;
  later.out_dir = path("later");
  later.between_trials = [](int) { return std::vector<std::string>{"strategy=random"}; };
  m = config_error([&] { run(Config::load(kConfigs + "/arm2.toml", {"max_trials=3", "theta=1e-9"}), later); });
  EXPECT_NE(m.find("random gathers its data before the first trial; it cannot start at trial 2"), std::string::npos) << m;
  EXPECT_NE(alm::io::read_file(path("later/INCOMPLETE")).find("failed: "), std::string::npos);
}

// The arm task takes an arm with any number of joints; a model whose motors
// do not match the waypoints, or a start posture of the wrong size, is one message naming both.
TEST_F(Experiment, AThreeLinkArmLearnsItsMovementOnTheSameKeys) {
  RunOptions o;
  o.out_dir = path("arm3");
  const auto r = run(Config::load(kConfigs + "/arm3.toml"), o);
  EXPECT_TRUE(r.summary["reached_goal"].get<bool>());
  EXPECT_EQ(r.summary["n_rfs"].size(), 3u);
  EXPECT_LT(r.summary["nmse_task"].back().get<double>(), 0.01);
  const std::string steps = alm::io::read_file(path("arm3/steps.csv"));
  EXPECT_EQ(steps.rfind("step,trial,time,q0,q1,q2,qd0,", 0), 0u) << steps.substr(0, 80);

  // the two-link model with three-angle waypoints
  std::string m = config_error([&] { make_plant(Config::load(kConfigs + "/arm3.toml", {"plant.model=../models/arm2.xml"})); });
  EXPECT_NE(m.find("key 'plant.model'"), std::string::npos) << m;
  EXPECT_NE(m.find("has 2 motors; arm.waypoints (" + kConfigs + "/arm3.toml:20) has 3 angles"), std::string::npos) << m;
  // and with a start posture of the model's size, which used to be the message
  m = config_error([&] { make_plant(Config::load(kConfigs + "/arm3.toml", {"plant.model=../models/arm2.xml", "plant.q0=[0.0, 0.0, 0.0]"})); });
  EXPECT_NE(m.find("has 2 motors"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm3.toml", {"plant.q0=[0.0, 0.0]"}); });
  EXPECT_NE(m.find("key 'plant.q0' has 2 angles; arm.waypoints"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm3.toml", {"lwpr.norm_in=[1, 1, 4, 4, 20, 20]"}); });
  EXPECT_NE(m.find("lwpr.norm_in"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm2.toml", {"arm.waypoints=[[0.0, 0.0], [1.0, 1.0, 1.0]]"}); });
  EXPECT_NE(m.find("waypoint 2 has 3 angles, the first 2"), std::string::npos) << m;
  m = config_error([&] { make_plant(Config::load(kConfigs + "/arm3.toml", {"plant.engine=ode"})); });
  EXPECT_NE(m.find("'ode' is the two-link arm"), std::string::npos) << m;
}

// The 7-DOF arm learns its figure-eight (Cartesian path, inverse kinematics) and is
// scored on a held-out one; the movement family's bad input is refused, by key, before anything
// is written.
TEST_F(Experiment, TheSevenJointArmLearnsAFigureEightAndIsScoredOnAHeldOutOne) {
  RunOptions o;
  o.out_dir = path("arm7");
  const auto r = run(Config::load(kConfigs + "/arm7.toml", {"max_trials=4"}), o);
  EXPECT_TRUE(r.summary["reached_goal"].get<bool>()) << r.summary.dump();
  EXPECT_EQ(r.summary["n_rfs"].size(), 7u);
  EXPECT_LT(r.summary["nmse_task"].back().get<double>(), 0.01);
  ASSERT_EQ(r.summary["nmse_heldout"].size(), r.summary["nmse_task"].size());
  EXPECT_GT(r.summary["nmse_heldout"].back().get<double>(), r.summary["nmse_task"].back().get<double>());  // reported, not flattered
  // the last trial's tracking error per joint, whose norm is the trial's tracking_rmse
  const auto per_joint = r.summary["tracking_rmse_per_joint"].get<std::vector<double>>();
  ASSERT_EQ(per_joint.size(), 7u);
  double sq = 0;
  for (double e : per_joint) sq += e * e;
  EXPECT_NEAR(std::sqrt(sq), r.summary["tracking_rmse"].back().get<double>(), 1e-12);
  // the desired movement starts at the ready posture: the run's first recorded q is plant.q0
  const std::string steps = alm::io::read_file(path("arm7/steps.csv"));
  EXPECT_EQ(steps.rfind("step,trial,time,q0,q1,q2,q3,q4,q5,q6,qd0,", 0), 0u) << steps.substr(0, 80);
  // reaching movements on the same keys
  o.out_dir = path("arm7-reach");
  const auto reach = run(Config::load(kConfigs + "/arm7-reach.toml", {"max_trials=1"}), o);
  EXPECT_EQ(reach.summary["samples_total"].get<long>(), 100 + 6000);  // the initial cloud, then three targets and back, 1 s a leg
  EXPECT_EQ(reach.summary["nmse_heldout"].size(), 1u);

  auto refused = [&](const std::vector<std::string>& sets, const std::string& config = "arm7.toml") {
    o.out_dir = path("refused");
    const std::string m = config_error([&] { run(Config::load(kConfigs + "/" + config, sets), o); });
    EXPECT_FALSE(fs::exists(path("refused"))) << "written before the check: " << m;
    return m;
  };
  std::string m = refused({"arm.targets=[[1.5, 0.0, 0.5]]"}, "arm7-reach.toml");
  EXPECT_NE(m.find("key 'arm.targets'"), std::string::npos) << m;
  EXPECT_NE(m.find("the tip cannot reach"), std::string::npos) << m;
  m = refused({"arm.size=[0.6, 0.3]"});  // an eight larger than the arm's reach
  EXPECT_NE(m.find("key 'arm.size'"), std::string::npos) << m;
  m = refused({"arm.period=0.3"});  // almost seven times as fast: beyond the torque limits
  EXPECT_NE(m.find("key 'arm.period'"), std::string::npos) << m;
  EXPECT_NE(m.find("beyond its torque limit"), std::string::npos) << m;
  m = refused({"arm.site=wrist_camera"});
  EXPECT_NE(m.find("no site named 'wrist_camera'"), std::string::npos) << m;
  m = refused({"plant.q0=[0.0, 0.0, 0.0]"});  // three angles for a seven-joint model
  EXPECT_NE(m.find("has 7 motors; plant.q0 (--set plant.q0) has 3 angles"), std::string::npos) << m;
  m = refused({"plant.q0=[0.0, 0.0, 0.0]", "lwpr.norm_in=1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1"});  // with a learner for seven
  EXPECT_NE(m.find("key 'lwpr.norm_in'"), std::string::npos) << m;
  m = refused({"plant.model=../models/arm2.xml"});  // actuators that do not match the joints given
  EXPECT_NE(m.find("has 2 motors"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm7.toml", {"plant.q0=[]"}); });
  EXPECT_NE(m.find("key 'plant.q0' is needed for arm.movement = figure8"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm7.toml", {"plant.engine=ode"}); });
  EXPECT_NE(m.find("needs plant.engine = mujoco"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm7.toml", {"arm.center=[0.3, 0.0]"}); });
  EXPECT_NE(m.find("key 'arm.center' needs (x, y, z)"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm7-reach.toml", {"arm.targets=[]"}); });
  EXPECT_NE(m.find("key 'arm.targets' needs at least one target"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/arm2.toml", {"heldout.center=[0.3, 0.0, 0.5]"}); });
  EXPECT_NE(m.find("is for a Cartesian arm.movement"), std::string::npos) << m;
}

// pid_always tracks every step with the high gains: no step is controlled by the model, and
// it learns the movement as pid_completion does.
// A whole experiment with the sparse-spectrum GP: the arm reaches its threshold, the run writes
// the learner's own model file (and no other), that file loads as an SSGP model with the run's
// fit region, and the same seed gives the same steps and model, byte for byte.
TEST_F(Experiment, TheSparseSpectrumGpLearnsTheArmInAWholeRun) {
  for (int seed : {3}) {  // one seed: each run refits its hyper-parameters (seconds under the sanitizers)
    SCOPED_TRACE(seed);
    const auto config = Config::load(kConfigs + "/arm2.toml", {"learner=ssgp", "seed=" + std::to_string(seed)});
    RunOptions a, b;
    a.out_dir = path("ssgp_a" + std::to_string(seed));
    b.out_dir = path("ssgp_b" + std::to_string(seed));
    const auto r = run(config, a);
    run(config, b);
    EXPECT_TRUE(r.summary["reached_goal"].get<bool>());
    EXPECT_LT(r.summary["nmse_task"].back().get<double>(), 0.01);
    EXPECT_EQ(model_file(a.out_dir), a.out_dir + "/model.ssgp");
    EXPECT_FALSE(fs::exists(a.out_dir + "/model.alm"));
    const auto model = alm::learn::load(model_file(a.out_dir));
    EXPECT_EQ(model->kind(), "ssgp");
    EXPECT_EQ(model->n_in(), 6);
    EXPECT_EQ(model->n_out(), 2);
    EXPECT_NE(alm::io::read_file(a.out_dir + "/config.toml").find("fit_region = "), std::string::npos);
    for (const char* f : {"steps.csv", "trials.csv", "model.ssgp"})
      EXPECT_EQ(alm::io::read_file(a.out_dir + "/" + f), alm::io::read_file(b.out_dir + "/" + f)) << f;
  }
}

// With [novelty] the run's learner is the learner under its novelty scale: the model file and
// its scale beside it, loaded back together, the same seed giving the same steps, model and
// scale, byte for byte; and the bound it reports on the held-out family is never narrower than
// the learner's own.
TEST_F(Experiment, ANoveltyScaledLearnerRunsAndIsSavedWithItsScale) {
  const auto config = Config::load(kConfigs + "/arm2.toml", {"learner=ssgp", "seed=2", "novelty.rate=0.05", "novelty.segment=200",
                                                             "family.waypoint_range=0.3", "curriculum=random", "max_trials=2",
                                                             "family.heldout=3", "family.track_every=0",
                                                             // fewer features than the defaults and one fit at the start: the scale is what is tested
                                                             "ssgp.features=200", "ssgp.refit_until=0"});
  RunOptions a, b;
  a.out_dir = path("novelty_a");
  b.out_dir = path("novelty_b");
  run(config, a);
  run(config, b);
  ASSERT_EQ(model_file(a.out_dir), a.out_dir + "/model.ssgp");
  ASSERT_TRUE(fs::exists(a.out_dir + "/model.ssgp.novelty"));
  for (const char* f : {"steps.csv", "trials.csv", "model.ssgp", "model.ssgp.novelty"})
    EXPECT_EQ(alm::io::read_file(a.out_dir + "/" + f), alm::io::read_file(b.out_dir + "/" + f)) << f;
  const auto model = alm::learn::load(model_file(a.out_dir));
  const auto* scaled = dynamic_cast<const alm::learn::NoveltyScaled*>(model.get());
  ASSERT_NE(scaled, nullptr);
  EXPECT_EQ(model->kind(), "ssgp");
  std::int64_t scored = 0;
  for (auto n : scaled->scored()) scored += n;
  EXPECT_GT(scored, 1000);
  EXPECT_GE(scaled->scale().minCoeff(), 1.0);
  const Eigen::VectorXd x = (Eigen::VectorXd(6) << 0.3, -0.2, 0.5, 0.1, 1.0, -2.0).finished();
  const auto p = scaled->predict(x), q = scaled->inner().predict(x);
  EXPECT_EQ(p.y, q.y);
  for (int d = 0; d < 2; ++d) EXPECT_GE(p.conf[d], q.conf[d]);
}

TEST_F(Experiment, PidAlwaysNeverTrustsTheModel) {
  RunOptions o;
  o.out_dir = path("always");
  const auto r = run(Config::load(kConfigs + "/arm2.toml", {"strategy=pid_always"}), o);
  EXPECT_EQ(r.summary["samples_controlled"].get<long>(), 0);
  EXPECT_EQ(r.summary["trusted_steps"].get<long>(), 0);
  EXPECT_EQ(r.summary["samples_high_gain"].get<long>(), r.summary["samples_exploration"].get<long>());
  ASSERT_EQ(r.summary["peak_torque"].size(), 2u);
  EXPECT_GT(r.summary["peak_torque"][0].get<double>(), 1.0);
  EXPECT_LE(r.summary["peak_torque"][0].get<double>(), 20.0);  // plant.max_force
  EXPECT_GT(r.summary["samples_exploration"].get<long>(), 2000);
  EXPECT_TRUE(r.summary["reached_goal"].get<bool>());
  const std::string trials = alm::io::read_file(path("always/trials.csv"));
  EXPECT_NE(trials.find(",pid_always\n"), std::string::npos) << trials;
}

TEST_F(Experiment, SweepPlansTheGridAndTabulatesMediansAndQuartiles) {
  const auto sweep = write(
      "s.toml", "seeds = 3\n[[group]]\nname = \"a\"\nconfig = \"" + kConfigs + "/particle.toml\"\n[grid]\n\"explore.cloud_size\" = [50, 100]\n");
  const auto plan = plan_sweep(sweep, path("sw"));
  ASSERT_EQ(plan.runs.size(), 6u);
  ASSERT_EQ(plan.groups.size(), 2u);
  EXPECT_EQ(plan.runs[0].sets.back(), "seed=1");
  std::vector<nlohmann::json> summaries;
  for (int i = 0; i < 6; ++i) summaries.push_back({{"trials", i + 1}, {"reached_goal", i % 2 == 0}});
  const auto t = tabulate(plan, summaries);
  ASSERT_EQ(t.rows.size(), 2u);
  const auto m = std::find(t.metrics.begin(), t.metrics.end(), "trials") - t.metrics.begin();
  EXPECT_DOUBLE_EQ(t.rows[0].median[static_cast<std::size_t>(m)], 2.0);  // of 1, 2, 3
  EXPECT_DOUBLE_EQ(t.rows[0].q25[static_cast<std::size_t>(m)], 1.5);
  EXPECT_DOUBLE_EQ(t.rows[1].q75[static_cast<std::size_t>(m)], 5.5);  // of 4, 5, 6
  EXPECT_NE(t.markdown().find("| reached_goal | 2/3 | 1/3 |"), std::string::npos) << t.markdown();
  EXPECT_NE(t.markdown().find("| trials | 2 [1.5, 2.5] | 5 [4.5, 5.5] |"), std::string::npos) << t.markdown();
  // rounded for reading: whole numbers from 100 on, three significant digits below
  std::vector<nlohmann::json> big;
  for (int i = 0; i < 6; ++i) big.push_back({{"samples_total", 2223.5 + 1000 * i}, {"nmse_all", 0.0057123 * (i + 1)}});
  const std::string md = tabulate(plan, big).markdown();
  EXPECT_NE(md.find("| samples_total | 3224 [2724, 3724] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| nmse_all | 0.0114 [0.00857, 0.0143] |"), std::string::npos) << md;
  EXPECT_NE(config_error([&] { plan_sweep(write("bad.toml", "seeds = 2\nfoo = 1\n"), path("x")); }).find("'foo'"), std::string::npos);
  EXPECT_NE(config_error([&] { plan_sweep(write("nogroup.toml", "seeds = 2\n"), path("x")); }).find("[[group]]"), std::string::npos);
}

}  // namespace
