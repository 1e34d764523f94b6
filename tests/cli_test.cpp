// The `alm lwpr` command line: output on success, clear errors and non-zero exits on bad input.
#include <alm/io/atomic_file.hpp>

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include <nlohmann/json.hpp>

#include <array>
#include <sstream>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <csignal>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include "cli_fixture.hpp"

namespace {

TEST_F(Cli, FitPrintsTheMetricsAsJson) {
  make_cross();
  const auto r = run("lwpr fit --train " + file("train.csv") + " --test " + file("test.csv") +
                     " --inputs 2 --outputs 1 --set init_D=50 --set init_alpha=250 --set w_gen=0.2 --save " + file("m.xml"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"nmse", "nmse_mean", "n_rfs", "update_us", "predict_conf_us", "conf_coverage", "coverage_1sigma", "coverage_2sigma",
                        "rejected_updates", "conf_scale"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_LT(j["nmse_mean"].get<double>(), 0.2);
  EXPECT_GT(j["n_rfs"][0].get<int>(), 5);
  EXPECT_GT(j["conf_coverage"].get<double>(), 0.5);
  EXPECT_LE(j["conf_coverage"].get<double>(), 1.0);
  EXPECT_GT(j["update_us"].get<double>(), 0.0);

  // Evaluate the saved model again without training: same error.
  const auto again =
      run("lwpr fit --train " + file("train.csv") + " --test " + file("test.csv") + " --inputs 2 --outputs 1 --epochs 0 --load " + file("m.xml"));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(again.out)["nmse_mean"].get<double>(), j["nmse_mean"].get<double>());
}

TEST_F(Cli, BadInputGivesAClearErrorAndANonZeroExit) {
  make_cross();
  const std::string common = " --test " + file("test.csv") + " --inputs 2 --outputs 1";
  write("short.csv", "# a comment\n0.1,0.2,0.3\n\n0.4,0.5\n");
  auto r = run("lwpr fit --train " + file("short.csv") + common);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("short.csv:4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 3 columns"), std::string::npos) << r.err;

  write("word.csv", "0.1,abc,0.3\n");
  r = run("lwpr fit --train " + file("word.csv") + common);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("word.csv:1"), std::string::npos) << r.err;

