// Any robot out of the box: what a run derives from the model and the movement where the
// configuration is silent (the control step, the PD gains, the learners' scaling, field size and
// fit region), each with its origin, checked against oracles computed here from the plant and the
// movement; and configurations that cannot work refused before anything is written, naming the key.
#include <alm/experiment/config.hpp>
#include <alm/experiment/resolve.hpp>
#include <alm/experiment/run.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/lwpr.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

#include "test_support.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace alm::experiment;
namespace fs = std::filesystem;

const std::string kUntuned = std::string(ALM_SOURCE_DIR) + "/examples/untuned";

std::string config_error(const std::function<void()>& f) { return alm::test::error_of<ConfigError>(f); }

std::vector<double> numbers(const std::string& text) {
  std::vector<double> v;
  std::string t = text;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  for (std::string w; in >> w;) v.push_back(w == "inf" ? INFINITY : w == "-inf" ? -INFINITY : std::stod(w));
  return v;
}

// Every movement state as (q, qd, qdd).
std::vector<Eigen::VectorXd> states(const std::vector<alm::control::TrajectoryPoint>& movement) {
  std::vector<Eigen::VectorXd> x;
  for (const auto& p : movement) {
    Eigen::VectorXd s(3 * p.q.size());
    s << p.q, p.qd, p.qdd;
    x.push_back(s);
  }
  return x;
}

class Resolve : public alm::test::TempDirTest {
 protected:
  // run() refuses before it writes anything: the run directory is never created
  void expect_refused_before_writing(const Config& c, const std::string& says) {
    RunOptions o;
    o.out_dir = path("never");
    const std::string m = config_error([&] { run(c, o); });
    EXPECT_NE(m.find(says), std::string::npos) << m;
    EXPECT_FALSE(fs::exists(o.out_dir));
  }
};

TEST_F(Resolve, TheControlStepIsTheModelsTimestepOrAWholeMultipleOfIt) {
  const std::string scara = kUntuned + "/scara-slide.toml";  // its model steps at 2 ms
  Resolved r = resolve(Config::load(scara));
  EXPECT_EQ(r.config.spec().dt, 0.002);
  EXPECT_EQ(r.config.origin("dt").rfind("derived from the model: the timestep of scara-slide.xml", 0), 0u) << r.config.origin("dt");
  EXPECT_NE(r.config.to_toml().find("dt = 0.002  # derived from the model"), std::string::npos);
  EXPECT_EQ(r.movement[1].t - r.movement[0].t, 0.002);  // the movement is sampled at the control step
  EXPECT_EQ(resolve(Config::load(scara, {"dt=0.006"})).config.spec().dt, 0.006);
  const std::string m = config_error([&] { resolve(Config::load(scara, {"dt=0.003"})); });
  EXPECT_NE(m.find("--set dt: key 'dt': 0.003 s is not a whole multiple of the model's timestep 0.002 s"), std::string::npos) << m;
  expect_refused_before_writing(Config::load(scara, {"dt=0.001"}), "key 'dt'");
  // the particle keeps the thesis's 10 ms; the two-link arm in closed form steps at 1 ms
  EXPECT_EQ(resolve(Config::load(std::string(ALM_SOURCE_DIR) + "/configs/particle.toml")).config.spec().dt, 0.01);
  const auto analytic = resolve(Config::from_text("task = \"arm\"\nstrategy = \"none\"\n[plant]\nengine = \"analytic\"\nmax_force = 20.0\n", path("a.toml")));
  EXPECT_EQ(analytic.config.spec().dt, 0.001);
}

