// `alm run` and `alm sweep` from the command line: run directories, streamed steps, signals,
// resumed sweeps, and results that are never overwritten.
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

// steps.csv is written as the run goes, so memory stays bounded however long
// a run is, a run killed outright keeps what it did up to about a second before, and INCOMPLETE
// says why a run stopped whenever the process can still say it.
// `alm run` restarts itself once with glibc asked for huge pages where the kernel gives them only
// when asked; the results are the same byte for byte as without (the tunable set to 0).
TEST_F(Cli, HugePagesChangeNoResult) {
  const std::string arm2 = std::string(ALM_SOURCE_DIR) + "/configs/arm2.toml --set max_trials=1";
  auto a = run_raw("env -u GLIBC_TUNABLES " + std::string(ALM_BINARY) + " run " + arm2 + " --out " + file("asked"));
  ASSERT_EQ(a.code, 0) << a.err;
  auto b = run_raw("env GLIBC_TUNABLES=glibc.malloc.hugetlb=0 " + std::string(ALM_BINARY) + " run " + arm2 + " --out " + file("plain"));
  ASSERT_EQ(b.code, 0) << b.err;
  for (const char* f : {"steps.csv", "trials.csv", "model.alm"})
    EXPECT_EQ(alm::io::read_file(file("asked/") + f), alm::io::read_file(file("plain/") + f)) << f;
}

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
  auto r = run("sweep " + sweep_file("both.toml", true) + " --jobs 2 --out " + file("both") + " --log " + file("both.log"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("[4/4]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sweep: nmse_pooled: seed 2 (2 of 2)"), std::string::npos) << r.err;  // the scoring after the runs says where it is
  EXPECT_EQ(alm::io::read_file(file("both.log")), r.err);  // --log: every line the sweep said, as it said it (not a terminal: plain lines)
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

// A sweep stopped by SIGINT (its finished runs kept, the running ones marked
// INCOMPLETE) and resumed gives the results of a sweep never stopped; finished runs are never
// touched, and a resume that would mix configurations is refused. --tabulate lists what is missing.
TEST_F(Cli, AnInterruptedSweepResumesToTheSameResults) {
  const std::string configs = std::string(ALM_SOURCE_DIR) + "/configs/";
  // (every steps.csv kept, to compare them all)
  write("s.toml", "seeds = 2\nkeep_steps = \"all\"\n[[group]]\nname = \"quick\"\nconfig = \"" + configs +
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

// A second run never fails for its default directory and never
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

}  // namespace
