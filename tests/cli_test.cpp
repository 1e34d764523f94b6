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

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

class Cli : public alm::test::TempDirTest {
 protected:

  Result run(const std::string& args) const { return run_raw(std::string(ALM_BINARY) + " " + args); }

  Result run_raw(const std::string& command) const {
    const std::string err = file("stderr.txt");
    const std::string cmd = command + " 2>" + err;
    Result r{};
    FILE* p = ::popen(cmd.c_str(), "r");
    std::array<char, 4096> buf{};
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = fs::exists(err) ? alm::io::read_file(err) : "";
    return r;
  }

  void write(const std::string& name, const std::string& text) const { alm::io::write_atomically(file(name), text); }

  // Runs `command` in the background and sends it `signal` once `path` holds more than `lines`
  // lines (and `extra` seconds later), however slow the machine (sanitizers, a loaded CI host):
  // a fixed timeout used to fire before a slow start had written anything. At most 120 s.
  Result signal_when(const std::string& command, const std::string& signal, const std::string& path, long lines, double extra = 0.0) const {
    const std::string wait = "n=0; until [ -f '" + path + "' ] && [ \"$(wc -l < '" + path + "')\" -gt " + std::to_string(lines) +
                             " ]; do sleep 0.05; n=$((n+1)); [ $n -gt 2400 ] && break; done";
    return run_raw("sh -c '" + escaped(command) + " & pid=$!; " + escaped(wait) + "; sleep " + std::to_string(extra) + "; kill -" + signal +
                   " $pid; wait $pid'");
  }
  static std::string escaped(const std::string& s) {  // for a single-quoted sh -c argument
    std::string out;
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out;
  }

  void make_cross() const {
    ASSERT_EQ(run("lwpr stream cross --rows 3000 --seed 2 --out " + file("train.csv")).code, 0);
    ASSERT_EQ(run("lwpr stream cross --test --out " + file("test.csv")).code, 0);
  }
};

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

  // Issue 10, item 7: a huge token is quoted in part, a NUL byte is shown (not a cut message), a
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