// LWPR's scaling is each input's range over the movement (floored at a tenth of its kind's
// largest), and its initial metric makes LWPR itself, fed the movement's states in order with
// fixed metrics, create about 25 fields per output.
TEST_F(Resolve, LwprsScalingAndFieldSizeComeFromTheMovement) {
  for (const char* arm : {"two-link-long", "four-link-geared", "three-link-horizontal"}) {
    SCOPED_TRACE(arm);
    const Resolved r = resolve(Config::load(kUntuned + "/" + arm + ".toml"));
    const auto& lwpr = r.config.lwpr();
    ASSERT_TRUE(lwpr.count("norm_in") && lwpr.count("init_D") && lwpr.count("update_D"));
    for (const char* k : {"norm_in", "init_D", "update_D"})
      EXPECT_EQ(r.config.learner_origin("lwpr", k).rfind("derived from the", 0), 0u) << k << ": " << r.config.learner_origin("lwpr", k);
    EXPECT_EQ(lwpr.at("update_D"), "0");
    const auto x = states(r.movement);
    const int n = static_cast<int>(r.movement.front().q.size());
    Eigen::VectorXd lo = x.front(), hi = x.front();
    for (const auto& s : x) lo = lo.cwiseMin(s), hi = hi.cwiseMax(s);
    const std::vector<double> norm = numbers(lwpr.at("norm_in"));
    ASSERT_EQ(static_cast<int>(norm.size()), 3 * n);
    for (int kind = 0; kind < 3; ++kind) {
      const double top = (hi - lo).segment(kind * n, n).maxCoeff();
      for (int j = 0; j < n; ++j) EXPECT_DOUBLE_EQ(norm[static_cast<std::size_t>(kind * n + j)], std::max(hi[kind * n + j] - lo[kind * n + j], 0.1 * top));
    }
    alm::lwpr::Params p(3 * n, n);
    p.set("norm_in", lwpr.at("norm_in"));
    p.set("init_D", lwpr.at("init_D"));
    p.update_D = false;
    alm::lwpr::Model model(p);
    for (const auto& s : x) model.update(s, Eigen::VectorXd::Zero(n));
    for (int o = 0; o < n; ++o) {
      EXPECT_GE(model.num_fields(o), 20);
      EXPECT_LE(model.num_fields(o), 30);
    }
  }
  // what the configuration sets stays, and the rest is derived around it
  const std::string arm = kUntuned + "/two-link-long.toml";
  const Resolved user = resolve(Config::load(arm, {"lwpr.init_D=5", "lwpr.update_D=1"}));
  EXPECT_EQ(user.config.lwpr().at("init_D"), "5");
  EXPECT_EQ(user.config.learner_origin("lwpr", "init_D"), "--set lwpr.init_D");
  EXPECT_EQ(user.config.lwpr().at("update_D"), "1");
  EXPECT_EQ(user.config.lwpr().at("norm_in"), resolve(Config::load(arm)).config.lwpr().at("norm_in"));
  const Resolved scaled = resolve(Config::load(arm, {"lwpr.norm_in=1"}));
  EXPECT_NE(scaled.config.lwpr().at("init_D"), resolve(Config::load(arm)).config.lwpr().at("init_D"));  // derived in the user's scaling
  // the shipped particle keeps its own learner keys and derives none for LWPR
  const Resolved particle = resolve(Config::load(std::string(ALM_SOURCE_DIR) + "/configs/particle.toml"));
  EXPECT_EQ(particle.config.lwpr().count("norm_in"), 0u);
}

