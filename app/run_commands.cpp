#include "run_commands.hpp"

#include <alm/experiment/run.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <fcntl.h>
#include <unistd.h>

namespace alm::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// A fatal signal (a crash, an abort) still says so in the run's INCOMPLETE file before the
// process dies as it would have: only async-signal-safe calls, on a path prepared beforehand.
char g_incomplete[4096] = {};
extern "C" void on_fatal_signal(int sig) {
  const int fd = ::open(g_incomplete, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd >= 0) {
    char msg[64] = "crashed: signal ";
    std::size_t n = std::strlen(msg);
    char digits[8];
    int k = 0;
    for (int v = sig; v > 0 && k < 7; v /= 10) digits[k++] = static_cast<char>('0' + v % 10);
    while (k > 0) msg[n++] = digits[--k];
    msg[n++] = '\n';
    [[maybe_unused]] const ssize_t w = ::write(fd, msg, n);
    ::close(fd);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void note_fatal_signals_in(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / "INCOMPLETE").string();
  if (path.size() >= sizeof g_incomplete) return;  // too long to keep: no note, the default death
  std::memcpy(g_incomplete, path.c_str(), path.size() + 1);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sa.sa_flags = static_cast<int>(SA_RESETHAND);
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace

int run_experiment(const RunCommand& o) {
  const auto config = experiment::Config::load(o.config, o.sets);
  std::string out = o.out;
  if (out.empty()) {
    out = "runs/" + std::filesystem::path(o.config).stem().string() + "-seed" + std::to_string(config.integer("seed"));
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  experiment::RunOptions ro;
  ro.out_dir = out;
  ro.stop = &g_stop;
  ro.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  note_fatal_signals_in(out);
  const auto r = experiment::run(config, ro);
  g_incomplete[0] = '\0';  // the run is over: a later crash has nothing to note
  if (!r.complete) {
    std::fprintf(stderr, "interrupted: %s is marked INCOMPLETE\n", out.c_str());
    return 130;
  }
  std::cout << r.summary.dump(2) << std::endl;
  std::fprintf(stderr, "run directory: %s\n", out.c_str());
  return 0;
}

}  // namespace alm::app

#include <alm/experiment/sweep.hpp>
#include <alm/io/atomic_file.hpp>

#include <chrono>
#include <fcntl.h>
#include <map>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace alm::app {

namespace {

// Starts `alm run` for one sweep run as a child process, its output into run.log.
pid_t start_run(const experiment::SweepRun& r) {
  std::filesystem::create_directories(std::filesystem::path(r.out_dir).parent_path());
  const std::string log = r.out_dir + ".log";
  std::vector<std::string> args = {"/proc/self/exe", "run", r.config, "--out", r.out_dir};
  for (const auto& s : r.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("sweep: cannot start a process");
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace

int run_sweep(const SweepCommand& o) {
  std::string out = o.out.empty() ? "results/" + std::filesystem::path(o.sweep).stem().string() : o.out;
  const auto plan = experiment::plan_sweep(o.sweep, out);
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "sweep: %zu runs in %zu groups, %d at a time, into %s\n", plan.runs.size(), plan.groups.size(), jobs, out.c_str());
  std::map<pid_t, std::size_t> running;
  std::vector<nlohmann::json> summaries(plan.runs.size());
  std::size_t next = 0, done = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (done < plan.runs.size()) {
    while (!g_stop && next < plan.runs.size() && static_cast<int>(running.size()) < jobs) {
      running[start_run(plan.runs[next])] = next;
      ++next;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const std::size_t i = running.at(pid);
    running.erase(pid);
    ++done;
    const auto& r = plan.runs[i];
    const std::string summary = r.out_dir + "/summary.json";
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && std::filesystem::exists(summary);
    if (ok) {
      summaries[i] = nlohmann::json::parse(io::read_file(summary));
    } else {
      ++failed;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "[%zu/%zu] %s %s: %s (%.1f s elapsed)\n", done, plan.runs.size(), r.group.c_str(), r.sets.back().c_str(),
                 ok ? "done" : ("FAILED, see " + r.out_dir + ".log").c_str(), elapsed);
  }
  if (g_stop) {
    for (const auto& [pid, i] : running) ::kill(pid, SIGINT);
    for (std::size_t k = 0; k < running.size(); ++k) ::wait(nullptr);
    std::fprintf(stderr, "interrupted: the sweep's table was not written\n");
    return 130;
  }
  std::fprintf(stderr, "sweep: scoring every model on the states all runs of its seed visited (nmse_pooled)\n");
  experiment::add_pooled_nmse(plan, summaries);
  const auto table = experiment::tabulate(plan, summaries);
  io::write_atomically(out + "/table.csv", table.csv());
  io::write_atomically(out + "/table.md", table.markdown());
  std::cout << table.markdown();
  std::fprintf(stderr, "table: %s/table.md (%zu of %zu runs complete)\n", out.c_str(), plan.runs.size() - failed, plan.runs.size());
  return failed == 0 ? 0 : 1;
}

}  // namespace alm::app