  // A huge token is quoted in part, a NUL byte is shown (not a cut message), a
  // byte-order mark is not data
  write("huge.csv", "0.1," + std::string(1000000, '7') + "x,0.3\n");
  r = run("lwpr fit --train " + file("huge.csv") + common);
  EXPECT_NE(r.code, 0);
  EXPECT_LT(r.err.size(), 400u) << r.err.size();
  EXPECT_NE(r.err.find("(1000001 bytes)"), std::string::npos) << r.err.substr(0, 300);
  write("nul.csv", std::string("0.1,0.2\0junk,0.3\n", 18));
  r = run("lwpr fit --train " + file("nul.csv") + common);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("0.2\\x00junk"), std::string::npos) << r.err;
  write("bom.csv", "\xEF\xBB\xBF" + alm::io::read_file(file("train.csv")));
  r = run("lwpr fit --train " + file("bom.csv") + common);
  EXPECT_EQ(r.code, 0) << r.err;

  write("nan.csv", "0.1,0.2,0.3\nnan,0.2,0.3\n");
  r = run("lwpr fit --train " + file("nan.csv") + common);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("nan.csv:2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not finite"), std::string::npos) << r.err;

  r = run("lwpr fit --train " + file("missing.csv") + common);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("missing.csv"), std::string::npos) << r.err;

  r = run("lwpr fit --train " + file("train.csv") + common + " --set init_d=5");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("unknown parameter 'init_d'"), std::string::npos) << r.err;

  r = run("lwpr fit --train " + file("train.csv") + common + " --set init_D=-5");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("positive definite"), std::string::npos) << r.err;

  r = run("lwpr fit --train " + file("train.csv") + common + " --set w_gen");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("key=value"), std::string::npos) << r.err;

  r = run("lwpr fit --train " + file("train.csv") + common + " --set confidence_model=nonsense");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("'confidence_model'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("calibrated or reference"), std::string::npos) << r.err;

  write("corrupt.alm", "alm-lwpr 1\nname -\nn_in 2\n");
  r = run("lwpr fit --train " + file("train.csv") + common + " --load " + file("corrupt.alm"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("corrupt.alm"), std::string::npos) << r.err;

  r = run("lwpr fit --train " + file("train.csv") + common + " --save " + file("no/dir/m.alm"));
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(file("no/dir/m.alm")));

  r = run("lwpr fit --train " + file("train.csv"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;

  r = run("lwpr stream helix");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("unknown stream"), std::string::npos) << r.err;
}

TEST_F(Cli, DemoReportsProgressAndTheFinalError) {
  const auto r = run("lwpr demo --rows 4000 --every 1000");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("final: test nMSE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("   4000 "), std::string::npos) << r.out;
}

// `alm fit --learner ssgp` takes alm lwpr fit's options and prints its keys,
// in its order; a saved model loads again; bad options are refused with the learner's message.
TEST_F(Cli, FitTakesEitherLearnerWithTheSameKeys) {
  make_cross();
  const std::string data = " --train " + file("train.csv") + " --test " + file("test.csv") + " --inputs 2 --outputs 1";
  auto lw = run("fit --learner lwpr" + data);
  ASSERT_EQ(lw.code, 0) << lw.err;
  auto gp = run("fit --learner ssgp --set features=40" + data + " --save " + file("m.ssgp") + " --predictions " + file("p.csv"));
  ASSERT_EQ(gp.code, 0) << gp.err;
  const auto a = nlohmann::ordered_json::parse(lw.out), b = nlohmann::ordered_json::parse(gp.out);
  std::vector<std::string> ka, kb;
  for (const auto& [k, v] : a.items()) ka.push_back(k);
  for (const auto& [k, v] : b.items())
    if (k != "learner") kb.push_back(k);
  EXPECT_EQ(ka, kb);
  EXPECT_EQ(b["n_rfs"][0], 40);
  EXPECT_TRUE(b["conf_scale"].is_null());
  EXPECT_LT(b["nmse_mean"].get<double>(), 0.5);
  EXPECT_EQ(run("lwpr fit" + data).out.substr(0, 20), lw.out.substr(0, 20));  // alm fit --learner lwpr is alm lwpr fit
  auto again = run("fit --learner ssgp --epochs 0 --load " + file("m.ssgp") + data);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["nmse_mean"], b["nmse_mean"]);
  EXPECT_NE(alm::io::read_file(file("p.csv")).find("# y0,conf0\n"), std::string::npos);
  // with the bound's novelty scale: its scale in the JSON line, saved beside the model and loaded with it
  auto nov = run("fit --learner ssgp --set features=40 --set novelty.rate=0.05 --set novelty.segment=100" + data + " --save " + file("n.ssgp"));
  ASSERT_EQ(nov.code, 0) << nov.err;
  const auto n = nlohmann::json::parse(nov.out);
  ASSERT_EQ(n["novelty_scale"].size(), 1u);
  EXPECT_EQ(n["novelty_scale"][0].size(), 8u);  // novelty.bins' default
  long scored = 0;
  for (const auto& c : n["novelty_scored"]) scored += c.get<long>();
  EXPECT_GT(scored, 0);
  EXPECT_EQ(b["nmse_mean"], n["nmse_mean"]);  // the scale changes the bound, not the mean
  EXPECT_TRUE(fs::exists(file("n.ssgp.novelty")));
  auto loaded = run("fit --learner ssgp --epochs 0 --load " + file("n.ssgp") + data);
  ASSERT_EQ(loaded.code, 0) << loaded.err;
  EXPECT_EQ(nlohmann::json::parse(loaded.out)["novelty_scale"], n["novelty_scale"]);
  EXPECT_EQ(nlohmann::json::parse(loaded.out)["conf_coverage"], n["conf_coverage"]);
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"fit --learner ssgp --set novelty.rate=2" + data + " --save " + file("bad.ssgp"), "novelty.rate must be in [0, 1]"},
           {"fit --learner lwpr --set novelty.sharpness=2" + data, "no parameter 'sharpness'"},
           {"fit --learner ssgp --set novelty.rate=0.05 --set novelty.segment=0" + data + " --save " + file("bad.ssgp"),
            "a stream has no movements"},
           {"fit --learner ssgp --set novelty.rate=0.1 --epochs 0 --load " + file("n.ssgp") + data, "--set novelty.* with --load"},
           {"fit --learner gp" + data, "--learner: no learner 'gp' (lwpr, ssgp)"},
           {"fit --learner ssgp --set features=7" + data, "'features' must be even"},
           {"fit --learner ssgp --save " + file("m.xml") + data, "SSGP writes its own format only"},
           {"fit --learner ssgp --set features=40 --load " + file("m.ssgp") + data, "--set with --load"},
           {"fit --learner ssgp --epochs 0 --load " + file("test.csv") + data, "not an ALM SSGP model"}}) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 1) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(file("bad.ssgp")));
}