// SSGP's fits learn from the states near the task: positions and velocities within half their
// range of the movement's (or the particle's plan's), accelerations open.
TEST_F(Resolve, SsgpsFitRegionIsTheTasksBoxWidened) {
  const Resolved r = resolve(Config::load(kUntuned + "/four-link-geared.toml", {"learner=ssgp"}));
  EXPECT_EQ(r.config.lwpr().size(), 0u);  // only the learner the run uses
  const std::vector<double> box = numbers(r.config.ssgp().at("fit_region"));
  const int n = 4;
  ASSERT_EQ(box.size(), 6u * n);
  const auto x = states(r.movement);
  Eigen::VectorXd lo = x.front(), hi = x.front();
  for (const auto& s : x) lo = lo.cwiseMin(s), hi = hi.cwiseMax(s);
  for (int i = 0; i < 2 * n; ++i) {
    const double top = (hi - lo).segment((i / n) * n, n).maxCoeff(), s = std::max(hi[i] - lo[i], 0.1 * top);
    EXPECT_DOUBLE_EQ(box[static_cast<std::size_t>(i)], lo[i] - 0.5 * s);
    EXPECT_DOUBLE_EQ(box[static_cast<std::size_t>(3 * n + i)], hi[i] + 0.5 * s);
  }
  for (int j = 0; j < n; ++j) {
    EXPECT_EQ(box[static_cast<std::size_t>(2 * n + j)], -INFINITY);
    EXPECT_EQ(box[static_cast<std::size_t>(5 * n + j)], INFINITY);
  }
  // the particle: x from the start to the goal, widened by half of it
  const Resolved p = resolve(Config::load(std::string(ALM_SOURCE_DIR) + "/configs/particle.toml", {"learner=ssgp"}));
  const std::vector<double> pb = numbers(p.config.ssgp().at("fit_region"));
  ASSERT_EQ(pb.size(), 6u);
  EXPECT_DOUBLE_EQ(pb[0], -12.0);
  EXPECT_DOUBLE_EQ(pb[3], 12.0);
  EXPECT_EQ(p.config.ssgp().count("fit_region"), 1u);
}

// The PD gains left out come from the model: per joint m_j = the largest M_jj along the movement,
// kp = m omega^2, kd = 2 zeta m omega; omega is lowered where the control step would make the law
// fast (dt lambda_max(M^-1 Kd) above 0.5).
TEST_F(Resolve, GainsLeftOutComeFromTheModelsInertia) {
  const std::string arm = kUntuned + "/five-joint-spatial.toml";
  const Resolved r = resolve(Config::load(arm));
  const int n = r.plant->dof();
  Eigen::VectorXd m = Eigen::VectorXd::Zero(n);
  for (const auto& p : r.movement) m = m.cwiseMax(r.plant->mass_matrix(p.q).diagonal());
  struct Law {
    const char *kp, *kd;
    double omega, zeta;
  };
  for (const Law& l : {Law{"explore.completion_kp", "explore.completion_kd", 20, 1}, Law{"arm.kp", "arm.kd", 5, 0.5}}) {
    SCOPED_TRACE(l.kp);
    const auto kp = std::get<alm::experiment::NumberList>(r.config.value(l.kp));
    const auto kd = std::get<alm::experiment::NumberList>(r.config.value(l.kd));
    ASSERT_EQ(static_cast<int>(kp.size()), n);
    EXPECT_EQ(r.config.origin(l.kp).rfind("derived from the model", 0), 0u);
    for (int j = 0; j < n; ++j) {
      EXPECT_NEAR(kp[static_cast<std::size_t>(j)] / kd[static_cast<std::size_t>(j)], l.omega / (2 * l.zeta), 1e-9);
      EXPECT_LE(kp[static_cast<std::size_t>(j)], m[j] * l.omega * l.omega * (1 + 1e-12));  // the largest M_jj of a subsample
      EXPECT_GE(kp[static_cast<std::size_t>(j)], 0.99 * m[j] * l.omega * l.omega);
    }
  }
  // a coarse control step lowers omega until dt lambda_max(M^-1 Kd) <= 0.5 along the movement,
  // and says so where that leaves less than half of it
  const Resolved coarse = resolve(Config::load(kUntuned + "/two-link-long.toml", {"dt=0.01"}));
  ASSERT_EQ(coarse.warnings.size(), 1u);
  EXPECT_NE(coarse.warnings[0].find("--set dt: key 'dt': at dt = 0.01 s the high-gain PD, with gains derived from the model (explore.completion_kp, "
                                    "explore.completion_kd), is stable only with a bandwidth of 5.98 rad/s instead of 20: it tracks the movement more loosely; "
                                    "dt <= 0.002 s"),
            std::string::npos)
      << coarse.warnings[0];
  EXPECT_NE(coarse.config.origin("explore.completion_kd").find("lowered from 20"), std::string::npos) << coarse.config.origin("explore.completion_kd");
  const auto& kd = coarse.config.spec().explore.completion.kd;
  const Eigen::MatrixXd K = Eigen::Map<const Eigen::VectorXd>(kd.data(), 2).asDiagonal();
  double worst = 0;
  for (const auto& p : coarse.movement) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, coarse.plant->mass_matrix(p.q), Eigen::EigenvaluesOnly);
    worst = std::max(worst, 0.01 * eig.eigenvalues().maxCoeff());
  }
  EXPECT_LE(worst, 0.5 * 1.02);  // the derivation looked at every ~N/200th posture
  EXPECT_GE(worst, 0.45);
  // gains set by the configuration stay: one for every joint, or one per joint
  const Resolved set = resolve(Config::load(arm, {"explore.completion_kp=100", "explore.completion_kd=[10, 10, 4, 0.1, 0.1]"}));
  EXPECT_EQ(set.config.spec().explore.completion.kp, std::vector<double>{100.0});
  EXPECT_EQ(set.config.spec().explore.completion.kd.size(), 5u);
  EXPECT_NE(set.config.to_toml().find("\ncompletion_kp = 100.0\n"), std::string::npos);
  const std::string wrong = config_error([&] { resolve(Config::load(arm, {"explore.completion_kd=[1, 2]"})); });
  EXPECT_NE(wrong.find("--set explore.completion_kd: key 'explore.completion_kd': needs one gain for every joint or one per joint (5), not 2"),
            std::string::npos)
      << wrong;
  EXPECT_NE(config_error([&] { Config::load(arm, {"arm.kp=[1, -2, 3, 4, 5]"}); }).find("key 'arm.kp' must be >= 0 and finite"), std::string::npos);
}

