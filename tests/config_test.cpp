// Configurations: every key is checked against its declaration and errors name the key and
// where it was set; overrides, the resolved configuration and the TOML reader's edge cases.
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

namespace {

TEST_F(Experiment, BadConfigsNameTheKeyAndLine) {
  const auto unknown = write("unknown.toml", "seed = 1\n\n[plant]\nmas = 2.0\n");
  std::string m = config_error([&] { Config::load(unknown); });
  EXPECT_NE(m.find("unknown.toml:4"), std::string::npos) << m;
  EXPECT_NE(m.find("'plant.mas'"), std::string::npos) << m;
  EXPECT_NE(m.find("plant.mass"), std::string::npos) << m;  // suggests the section's keys
  // an infinite spread, mass or duration is refused against its own key (it used to pass the
  // schema and fail later, against 'strategy' or 'plant.surface', or mid-run with no key at all)
  for (const char* key : {"initial_std", "plant.mass", "goal.duration", "goal.min_horizon", "explore.cloud_std", "random.std", "random.stuck_speed"}) {
    const std::string inf = config_error([&] { Config::load(std::string(ALM_SOURCE_DIR) + "/configs/particle.toml", {std::string(key) + "=inf"}); });
    EXPECT_NE(inf.find("--set " + std::string(key) + ": key '" + key + "' must be > 0 and finite"), std::string::npos) << inf;
  }

  m = config_error([&] { Config::load(write("type.toml", "theta = \"high\"\n")); });
  EXPECT_NE(m.find("type.toml:1"), std::string::npos) << m;
  EXPECT_NE(m.find("'theta' must be a number"), std::string::npos) << m;

  m = config_error([&] { Config::load(write("theta.toml", "theta = 0.0\n")); });
  EXPECT_NE(m.find("'theta' must be > 0"), std::string::npos) << m;
  m = config_error([&] { Config::load(write("neg.toml", "theta = -1\n")); });
  EXPECT_NE(m.find("'theta'"), std::string::npos) << m;

  m = config_error([&] { Config::load(write("strategy.toml", "strategy = \"curious\"\n")); });
  EXPECT_NE(m.find("'strategy' must be one of"), std::string::npos) << m;

  m = config_error([&] { Config::load(write("lwpr.toml", "[lwpr]\ninit_D = -2\n")); });
  EXPECT_NE(m.find("lwpr.toml:2"), std::string::npos) << m;
  EXPECT_NE(m.find("init_D"), std::string::npos) << m;
  m = config_error([&] { Config::load(write("lwpr2.toml", "[lwpr]\ninit_d = 2\n")); });
  EXPECT_NE(m.find("'lwpr.init_d'"), std::string::npos) << m;

  m = config_error([&] { Config::load(write("syntax.toml", "seed = = 1\n")); });
  EXPECT_NE(m.find("syntax.toml:1"), std::string::npos) << m;
  m = config_error([&] { Config::load(path("missing.toml")); });
  EXPECT_NE(m.find("missing.toml"), std::string::npos) << m;

  // A missing model file is found before anything is written.
  const auto arm = write("arm.toml", "task = \"arm\"\nstrategy = \"pid_completion\"\n[plant]\nengine = \"mujoco\"\nmodel = \"nowhere.xml\"\n");
  RunOptions o;
  o.out_dir = path("arm_run");
  m = config_error([&] { run(Config::load(arm), o); });
  EXPECT_NE(m.find("plant.model"), std::string::npos) << m;
  EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(path("arm_run")));

  // --set: unknown keys and bad values, named
  Config c;
  m = config_error([&] { c.set("explore.cloud_siz=3"); });
  EXPECT_NE(m.find("'explore.cloud_siz'"), std::string::npos) << m;
  m = config_error([&] { c.set("max_trials=many"); });
  EXPECT_NE(m.find("--set max_trials"), std::string::npos) << m;
  m = config_error([&] { c.set("theta"); });
  EXPECT_NE(m.find("key=value"), std::string::npos) << m;
  m = config_error([&] { c.set("max_trials=many"); });
  EXPECT_NE(m.find("is not an integer"), std::string::npos) << m;  // not "a integer"
  // a formula that does not parse is reported under its own key and origin
  m = config_error([&] { make_plant(Config::load(kConfigs + "/particle.toml", {"plant.slope=cos("})); });
  EXPECT_NE(m.find("--set plant.slope: key 'plant.slope'"), std::string::npos) << m;
}

