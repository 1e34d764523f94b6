// `alm sweep --slurm` against a real one-node Slurm cluster (scripts/slurm-local, started by the
// ctest fixture tests/slurm_cluster.sh): the same results as a local sweep, the job and task ids
// in every run directory, a task that dies on the cluster reported and resumed, and bad input
// refused before anything is submitted. Skipped, saying so, where no cluster can run.
#include <alm/io/atomic_file.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

class Slurm : public ::testing::Test {
 protected:
  fs::path dir_ = fs::temp_directory_path() / ("alm_slurm_test." + std::to_string(::getpid()));
  const std::string configs_ = std::string(ALM_SOURCE_DIR) + "/configs/";

  void SetUp() override {
    if (std::system((std::string(ALM_SOURCE_DIR) + "/scripts/slurm-local status >/dev/null 2>&1").c_str()) != 0) {
      GTEST_SKIP() << "no local Slurm cluster runs (tests/slurm_cluster.sh could not start one: not root, or slurm-wlm and munge missing)";
    }
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& n) const { return (dir_ / n).string(); }

  Result run(const std::string& args, const std::string& env = "") const {
    const std::string err = file("stderr.txt");
    const std::string cmd = env + " " + std::string(ALM_BINARY) + " " + args + " 2>" + err;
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

  // `alm ARGS...` in the background, its stderr into `err`.
  pid_t spawn(std::vector<std::string> args, const std::string& err) const {
    args.insert(args.begin(), ALM_BINARY);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    return pid;
  }

  void write(const std::string& name, const std::string& text) const { alm::io::write_atomically(file(name), text); }

  static std::string untimed_summary(const std::string& path) {
    auto j = nlohmann::json::parse(alm::io::read_file(path));
    j.erase("wall_seconds");
    j.erase("x_realtime");
    return j.dump();
  }
  static std::string untimed_table(const std::string& path) {
    std::istringstream in(alm::io::read_file(path));
    std::string kept;
    for (std::string line; std::getline(in, line);)
      if (line.find("wall_seconds") == std::string::npos && line.find("x_realtime") == std::string::npos) kept += line + "\n";
    return kept;
  }
  // Every run's steps.csv and summary (without its timing), and the tables, of two sweeps.
  void expect_same_results(const std::string& a, const std::string& b, const std::vector<std::string>& runs) const {
    for (const auto& run_dir : runs) {
      EXPECT_TRUE(alm::io::read_file(a + "/" + run_dir + "/steps.csv") == alm::io::read_file(b + "/" + run_dir + "/steps.csv")) << b << " " << run_dir;
      EXPECT_EQ(untimed_summary(a + "/" + run_dir + "/summary.json"), untimed_summary(b + "/" + run_dir + "/summary.json")) << b << " " << run_dir;
    }
    EXPECT_EQ(untimed_table(a + "/table.md"), untimed_table(b + "/table.md")) << b;
    EXPECT_EQ(untimed_table(a + "/table.csv"), untimed_table(b + "/table.csv")) << b;
  }
};

// The same sweep with --jobs 1, --jobs 2 and on Slurm, the same
// results; the array job's id in the output and in every run directory.
TEST_F(Slurm, ASweepOnSlurmGivesTheResultsOfALocalSweep) {
  write("s.toml", "seeds = 2\nkeep_steps = \"all\"\n[[group]]\nname = \"active\"\nconfig = \"" + configs_ + "particle.toml\"\n[[group]]\nname = \"random\"\nconfig = \"" +
                      configs_ + "particle-random.toml\"\n[[group]]\nname = \"arm\"\nconfig = \"" + configs_ + "arm2.toml\"\nset = [\"max_trials=2\"]\n");  // every steps.csv kept, to compare
  const std::vector<std::string> runs = {"active/seed1", "active/seed2", "random/seed1", "random/seed2", "arm/seed1", "arm/seed2"};
  auto r = run("sweep " + file("s.toml") + " --jobs 1 --out " + file("jobs1"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("sweep " + file("s.toml") + " --jobs 2 --out " + file("jobs2"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("sweep " + file("s.toml") + " --slurm --slurm-poll 0.3 --slurm-mem 500M --out " + file("slurm"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex("slurm: submitted 6 runs as array job ([0-9]+)\n"))) << r.err;
  const long job = std::stol(m[1]);
  EXPECT_NE(r.err.find("slurm: job " + m[1].str() + ": 6 finished, 0 running, 0 pending, 0 failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[6/6]"), std::string::npos) << r.err;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string dir = file("slurm/" + runs[i]);
    ASSERT_TRUE(fs::exists(dir + "/slurm.json")) << dir;
    const auto placement = nlohmann::json::parse(alm::io::read_file(dir + "/slurm.json"));
    EXPECT_EQ(placement.value("array_job_id", -1L), job) << dir;
    EXPECT_EQ(placement.value("array_task_id", -1L), static_cast<long>(i)) << dir;  // task i is run i of the plan
    EXPECT_EQ(placement.value("partition", std::string()), "local") << dir;
    EXPECT_FALSE(fs::exists(file("jobs1/" + runs[i] + "/slurm.json")));  // only runs on Slurm say so
  }
  expect_same_results(file("jobs1"), file("jobs2"), runs);
  expect_same_results(file("jobs1"), file("slurm"), runs);
}

// A task that dies on the cluster (here: cancelled while it runs) is
// reported with its exit state and logs, the others go on, the table says what is missing; the
// sweep resumed on Slurm redoes that run only and ends with the results of a local sweep.
TEST_F(Slurm, ARunThatDiesOnTheClusterIsReportedAndResumed) {
  write("s.toml", "seeds = 2\n[[group]]\nname = \"quick\"\nconfig = \"" + configs_ + "particle.toml\"\n[[group]]\nname = \"slow\"\nconfig = \"" +
                      configs_ + "arm2-random.toml\"\nseeds = 1\nset = [\"arm.flail_budget=20000\", \"arm.nmse_threshold=1e-9\"]\n");
  auto r = run("sweep " + file("s.toml") + " --slurm --out " + file("bad"));
  EXPECT_EQ(r.code, 1);  // a group has no key 'seeds'
  EXPECT_NE(r.err.find("s.toml:8: unknown group key 'seeds'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("bad")));
  write("s.toml", "seeds = 2\nkeep_steps = \"all\"\n[[group]]\nname = \"quick\"\nconfig = \"" + configs_ + "particle.toml\"\n[[group]]\nname = \"slow\"\nconfig = \"" +
                      configs_ + "arm2-random.toml\"\nset = [\"arm.flail_budget=20000\", \"arm.nmse_threshold=1e-9\"]\n");  // every steps.csv kept, to compare
  const std::vector<std::string> runs = {"quick/seed1", "quick/seed2", "slow/seed1", "slow/seed2"};
  r = run("sweep " + file("s.toml") + " --jobs 2 --out " + file("local"));
  ASSERT_EQ(r.code, 0) << r.err;

  const std::string out = file("cluster");
  const pid_t pid = spawn({"sweep", file("s.toml"), "--slurm", "--slurm-poll", "0.3", "--out", out}, file("cluster.err"));
  ASSERT_GT(pid, 0);
  for (int k = 0; k < 6000 && !fs::exists(out + "/slow/seed1/steps.csv"); ++k) ::usleep(10000);
  ASSERT_TRUE(fs::exists(out + "/slow/seed1/steps.csv")) << "run 2 never started";
  std::string job;
  std::istringstream(alm::io::read_file(out + "/slurm/jobs.txt")) >> job;
  ASSERT_EQ(std::system(("scancel " + job + "_2").c_str()), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const std::string err = alm::io::read_file(file("cluster.err"));
  ASSERT_TRUE(WIFEXITED(status)) << err;
  EXPECT_EQ(WEXITSTATUS(status), 1) << err;
  EXPECT_NE(err.find("slow seed=1: FAILED ("), std::string::npos) << err;
  EXPECT_NE(err.find("Slurm: CANCELLED"), std::string::npos) << err;
  EXPECT_NE(err.find("see " + out + "/slow/seed1.log and "), std::string::npos) << err;
  EXPECT_NE(err.find("error: sweep: 1 of 4 runs have no result"), std::string::npos) << err;
  const std::string table = alm::io::read_file(out + "/table.md");
  EXPECT_EQ(table.rfind("**Incomplete sweep: 1 of 4 runs have no result**", 0), 0u) << table;
  EXPECT_NE(table.find("- slow seed1: "), std::string::npos) << table;
  EXPECT_NE(table.find("| slow (1/2 runs) |"), std::string::npos) << table;
  EXPECT_TRUE(fs::exists(out + "/slow/seed2/summary.json"));  // the others went on
  EXPECT_TRUE(fs::exists(out + "/slow/seed1/INCOMPLETE"));    // the run said it was stopped

  const auto kept = fs::last_write_time(out + "/slow/seed2/summary.json");
  r = run("sweep " + file("s.toml") + " --slurm --slurm-poll 0.3 --resume --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("3 of 4 runs finished (left as they are), 1 to run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("slurm: submitted 1 runs as array job"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(out + "/slow/seed2/summary.json"), kept);
  const auto placement = nlohmann::json::parse(alm::io::read_file(out + "/slow/seed1/slurm.json"));
  EXPECT_EQ(placement.value("array_task_id", -1L), 2);
  EXPECT_NE(std::to_string(placement.value("array_job_id", -1L)), job);  // the new array's
  expect_same_results(file("local"), out, runs);
}

// Bad input: each refused with a clear message and a non-zero exit, nothing submitted
// and no table.
TEST_F(Slurm, BadInputIsRefusedBeforeAnythingIsSubmitted) {
  write("s.toml", "seeds = 1\n[[group]]\nname = \"active\"\nconfig = \"" + configs_ + "particle.toml\"\n");
  auto r = run("sweep " + file("s.toml") + " --slurm --slurm-partition nosuch --out " + file("a"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error: sweep --slurm: unknown partition 'nosuch' (the cluster has: local); nothing was submitted"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("a")));

  r = run("sweep " + file("s.toml") + " --slurm --out " + file("b"), "PATH=/nonexistent");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error: sweep --slurm: sbatch not found on PATH"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("b")));

  // a controller that does not answer: the cluster's configuration with another port
  std::string conf = alm::io::read_file("/etc/slurm/slurm.conf");
  write("dead.conf", conf + "SlurmctldPort=9\nMessageTimeout=1\n");
  r = run("sweep " + file("s.toml") + " --slurm --out " + file("c"), "SLURM_CONF=" + file("dead.conf"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error: sweep --slurm: the Slurm controller does not answer (sinfo: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("c")));

  // sbatch refuses: more memory per run than the node has
  r = run("sweep " + file("s.toml") + " --slurm --slurm-mem 100T --out " + file("d"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("error: sweep --slurm: sbatch refused the sweep ("), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(file("d/table.md")));
  EXPECT_FALSE(fs::exists(file("d/active")));
}

}  // namespace