// A PD law the control step makes unstable, a movement the actuators cannot deliver, a segment
// shorter than two control steps: each refused before anything is written, naming the key.
TEST_F(Resolve, ConfigurationsThatCannotWorkAreRefusedNamingTheKey) {
  const std::string arm = kUntuned + "/two-link-long.toml";
  std::string m = config_error([&] { resolve(Config::load(arm, {"explore.completion_kd=2000"})); });
  EXPECT_NE(m.find("--set explore.completion_kd: key 'explore.completion_kd': the high-gain PD of pid_completion"), std::string::npos) << m;
  EXPECT_NE(m.find("is unstable at the control step dt = 0.001 s"), std::string::npos) << m;
  EXPECT_NE(m.find("set dt <= "), std::string::npos) << m;
  expect_refused_before_writing(Config::load(arm, {"explore.completion_kd=2000"}), "key 'explore.completion_kd'");
  // derived high gains a coarse step would leave softer than the low gains: no completion
  m = config_error([&] { resolve(Config::load(arm, {"dt=0.02"})); });
  EXPECT_NE(m.find("--set dt: key 'dt': at dt = 0.02 s the high-gain PD, with gains derived from the model"), std::string::npos) << m;
  EXPECT_NE(m.find("below the low gains' 5 rad/s: these high gains could not track the movement; dt <= 0.002 s"), std::string::npos) << m;
  expect_refused_before_writing(Config::load(arm, {"dt=0.02"}), "key 'dt'");
  EXPECT_NO_THROW(resolve(Config::load(arm, {"dt=0.02", "strategy=none"})));  // no high gains in force
  // the thesis's uniform gains on this arm at 20 ms: the control step is what the user set
  m = config_error([&] { resolve(Config::load(arm, {"dt=0.02", "explore.completion_kp=100", "explore.completion_kd=10"})); });
  EXPECT_NE(m.find("--set dt: key 'dt': the high-gain PD of pid_completion (explore.completion_kd = 10) is unstable"), std::string::npos) << m;
  // with the control step the model's, the gain's key is named
  m = config_error([&] { resolve(Config::load(arm, {"explore.completion_kp=100", "explore.completion_kd=[200, 200]"})); });
  EXPECT_NE(m.find("--set explore.completion_kd: key 'explore.completion_kd'"), std::string::npos) << m;
  EXPECT_NE(m.find("explore.completion_kd < [125, 125] (each)"), std::string::npos) << m;
  // faster than the 50 N m motors allow
  m = config_error([&] { resolve(Config::load(arm, {"arm.durations=[0.3, 0.3, 0.3]"})); });
  EXPECT_NE(m.find("--set arm.durations: key 'arm.durations': the movement needs"), std::string::npos) << m;
  EXPECT_NE(m.find("beyond its torque limit 50 N m"), std::string::npos) << m;
  expect_refused_before_writing(Config::load(arm, {"arm.durations=[0.3, 0.3, 0.3]"}), "key 'arm.durations'");
  m = config_error([&] { resolve(Config::load(arm, {"arm.durations=[1.5, 0.0015, 1.8]"})); });
  EXPECT_NE(m.find("key 'arm.durations': segment 2 lasts 0.0015 s, less than two control steps"), std::string::npos) << m;
  // not finite, or too long to sample in memory (it used to end in min-jerk's words without a key,
  // or in std::bad_alloc)
  m = config_error([&] { resolve(Config::load(arm, {"arm.durations=[inf, 1.5, 1.8]"})); });
  EXPECT_NE(m.find("--set arm.durations: key 'arm.durations' must be positive and finite"), std::string::npos) << m;
  m = config_error([&] { resolve(Config::load(arm, {"arm.waypoints=[[0.1, 0.2], [nan, 0.2], [0.3, 0.1], [0.1, 0.2]]"})); });
  EXPECT_NE(m.find("key 'arm.waypoints' has an angle that is not finite in waypoint 2"), std::string::npos) << m;
  m = config_error([&] { resolve(Config::load(arm, {"arm.durations=[1e7, 1.5, 1.8]"})); });
  EXPECT_NE(m.find("key 'arm.durations': the movement lasts 1e+07 s, 1e+10 control steps of dt = 0.001 s: more than the 1e+07"), std::string::npos) << m;
  expect_refused_before_writing(Config::load(arm, {"arm.durations=[1e7, 1.5, 1.8]"}), "key 'arm.durations'");
  m = config_error([&] { resolve(Config::load(arm, {"arm.waypoints=[[0.1, 0.2], [0.1, 0.2]]", "arm.durations=[1.0]"})); });
  EXPECT_NE(m.find("key 'arm.waypoints': the movement does not move any joint"), std::string::npos) << m;
  // a short segment that can be sampled is a warning
  const Resolved w = resolve(Config::load(arm, {"arm.waypoints=[[-1.5707963267948966, 0.0], [-1.5707963267948966, 0.0], [0.4, 0.3], [-1.5707963267948966, 0.0]]",
                                                "arm.durations=[0.01, 1.5, 1.8]"}));  // a 10 ms pause
  ASSERT_FALSE(w.warnings.empty());
  EXPECT_NE(w.warnings.front().find("arm.durations: segment 1 lasts 0.01 s, only 10 control steps"), std::string::npos) << w.warnings.front();
}