// A slip of the keyboard is named with what was meant: a table that does not exist with the
// nearest that does (the learners' too), a key with the nearest key of its table, a learner's
// parameter with the nearest parameter; and a file with no keys at all is refused, not run on
// every default.
TEST_F(Experiment, MisspeltTablesAndKeysAreNamedWithTheNearestThatExists) {
  std::string m = config_error([&] { Config::load(write("lwrp.toml", "task = \"arm\"\n[lwrp]\ninit_D = 2\n")); });
  EXPECT_NE(m.find("lwrp.toml:3: unknown key 'lwrp.init_D': there is no table [lwrp] (did you mean [lwpr]? its keys: lwpr.norm_in"), std::string::npos) << m;
  m = config_error([&] { Config::load(write("plnat.toml", "[plnat]\nmass = 2\n")); });
  EXPECT_NE(m.find("there is no table [plnat] (did you mean [plant]? its keys: plant."), std::string::npos) << m;
  m = config_error([&] { Config::load(write("far.toml", "[zzzzzz]\nmass = 2\n")); });
  EXPECT_NE(m.find("there is no table [zzzzzz] (the tables: ["), std::string::npos) << m;
  EXPECT_NE(m.find("[lwpr]"), std::string::npos) << m;
  Config c;
  m = config_error([&] { c.set("explore.cloud_siz=3"); });
  EXPECT_NE(m.find("unknown key 'explore.cloud_siz' (did you mean 'explore.cloud_size'?) (known here: "), std::string::npos) << m;
  m = config_error([&] { c.set("explore.zzzzzzzz=3"); });
  EXPECT_EQ(m.find("did you mean"), std::string::npos) << m;  // nothing near: the table's keys only
  EXPECT_NE(m.find("(known here: explore."), std::string::npos) << m;
  m = config_error([&] { c.set("lwpr.w_gne=0.2"); });
  EXPECT_NE(m.find("--set lwpr.w_gne: unknown LWPR parameter 'w_gne' (did you mean 'w_gen'?) (there are: "), std::string::npos) << m;
  m = config_error([&] { Config::load(write("ssgp.toml", "[ssgp]\nfeatrues = 200\n")); });
  EXPECT_NE(m.find("ssgp.toml:2: key 'ssgp.featrues': unknown SSGP parameter 'featrues' (did you mean 'features'?)"), std::string::npos) << m;

  for (const char* text : {"", "\n\n", "# only a comment\n"}) {
    m = config_error([&] { Config::load(write("empty.toml", text)); });
    EXPECT_NE(m.find("empty.toml: the configuration has no keys"), std::string::npos) << m;
  }
  // with overrides the empty file is a base they complete
  EXPECT_EQ(Config::load(write("empty.toml", ""), {"seed=4"}).spec().seed, 4);
}