// alm doctor: the configuration as a run would use it, every value with its origin, what was
// checked; a configuration that cannot work is an error naming the key; nothing is written.
TEST_F(Cli, DoctorShowsEveryValueWhereItCameFromAndWhatWasChecked) {
  const std::string arm = std::string(ALM_SOURCE_DIR) + "/examples/untuned/two-link-long.toml";
  Result r = run("doctor " + arm + " --set max_trials=3");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* line : {"dt = 0.001  # derived from the model: the timestep of two-link-long.xml", "max_trials = 3  # set: --set max_trials",
                           "seed = 1  # default", "strategy = 'pid_completion'  # set: ", "update_D = 0  # derived from the task",
                           "completion_kp = [", "# checked:", "control step: dt = 0.001 s, 1 of the model's timestep",
                           "torques: the movement needs up to (", "dt lambda_max(M^-1 Kd) = ", "# no warnings"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  r = run("doctor " + arm + " --set dt=0.0015");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error: --set dt: key 'dt': 0.0015 s is not a whole multiple of the model's timestep 0.001 s"), std::string::npos) << r.err;
  // a warning goes to standard error too, and alm run says it before it starts
  const std::string pause = " --set 'arm.waypoints=[[-1.5707963267948966, 0.0], [-1.5707963267948966, 0.0], [0.4, 0.3], [-1.5707963267948966, 0.0]]'"
                            " --set 'arm.durations=[0.01, 1.5, 1.8]'";
  r = run("doctor " + arm + pause);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("# warnings: settings that may not work"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning: arm.durations: segment 1 lasts 0.01 s, only 10 control steps"), std::string::npos) << r.err;
  r = run("run " + arm + pause + " --set max_trials=1 --out " + file("paused"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: arm.durations: segment 1 lasts 0.01 s"), std::string::npos) << r.err;
  // the doctor writes nothing where it runs
  fs::create_directories(file("cwd"));
  r = run_raw("cd " + file("cwd") + " && " + std::string(ALM_BINARY) + " doctor " + arm);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_empty(file("cwd")));
}

// The configuration reference (docs/configuration.md) is `alm config-keys`, generated from the
// schema: a key added, removed or redocumented without regenerating it fails here.
TEST_F(Cli, TheConfigurationReferenceIsTheSchemasOwnListing) {
  const auto r = run("config-keys");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string doc = alm::io::read_file(std::string(ALM_SOURCE_DIR) + "/docs/configuration.md");
  const std::string begin = "<!-- BEGIN alm config-keys -->\n", end = "<!-- END alm config-keys -->\n";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << "docs/configuration.md lacks the line " << begin;
  ASSERT_NE(e, std::string::npos) << "docs/configuration.md lacks the line " << end;
  ASSERT_LT(b, e);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), r.out)
      << "docs/configuration.md is not current: regenerate the text between its markers with `alm config-keys`";
  int keys = 0;
  for (std::size_t p = r.out.find("\n| `"); p != std::string::npos; p = r.out.find("\n| `", p + 1)) ++keys;
  EXPECT_GT(keys, 70);
}

TEST_F(Cli, StreamsAreReproducible) {
  const auto a = run("lwpr stream joints-7 --rows 50 --seed 3");
  const auto b = run("lwpr stream joints-7 --rows 50 --seed 3");
  const auto c = run("lwpr stream joints-7 --rows 50 --seed 4");
  ASSERT_EQ(a.code, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  std::size_t lines = 0;
  for (char ch : a.out) lines += ch == '\n';
  EXPECT_EQ(lines, 51u);  // header comment + 50 rows
}

}  // namespace