// A run that diverges says what it checked: the control step, the law in force and its margins,
// the torque limits. (Here a high-gain PD with far too little damping on an unlimited arm.)
TEST_F(Resolve, ADivergenceNamesTheCausesItChecked) {
  const Config c = Config::from_text("task = \"arm\"\nstrategy = \"pid_always\"\nmax_trials = 1\n[plant]\nengine = \"mujoco\"\nmodel = \"" +
                                         std::string(ALM_SOURCE_DIR) + "/models/arm2.xml\"\n[explore]\ncompletion_kp = 1e6\ncompletion_kd = 1.0\n",
                                     path("diverges.toml"));
  const Resolved r = resolve(c);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("too little damping for dt = 0.001 s"), std::string::npos) << r.warnings[0];
  RunOptions o;
  o.out_dir = path("diverged");
  std::string m;
  try {
    run(c, o);
  } catch (const std::runtime_error& e) {
    m = e.what();
  }
  EXPECT_NE(m.find("simulation diverged at t = "), std::string::npos) << m;
  EXPECT_NE(m.find("likely causes it checked: the control step dt = 0.001 s (1 of the model's timestep 0.001 s)"), std::string::npos) << m;
  EXPECT_NE(m.find("on joint 1 kp dt >= 2 kd"), std::string::npos) << m;
  EXPECT_NE(m.find("no torque limit on joint 1, 2"), std::string::npos) << m;
  EXPECT_NE(alm::io::read_file(path("diverged/INCOMPLETE")).find("likely causes it checked"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("diverged/summary.json")));
}