// The bytes that trip toml++ (an assertion on "[#" without NDEBUG; code
// it marks unreachable on U+034F outside a string, which UBSan stops at) are refused with the file
// and line before toml++ sees them; so is text that is not UTF-8. Non-ASCII in strings and
// comments, a byte-order mark and arrays of arrays over several lines are fine.
// A surface set without its slope used to keep the default surface's slope
// (the particle moved exactly as on the default surface). Now the slope is derived from the
// surface, and a slope that is not the surface's derivative is an error naming both.
TEST_F(Experiment, ASurfaceWithoutItsSlopeGetsItsOwnDerivative) {
  const auto c = Config::load(kConfigs + "/particle.toml", {"plant.surface=2*sin(x)"});
  EXPECT_EQ(c.spec().plant.slope, "");
  EXPECT_NE(c.origin("plant.slope").find("derived from plant.surface"), std::string::npos) << c.origin("plant.slope");
  const auto plant = make_plant(c);
  for (double x : {-5.0, 0.3, 1.0, 4.0}) {
    const Eigen::VectorXd tau = plant->inverse_dynamics(Eigen::VectorXd::Constant(1, x), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    EXPECT_NEAR(tau[0], 2 * std::cos(x), 1e-6) << x;  // m qdd + f'(x) + c qd with qd = qdd = 0
  }
  // the resolved configuration says so, and reproduces it
  const auto again = Config::from_text(c.to_toml(), path("resolved.toml"));
  EXPECT_EQ(again.spec().plant.slope, "");
  // a run on it is not the default surface's run
  RunOptions a, b;
  a.out_dir = path("surface_default");
  b.out_dir = path("surface_sin");
  run(Config::load(kConfigs + "/particle.toml", {"max_trials=1"}), a);
  run(Config::load(kConfigs + "/particle.toml", {"max_trials=1", "plant.surface=2*sin(x)"}), b);
  EXPECT_NE(alm::io::read_file(path("surface_default/steps.csv")), alm::io::read_file(path("surface_sin/steps.csv")));

  std::string m = config_error([&] { Config::load(kConfigs + "/particle.toml", {"plant.surface=2*sin(x)", "plant.slope=cos(x)"}); });
  EXPECT_NE(m.find("'plant.slope'"), std::string::npos) << m;
  EXPECT_NE(m.find("is not the derivative of plant.surface"), std::string::npos) << m;
  m = config_error([&] { Config::load(kConfigs + "/particle.toml", {"plant.slope=cos(x)"}); });  // the default surface, a wrong slope
  EXPECT_NE(m.find("is not the derivative"), std::string::npos) << m;
  EXPECT_EQ(Config::load(kConfigs + "/particle.toml", {"plant.surface=2*sin(x)", "plant.slope=2*cos(x)"}).spec().plant.slope, "2*cos(x)");
  m = config_error([&] { Config::load(kConfigs + "/particle.toml", {"plant.surface=2*sin(y)"}); });
  EXPECT_NE(m.find("plant.s"), std::string::npos) << m;
}

// A run directory's resolved configuration repeats the run from wherever it lies: the MJCF file,
// named relative to the original configuration, is written as an absolute path.
TEST_F(Experiment, AResolvedConfigurationRepeatsTheRunFromAnyDirectory) {
  RunOptions a, b;
  a.out_dir = path("arm_a");
  run(Config::load(kConfigs + "/arm2.toml", {"max_trials=1"}), a);
  fs::create_directories(path("elsewhere/deeper"));
  fs::copy_file(path("arm_a/config.toml"), path("elsewhere/deeper/copy.toml"));
  b.out_dir = path("arm_b");
  run(Config::load(path("elsewhere/deeper/copy.toml")), b);
  EXPECT_EQ(alm::io::read_file(path("arm_a/steps.csv")), alm::io::read_file(path("arm_b/steps.csv")));
}

// Overrides are applied together, then checked, so that keys that must agree
// can change together (they used to be checked one by one: "needs one duration per segment").
TEST_F(Experiment, OverridesThatMustAgreeMayChangeTogether) {
  const auto c =
      Config::load(kConfigs + "/arm2.toml", {"arm.waypoints=[[-1.5, 0.0], [0.0, 1.5], [-1.5, 0.0], [0.0, 1.5]]", "arm.durations=[1.0, 1.0, 1.0]"});
  EXPECT_EQ(c.spec().arm.waypoints.size(), 4u);
  EXPECT_EQ(c.spec().arm.durations.size(), 3u);
  // the check still runs on the result
  const std::string m =
      config_error([&] { Config::load(kConfigs + "/arm2.toml", {"arm.waypoints=[[-1.5, 0.0], [0.0, 1.5], [-1.5, 0.0], [0.0, 1.5]]"}); });
  EXPECT_NE(m.find("needs one duration per segment"), std::string::npos) << m;
  Config d = Config::load(kConfigs + "/arm2.toml");
  d.set(std::vector<std::string>{"arm.waypoints=[[0.0, 0.0], [1.0, 1.0]]", "arm.durations=[2.0]"});
  EXPECT_EQ(d.spec().arm.waypoints.size(), 2u);
}

TEST_F(Experiment, TomlThatTripsTheParserIsRefusedCleanly) {
  for (const std::string& text :
       {std::string("[#"), std::string("seed = 1\n[[ #\n"), std::string("\xCD\x8F\x56"), std::string("seed = 1\n\xCD\x8F = 2\n"),
        std::string("seed = \xFF\n"), std::string("seed = \xC0\x80\n"), std::string("\xED\xA0\x80 = 1\n")}) {
    const std::string m = config_error([&] { Config::load(write("trap.toml", text)); });
    EXPECT_NE(m.find("trap.toml:"), std::string::npos) << m;
  }
  EXPECT_NE(config_error([&] { Config::load(write("t2.toml", "seed = 1\n[ # no name\n")); }).find("t2.toml:2: a table header needs a name"),
            std::string::npos);
  EXPECT_NE(config_error([&] { Config::load(write("t3.toml", "seed = 1\n\xCD\x8F\n")); }).find("t3.toml:2: a character outside ASCII"),
            std::string::npos);
  EXPECT_NE(config_error([&] { Config::load(write("t4.toml", "seed = 1\n\nx = \xFE\n")); }).find("t4.toml:3: the text is not UTF-8"),
            std::string::npos);
  EXPECT_NE(config_error([&] {
              Config::load(write("t5.toml", std::string("seed = 1\ntheta = \"a\0b\"\n", 21)));
            }).find("t5.toml:2: a control character (byte 0)"),
            std::string::npos);
  // --set values go through the same check; a text key takes the bare word as it is
  Config c;
  EXPECT_NE(config_error([&] { c.set("theta=\xCD\x8F"); }).find("is not a number"), std::string::npos);
  EXPECT_NO_THROW(c.set("plant.model=arm # \xCD\x8F.xml"));
  // what is fine
  const auto ok = write("ok.toml",
                        "\xEF\xBB\xBF# \xCE\xB8 = 2 in a comment, \xCD\x8F too\nseed = 3 # \xCD\x8F\n"
                        "[plant]\nsurface = '4*exp(-(1-x)^2)+sin(x)' # \xC3\xA9\n[arm]\nwaypoints = [\n"
                        "  [-1.0, 0.0], # first\n  [ 0.5, 1.0],\n]\ndurations = [1.0]\n");
  const Config loaded = Config::load(ok);
  EXPECT_EQ(loaded.spec().seed, 3);
  EXPECT_EQ(loaded.spec().arm.waypoints.size(), 2u);
  // a directory where a file belongs
  EXPECT_NE(config_error([&] { Config::load(path("")); }).find("is a directory"), std::string::npos);
}

TEST_F(Experiment, OverridesAndTheResolvedConfigReproduceTheRun) {
  const Config c = Config::load(kConfigs + "/particle.toml", {"seed=7", "explore.cloud_size=50", "lwpr.init_alpha=20"});
  EXPECT_EQ(c.spec().seed, 7);
  EXPECT_EQ(c.spec().explore.cloud.size, 50);
  EXPECT_EQ(c.origin("seed"), "--set seed");
  EXPECT_NE(c.origin("theta").find("particle.toml:"), std::string::npos);
  EXPECT_EQ(c.lwpr().at("init_alpha"), "20");
  RunOptions a;
  a.out_dir = path("a");
  run(c, a);
  // The run directory's config.toml alone repeats the run.
  RunOptions b;
  b.out_dir = path("b");
  run(Config::load(path("a/config.toml")), b);
  EXPECT_EQ(alm::io::read_file(path("a/steps.csv")), alm::io::read_file(path("b/steps.csv")));
}

}  // namespace
