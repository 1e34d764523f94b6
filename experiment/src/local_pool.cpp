#include "alm/experiment/executor.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace alm::experiment {

namespace fs = std::filesystem;

namespace {

// Starts one run as a child process, its output into <run>.log: `program run ...`, or a fork
// calling run_in_child.
pid_t start(const std::string& program, const std::function<int(const SweepRun&)>& run_in_child, const SweepRun& r) {
  fs::create_directories(fs::path(r.out_dir).parent_path());
  const std::string log = r.out_dir + ".log";
  std::vector<std::string> args = {program, "run", r.config, "--out", r.out_dir};
  for (const auto& s : r.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // What this process has buffered is written once, here, not again by the child.
  std::fflush(nullptr);
  std::cout.flush();
  std::cerr.flush();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("sweep: cannot start a process");
  if (pid == 0) {
    // A run never outlives its sweep: were the sweep killed (SIGKILL, a crash), a run left going
    // would write into a directory a resumed sweep clears and redoes. It dies with the sweep and
    // leaves its INCOMPLETE, which --resume redoes.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);  // the sweep died before the line above
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);  // the pool blocks SIGCHLD; the run must not inherit that
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (run_in_child) {
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      int code = 1;
      try {
        code = run_in_child(r);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
      } catch (...) {
        std::fprintf(stderr, "error: unknown exception\n");
      }
      std::cout.flush();
      std::fflush(nullptr);
      ::_exit(code);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// The last "error: ..." line of a run's log (what made it fail, in its own words), at most 300
// characters; "" if there is none.
std::string last_error(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("error: ", 0) == 0) last = line.substr(7);
  if (last.size() > 300) last = last.substr(0, 297) + "...";
  return last;
}

}  // namespace

LocalPool::LocalPool(std::string program, int jobs) : program_(std::move(program)), jobs_(jobs) {
  if (jobs_ < 1) throw std::invalid_argument("sweep: jobs must be >= 1");
}

LocalPool::LocalPool(std::function<int(const SweepRun&)> run_in_child, int jobs) : run_in_child_(std::move(run_in_child)), jobs_(jobs) {
  if (!run_in_child_) throw std::invalid_argument("sweep: no run function");
  if (jobs_ < 1) throw std::invalid_argument("sweep: jobs must be >= 1");
}

bool LocalPool::execute(const SweepPlan& plan, const std::vector<std::size_t>& todo, const std::function<void(const RunOutcome&)>& on_end,
                        const std::atomic<bool>* stop) {
  const auto stopped = [&] { return stop && stop->load(); };
  // SIGCHLD is blocked and waited for with a timeout: a run's end is seen at once (a sweep of
  // short runs does not idle), a stop request within 50 ms even when no run ends.
  sigset_t chld, old;
  sigemptyset(&chld);
  sigaddset(&chld, SIGCHLD);
  ::sigprocmask(SIG_BLOCK, &chld, &old);
  struct Restore {
    sigset_t mask;
    ~Restore() { ::sigprocmask(SIG_SETMASK, &mask, nullptr); }
  } restore{old};
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  bool told = false;  // the running children were sent SIGINT
  while (true) {
    while (!stopped() && next < todo.size() && static_cast<int>(running.size()) < jobs_) {
      running[start(program_, run_in_child_, plan.runs.at(todo[next]))] = todo[next];
      ++next;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid == 0) {
      if (stopped() && !told)
        for (const auto& [child, k] : running) ::kill(child, SIGINT);
      told |= stopped();
      const timespec timeout{0, 50'000'000};
      ::sigtimedwait(&chld, nullptr, &timeout);  // a child ended, the timeout, or another signal
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    const auto& r = plan.runs[i];
    RunOutcome o;
    o.index = i;
    o.finished = WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(fs::path(r.out_dir) / "summary.json");
    o.log = r.out_dir + ".log";
    if (!o.finished) {
      if (WIFSIGNALED(status))
        o.state = "killed by signal " + std::to_string(WTERMSIG(status));
      else if (WIFEXITED(status))
        o.state = "exit status " + std::to_string(WEXITSTATUS(status));
      else
        o.state = "ended";
      if (const std::string why = last_error(o.log); !why.empty()) o.state += ": " + why;
    }
    on_end(o);
  }
  return !stopped();
}

}  // namespace alm::experiment