TEST_F(Cli, RunWritesARunDirectoryAndSigintLeavesItIncomplete) {
  const std::string configs = std::string(ALM_SOURCE_DIR) + "/configs/";
  auto r = run("run " + configs + "particle.toml --out " + file("run1") + " --set seed=2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(file("run1/summary.json")));
  EXPECT_EQ(nlohmann::json::parse(r.out)["seed"].get<int>(), 2);

  r = run("run " + configs + "particle.toml --out " + file("run2") + " --set theta=0");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("error: --set theta: key 'theta' must be > 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("run2")));
  r = run("run " + configs + "particle.toml --out " + file("run2") + " --set lwpr.confidence_model=nonsense");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("key 'lwpr.confidence_model'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("calibrated or reference"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("run2")));
  r = run("run " + configs + "particle.toml --out " + file("run2") + " --set strategy=lazy");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("strategy"), std::string::npos) << r.err;
  r = run("run " + file("none.toml"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("none.toml"), std::string::npos) << r.err;

  // SIGINT once a long run (random flailing with a large budget) has written its first steps
  r = signal_when(std::string(ALM_BINARY) + " run " + configs + "arm2-random.toml --set arm.flail_budget=10000000 --set arm.nmse_threshold=1e-9 --out " +
                      file("run3"),
                  "INT", file("run3/steps.csv"), 1);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_TRUE(fs::exists(file("run3/INCOMPLETE")));
  EXPECT_FALSE(fs::exists(file("run3/summary.json")));
  EXPECT_TRUE(fs::exists(file("run3/steps.csv")));  // what was done is kept
}

// The peak memory of a command (sh -c, exec'd), in KiB.
long max_rss_kib(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    // AddressSanitizer keeps freed memory in quarantine (256 MB by default): in the sanitizer
    // build, peak memory would measure the quarantine, not the program
    const char* asan = std::getenv("ASAN_OPTIONS");
    const std::string options = std::string(asan ? asan : "") + (asan && *asan ? ":" : "") + "quarantine_size_mb=0:thread_local_quarantine_size_kb=0";
    ::setenv("ASAN_OPTIONS", options.c_str(), 1);
    ::execl("/bin/sh", "sh", "-c", ("exec " + command + " > /dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? ru.ru_maxrss : -1;
}

// Issue 10, item 6: steps.csv is written as the run goes, so memory stays bounded however long
// a run is, a run killed outright keeps what it did up to about a second before, and INCOMPLETE
// says why a run stopped whenever the process can still say it.
TEST_F(Cli, ARunStreamsItsStepsAndSaysWhyItStopped) {
  const std::string arm = std::string(ALM_SOURCE_DIR) + "/configs/arm2.toml --set arm.nmse_threshold=1e-12";
  // 3,000 steps a trial: 5 trials against 25; the steps used to stay in memory (about 2.5 MB a trial)
  const long small = max_rss_kib(std::string(ALM_BINARY) + " run " + arm + " --set max_trials=5 --out " + file("m5"));
  const long large = max_rss_kib(std::string(ALM_BINARY) + " run " + arm + " --set max_trials=25 --out " + file("m25"));
  ASSERT_GT(small, 0);
  ASSERT_GT(large, 0);
  EXPECT_LT(large - small, 8 * 1024) << small << " KiB for 5 trials, " << large << " KiB for 25";

  auto rows = [&](const std::string& run) {
    const std::string text = alm::io::read_file(file(run + "/steps.csv"));
    return static_cast<long>(std::count(text.begin(), text.end(), '\n')) - 1;
  };
  const std::string longrun = std::string(ALM_BINARY) + " run " + arm + " --set max_trials=100000 --out ";
  // SIGKILL: nobody can write a note, but all but the last second of steps are on disk
  signal_when(longrun + file("killed"), "KILL", file("killed/steps.csv"), 1000);
  EXPECT_GT(rows("killed"), 1000);
  EXPECT_EQ(alm::io::read_file(file("killed/INCOMPLETE")), "running\n");
  EXPECT_FALSE(fs::exists(file("killed/summary.json")));
  // a crash: the note says so
  signal_when(longrun + file("crashed"), "SEGV", file("crashed/steps.csv"), 1);
  EXPECT_EQ(alm::io::read_file(file("crashed/INCOMPLETE")), "crashed: signal 11\n");
  EXPECT_GT(rows("crashed"), 0);
  // a write that fails (files limited to 200 KiB): the note says which and why
  const auto r = run_raw("sh -c \"trap '' XFSZ; ulimit -f 200; exec " + longrun + file("full") + "\"");
  EXPECT_NE(r.code, 0);
  const std::string note = alm::io::read_file(file("full/INCOMPLETE"));
  EXPECT_NE(note.find("failed: "), std::string::npos) << note;
  EXPECT_NE(note.find("steps.csv: write failed (File too large)"), std::string::npos) << note;
  EXPECT_NE(r.err.find("write failed"), std::string::npos) << r.err;
}

// A sweep runs every run as its own process (experiment::LocalPool), scores every model on the
// states all runs of its seed visited (nmse_pooled) and tabulates them; a signal to the sweep
// alone stops its runs too, and no table is written.
TEST_F(Cli, ASweepRunsItsGridScoresEveryModelOnCommonStatesAndStopsOnASignal) {
  const std::string configs = std::string(ALM_SOURCE_DIR) + "/configs/";
  auto sweep_file = [&](const std::string& name, bool both) {
    std::string text = "seeds = 2\n[[group]]\nname = \"active\"\nconfig = \"" + configs + "particle.toml\"\n";
    if (both) text += "[[group]]\nname = \"random\"\nconfig = \"" + configs + "particle-random.toml\"\n";
    write(name, text);
    return file(name);
  };
  auto r = run("sweep " + sweep_file("both.toml", true) + " --jobs 2 --out " + file("both"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[4/4]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sweep: nmse_pooled: seed 2 (2 of 2)"), std::string::npos) << r.err;  // the scoring after the runs says where it is
  for (const char* run_dir : {"both/active/seed1", "both/active/seed2", "both/random/seed1", "both/random/seed2"})
    EXPECT_TRUE(fs::exists(file(std::string(run_dir) + "/summary.json"))) << run_dir;
  const std::string table = alm::io::read_file(file("both/table.md"));
  EXPECT_NE(table.find("| active (2/2 runs) | random (2/2 runs) |"), std::string::npos) << table;
  EXPECT_NE(table.find("| nmse_pooled |"), std::string::npos) << table;
  EXPECT_NE(table.find("| samples_high_gain |"), std::string::npos) << table;
  // pooled means pooled: the active group alone is scored on fewer states and gets other numbers
  r = run("sweep " + sweep_file("one.toml", false) + " --out " + file("one"));
  ASSERT_EQ(r.code, 0) << r.err;
  auto pooled = [&](const std::string& csv) {
    std::istringstream in(alm::io::read_file(csv));
    for (std::string line; std::getline(in, line);)
      if (line.rfind("active,", 0) == 0 && line.find(",nmse_pooled,") != std::string::npos) return line;
    return std::string("(none)");
  };
  EXPECT_NE(pooled(file("both/table.csv")), "(none)");
  EXPECT_NE(pooled(file("one/table.csv")), "(none)");
  EXPECT_NE(pooled(file("both/table.csv")), pooled(file("one/table.csv")));

  // SIGTERM to the sweep process only (not to its process group), once both of its first two runs
  // have written steps
  const std::string slow = "seeds = 4\n[[group]]\nname = \"flail\"\nconfig = \"" + configs +
                           "arm2-random.toml\"\nset = [\"arm.flail_budget=10000000\", \"arm.nmse_threshold=1e-9\"]\n";
  write("slow.toml", slow);
  r = signal_when(std::string(ALM_BINARY) + " sweep " + file("slow.toml") + " --jobs 2 --out " + file("slow"), "TERM", file("slow/flail/seed2/steps.csv"), 1,
                  0.2);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("slow/table.md")));
  int stopped = 0;
  for (int seed = 1; seed <= 4; ++seed) {
    const std::string dir = file("slow/flail/seed" + std::to_string(seed));
    if (!fs::exists(dir)) continue;  // never started
    EXPECT_FALSE(fs::exists(dir + "/summary.json")) << dir;
    stopped += fs::exists(dir + "/INCOMPLETE") && alm::io::read_file(dir + "/INCOMPLETE").find("interrupted") != std::string::npos;
  }
  EXPECT_EQ(stopped, 2);  // the two that were running were told to stop, and said so
}

// Issue 15, item 2: `alm fit --learner ssgp` takes alm lwpr fit's options and prints its keys,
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
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"fit --learner gp" + data, "--learner: no learner 'gp' (lwpr, ssgp)"},
           {"fit --learner ssgp --set features=7" + data, "'features' must be even"},
           {"fit --learner ssgp --save " + file("m.xml") + data, "SSGP writes its own format only"},
           {"fit --learner ssgp --set features=40 --load " + file("m.ssgp") + data, "--set with --load"},
           {"fit --learner ssgp --epochs 0 --load " + file("test.csv") + data, "not an ALM SSGP model"}}) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 1) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
  }
}