// A run directory's config.toml holds every derived value and repeats the run byte for byte.
TEST_F(Resolve, TheRunDirectorysConfigurationRepeatsADerivedRun) {
  RunOptions o;
  o.out_dir = path("first");
  const Config c = Config::load(kUntuned + "/scara-slide.toml", {"max_trials=1"});
  ASSERT_TRUE(run(c, o).complete);
  const std::string resolved = alm::io::read_file(path("first/config.toml"));
  for (const char* derived : {"dt = 0.002  # derived from the model", "completion_kd = [", "init_D = ", "norm_in = ["})
    EXPECT_NE(resolved.find(derived), std::string::npos) << derived;
  RunOptions again;
  again.out_dir = path("again");
  ASSERT_TRUE(run(Config::load(path("first/config.toml")), again).complete);
  EXPECT_EQ(alm::io::read_file(path("again/steps.csv")), alm::io::read_file(path("first/steps.csv")));
}

}  // namespace

namespace {

// A strategy written in Python is named python:NAME; only its caller can supply it. Without it a
// run is refused before anything is written; a replay stands in a strategy that cannot act.
TEST_F(Resolve, APythonStrategyIsSuppliedByItsCallerOrOnlyRecorded) {
  const std::string arm = std::string(ALM_SOURCE_DIR) + "/configs/arm2.toml";
  expect_refused_before_writing(Config::load(arm, {"strategy=\"python:mine\""}), "python:mine is a strategy written in Python");
  for (const char* bad : {"python:", "python:1st", "python:has space", "python:a-b"}) {
    const std::string m = config_error([&] { Config::load(arm, {std::string("strategy=\"") + bad + "\""}); });
    EXPECT_NE(m.find("must name a Python strategy as python:NAME"), std::string::npos) << bad << ": " << m;
  }
  EXPECT_NE(config_error([&] { Config::load(arm, {"strategy=\"pid_complete\""}); }).find("must be one of"), std::string::npos);
  // the recorded stand-in: the configuration resolves as the run's did
  Resolved r = resolve(Config::load(arm, {"strategy=\"python:mine\""}), recorded_strategy());
  ASSERT_TRUE(r.explorer);
  EXPECT_EQ(r.explorer->name(), "python:mine");
  EXPECT_EQ(r.config.spec().strategy, "python:mine");
  // a supplied strategy must bear the name the configuration gives it
  const ExplorerFactory misnamed = [](const Config&) { return recorded_strategy()(Config::load(std::string(ALM_SOURCE_DIR) + "/configs/arm2.toml", {"strategy=\"python:other\""})); };
  const std::string m = config_error([&] { resolve(Config::load(arm, {"strategy=\"python:mine\""}), misnamed); });
  EXPECT_NE(m.find("the strategy supplied for python:mine is called python:other"), std::string::npos) << m;
  // a curriculum written in Python: the same, where the family varies (else nothing is chosen)
  const std::vector<std::string> family{"curriculum=\"python:picks\"", "family.waypoint_range=0.3", "family.heldout=2"};
  expect_refused_before_writing(Config::load(arm, family), "python:picks is a curriculum written in Python");
  EXPECT_NE(config_error([&] { Config::load(arm, {"curriculum=\"python:\""}); }).find("must name a Python curriculum as python:NAME"), std::string::npos);
  const Resolved replay = resolve(Config::load(arm, family), recorded_strategy(), recorded_curriculum());
  EXPECT_EQ(replay.config.spec().curriculum, "python:picks");
  EXPECT_TRUE(replay.choose);      // adaptive: chosen before each trial, so nothing is planned ahead
  EXPECT_TRUE(replay.practice.empty());
}

}  // namespace