// Issue 14, item 2: a sweep stopped by SIGINT (its finished runs kept, the running ones marked
// INCOMPLETE) and resumed gives the results of a sweep never stopped; finished runs are never
// touched, and a resume that would mix configurations is refused. --tabulate lists what is missing.
TEST_F(Cli, AnInterruptedSweepResumesToTheSameResults) {
  const std::string configs = std::string(ALM_SOURCE_DIR) + "/configs/";
  write("s.toml", "seeds = 2\n[[group]]\nname = \"quick\"\nconfig = \"" + configs +
                      "particle.toml\"\n[[group]]\nname = \"slow\"\nconfig = \"" + configs +
                      "arm2-random.toml\"\nset = [\"arm.flail_budget=20000\", \"arm.nmse_threshold=1e-9\"]\n");
  auto r = run("sweep " + file("s.toml") + " --jobs 2 --out " + file("ref"));
  ASSERT_EQ(r.code, 0) << r.err;

  // The sweep in the background, SIGINT once the quick runs have finished and both slow ones run.
  const std::string out = file("cut");
  std::vector<std::string> args = {ALM_BINARY, "sweep", file("s.toml"), "--jobs", "2", "--out", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, file("cut.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  auto started = [&](const std::string& run) { return fs::exists(out + "/" + run + "/steps.csv"); };
  for (int k = 0; k < 3000 && !(fs::exists(out + "/quick/seed1/summary.json") && fs::exists(out + "/quick/seed2/summary.json") &&
                                 started("slow/seed1") && started("slow/seed2"));
       ++k)
    ::usleep(10000);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130) << alm::io::read_file(file("cut.err"));
  for (const char* slow : {"slow/seed1", "slow/seed2"}) {
    ASSERT_TRUE(fs::exists(out + "/" + slow + "/INCOMPLETE")) << slow;  // the runs that were going were stopped and said so
    EXPECT_NE(alm::io::read_file(out + "/" + slow + "/INCOMPLETE").find("interrupted"), std::string::npos);
    EXPECT_FALSE(fs::exists(out + "/" + slow + "/summary.json"));
  }
  EXPECT_FALSE(fs::exists(out + "/table.md"));

  // --tabulate now: a table, but one that says it is not complete, and a non-zero exit
  r = run("sweep " + file("s.toml") + " --out " + out + " --tabulate");
  EXPECT_EQ(r.code, 1) << r.err;
  std::string table = alm::io::read_file(out + "/table.md");
  EXPECT_EQ(table.rfind("**Incomplete sweep: 2 of 4 runs have no result**", 0), 0u) << table;
  EXPECT_NE(table.find("- slow seed1: INCOMPLETE: interrupted after "), std::string::npos) << table;
  EXPECT_NE(table.find("| slow (0/2 runs) |"), std::string::npos) << table;

  // A resume with another configuration would mix results: refused, nothing touched.
  const auto quick_summary = out + "/quick/seed1/summary.json";
  const auto before = fs::last_write_time(quick_summary);
  const std::string quick_text = alm::io::read_file(quick_summary);
  r = run("sweep " + file("s.toml") + " --out " + out + " --resume --set max_trials=2");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("quick/seed1/config.toml: this finished run was made with another configuration"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out + "/slow/seed1/INCOMPLETE"));

  sleep(1);  // a rewritten file would have a later time
  r = run("sweep " + file("s.toml") + " --out " + out + " --resume --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("2 of 4 runs finished (left as they are), 2 to run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2/2]"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[3/"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(quick_summary), before);
  EXPECT_EQ(alm::io::read_file(quick_summary), quick_text);
  auto untimed = [](const std::string& path) {
    auto j = nlohmann::json::parse(alm::io::read_file(path));
    j.erase("wall_seconds");
    j.erase("x_realtime");
    return j.dump();
  };
  for (const char* run_dir : {"quick/seed1", "quick/seed2", "slow/seed1", "slow/seed2"}) {
    const std::string a = file(std::string("ref/") + run_dir), b = out + "/" + run_dir;
    EXPECT_EQ(alm::io::read_file(a + "/steps.csv") == alm::io::read_file(b + "/steps.csv"), true) << run_dir;
    EXPECT_EQ(untimed(a + "/summary.json"), untimed(b + "/summary.json")) << run_dir;
    EXPECT_FALSE(fs::exists(b + "/INCOMPLETE")) << run_dir;
  }
  auto untimed_table = [](const std::string& path) {
    std::istringstream in(alm::io::read_file(path));
    std::string kept;
    for (std::string line; std::getline(in, line);)
      if (line.find("wall_seconds") == std::string::npos && line.find("x_realtime") == std::string::npos) kept += line + "\n";
    return kept;
  };
  EXPECT_EQ(untimed_table(file("ref/table.md")), untimed_table(out + "/table.md"));
  EXPECT_EQ(untimed_table(file("ref/table.csv")), untimed_table(out + "/table.csv"));

  // the tables from the summaries alone (a large grid): no nmse_pooled row, the rest the same
  r = run("sweep " + file("s.toml") + " --out " + out + " --tabulate --no-pooled");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("no common-states scoring (--no-pooled)"), std::string::npos) << r.err;
  table = alm::io::read_file(out + "/table.md");
  EXPECT_EQ(table.find("nmse_pooled"), std::string::npos) << table;
  EXPECT_NE(table.find("| nmse_task |"), std::string::npos) << table;

  // a finished sweep resumed runs nothing and tabulates again
  r = run("sweep " + file("s.toml") + " --out " + out + " --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("4 of 4 runs finished (left as they are), 0 to run"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[1/"), std::string::npos) << r.err;

  // options that do not go together, refused before anything is read
  for (const char* bad : {" --resume --force", " --no-wait", " --slurm-partition x", " --tabulate --resume", " --slurm --jobs 2"}) {
    r = run("sweep " + file("s.toml") + " --out " + file("never") + bad);
    EXPECT_EQ(r.code, 1) << bad;
    EXPECT_EQ(r.err.rfind("error: sweep: ", 0), 0u) << bad << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(file("never")));
}

// Issue 12, items 2, 5 and 6: a second run never fails for its default directory and never
// replaces an earlier one (it is numbered); --force replaces only a run directory; a sweep checks
// every run directory before it starts anything, so a repeated sweep no longer fails all its runs
// and rewrites the earlier tables as empty ones.
TEST_F(Cli, RunsAndSweepsNeverOverwriteEarlierResults) {
  const std::string particle = std::string(ALM_SOURCE_DIR) + "/configs/particle.toml --set max_trials=1 --set max_steps=300";
  const std::string in_dir = "cd " + dir_.string() + " && " + std::string(ALM_BINARY) + " ";
  auto r = run_raw(in_dir + "run " + particle);
  ASSERT_EQ(r.code, 0) << r.err;  // max_steps=300 does not reach the goal, but the run is complete
  EXPECT_NE(r.err.find("run directory: runs/particle-seed1\n"), std::string::npos) << r.err;
  r = run_raw(in_dir + "run " + particle);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("run directory: runs/particle-seed1-2\n"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(file("runs/particle-seed1/summary.json")));
  EXPECT_TRUE(fs::exists(file("runs/particle-seed1-2/summary.json")));
  r = run_raw(in_dir + "run " + particle + " --seed 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(alm::io::read_file(file("runs/particle-seed3/config.toml")).find("seed = 3\n"), std::string::npos);

  // --out: refused when taken, replaced with --force (a run directory only)
  r = run("run " + particle + " --out " + file("mine"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("run " + particle + " --seed 2 --out " + file("mine"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_NE(alm::io::read_file(file("mine/config.toml")).find("seed = 1\n"), std::string::npos);  // untouched
  r = run("run " + particle + " --seed 2 --force --out " + file("mine"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(alm::io::read_file(file("mine/config.toml")).find("seed = 2\n"), std::string::npos);
  fs::create_directories(file("notes"));
  write("notes/config.toml", "seed = 1\n");
  write("notes/thesis.tex", "months of work\n");
  r = run("run " + particle + " --force --out " + file("notes"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("not a run directory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("thesis.tex"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(file("notes/thesis.tex")));

  // a directory where a configuration belongs (item 3): an error that says what to give instead
  r = run("run " + file("mine") + " --out " + file("never"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is a directory, not a configuration file (a run directory? its resolved configuration is " + file("mine") + "/config.toml)"),
            std::string::npos)
      << r.err;
  r = run("view " + file("mine") + " --out " + file("never"));  // alm view replays a run directory: --out does not apply
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("alm view RUN_DIR replays a run"), std::string::npos) << r.err;
  fs::create_directories(file("empty"));
  r = run("view " + file("empty"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is a directory, not a configuration file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("never")));

  // a sweep run again into the same directory: refused before anything runs, tables kept
  const std::string configs = std::string(ALM_SOURCE_DIR) + "/configs/";
  write("s.toml", "seeds = 2\n[[group]]\nname = \"active\"\nconfig = \"" + configs + "particle.toml\"\n");
  r = run("sweep " + file("s.toml") + " --set max_trials=1 --out " + file("s"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(alm::io::read_file(file("s/active/seed2/config.toml")).find("max_trials = 1\n"), std::string::npos);  // --set reached the runs
  const std::string table = alm::io::read_file(file("s/table.md"));
  r = run("sweep " + file("s.toml") + " --out " + file("s"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("2 of the sweep's 2 run directories exist"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("[1/2]"), std::string::npos) << r.err;  // nothing ran
  EXPECT_EQ(alm::io::read_file(file("s/table.md")), table);
  r = run("sweep " + file("s.toml") + " --set max_trials=1 --force --out " + file("s"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(alm::io::read_file(file("s/table.md")).find("active (2/2 runs)"), std::string::npos);

  // a configuration that cannot work is refused before any run starts (the particle takes no
  // pid_completion)
  r = run("sweep " + file("s.toml") + " --set strategy=pid_completion --out " + file("refused"));
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("key 'strategy': pid_completion cannot explore the particle task"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("refused")));
  // a sweep in which no run finished writes no table (the runs fail at their first step: the
  // particle starts on the surface's pole)
  r = run("sweep " + file("s.toml") + " --set 'plant.surface=1/(x-1)' --set 'plant.slope=-1/(x-1)^2' --set plant.x0=1 --out " + file("failing"));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("no run finished; no table written"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("failing/table.md")));
  EXPECT_FALSE(fs::exists(file("failing/table.csv")));

  r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("alm ", 0), 0u) << r.out;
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
