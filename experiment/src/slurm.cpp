// SlurmArray: a sweep as Slurm array jobs, one task per run, driven through Slurm's client
// commands (sbatch, squeue, sacct, scontrol, sinfo) as child processes.
#include "alm/experiment/executor.hpp"

#include "alm/experiment/run.hpp"
#include "process.hpp"

#include <alm/io/atomic_file.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace alm::experiment {

namespace fs = std::filesystem;

namespace {

// `scontrol show config`'s value of a key ("" if it does not say).
std::string slurm_config(const std::string& key) {
  const Output o = capture({"scontrol", "show", "config"});
  if (o.code != 0) return "";
  std::istringstream in(o.out);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    if (trim(line.substr(0, eq)) == key) return trim(line.substr(eq + 1));
  }
  return "";
}

// A string in single quotes for bash.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Array indices as sbatch wants them: "0-9,12,15-20".
std::string ranges(const std::vector<std::size_t>& ids) {
  std::string s;
  for (std::size_t k = 0; k < ids.size();) {
    std::size_t e = k;
    while (e + 1 < ids.size() && ids[e + 1] == ids[e] + 1) ++e;
    if (!s.empty()) s += ',';
    s += std::to_string(ids[k]);
    if (e > k) s += "-" + std::to_string(ids[e]);
    k = e + 1;
  }
  return s;
}

constexpr const char* kTaskScript = R"SH(#!/bin/bash
# Written by `alm sweep --slurm`. Array task T of an array submitted with the argument K is run
# K + T of the sweep: tasks/<run> holds its log's path and its command line (NUL-separated);
# the command's exit status goes into exit/<run>. (K is an argument, not an --export variable:
# sbatch --export=ALL,VAR=... makes slurmd build a login environment, ~1-2 s a task.)
set -u
dir=@DIR@
export ALM_SWEEP_OFFSET=${1:-0}
i=$(( ALM_SWEEP_OFFSET + SLURM_ARRAY_TASK_ID ))
mapfile -d '' -t cmd < "$dir/tasks/$i" || { echo "error: $dir/tasks/$i: cannot be read" >&2; exit 2; }
log=${cmd[0]}
mkdir -p "$(dirname "$log")" || exit 2
# Slurm stops a task (scancel, a time limit) with SIGTERM to all its processes: the run marks
# itself INCOMPLETE and this script still records how it ended.
trap 'echo "task: SIGTERM" >&2' TERM
"${cmd[@]:1}" > "$log" 2>&1 &
child=$!
while true; do
  wait "$child"
  code=$?
  kill -0 "$child" 2>/dev/null || break
done
echo "$code" > "$dir/exit/$i.tmp" && mv -f "$dir/exit/$i.tmp" "$dir/exit/$i"
exit "$code"
)SH";

}  // namespace

nlohmann::json slurm_placement_from_environment() {
  const char* job = std::getenv("SLURM_JOB_ID");
  if (!job || !*job) return nullptr;
  nlohmann::json j;
  auto put = [&](const char* key, const char* var, bool integer) {
    const char* v = std::getenv(var);
    if (!v || !*v) return;
    char* end = nullptr;
    const long long n = std::strtoll(v, &end, 10);
    if (integer && end && *end == '\0')
      j[key] = n;
    else
      j[key] = v;
  };
  put("job_id", "SLURM_JOB_ID", true);
  put("array_job_id", "SLURM_ARRAY_JOB_ID", true);
  put("array_task_id", "SLURM_ARRAY_TASK_ID", true);
  put("sweep_offset", "ALM_SWEEP_OFFSET", true);
  put("cluster", "SLURM_CLUSTER_NAME", false);
  put("partition", "SLURM_JOB_PARTITION", false);
  put("node", "SLURMD_NODENAME", false);
  return j;
}

SlurmArray::SlurmArray(std::string program, std::string sweep_dir, SlurmOptions options, std::function<void(const std::string&)> progress)
    : program_(std::move(program)), dir_(std::move(sweep_dir)), opt_(std::move(options)), progress_(std::move(progress)) {
  if (opt_.max_parallel < 0) throw SlurmError("sweep: --slurm-max-parallel must be >= 0");
  if (!(opt_.poll_seconds > 0)) throw SlurmError("sweep: the Slurm poll interval must be positive");
}

void SlurmArray::check_reachable() const {
  for (const char* tool : {"sbatch", "squeue", "sinfo"}) {
    if (!on_path(tool)) {
      throw SlurmError(std::string("sweep --slurm: ") + tool +
                       " not found on PATH: Slurm's client commands are needed (for a cluster on this machine: scripts/slurm-local start)");
    }
  }
  const Output o = capture({"sinfo", "-h", "-o", "%R"});
  if (o.code != 0) {
    const std::string why = first_line(o.err.empty() ? o.out : o.err);
    throw SlurmError("sweep --slurm: the Slurm controller does not answer (sinfo: " + (why.empty() ? "exit " + std::to_string(o.code) : why) +
                     "); nothing was submitted");
  }
  if (!opt_.partition.empty()) {
    std::set<std::string> names;
    std::istringstream in(o.out);
    for (std::string line; std::getline(in, line);)
      if (!trim(line).empty()) names.insert(trim(line));
    if (!names.count(opt_.partition)) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw SlurmError("sweep --slurm: unknown partition '" + opt_.partition + "' (the cluster has: " + (list.empty() ? "none" : list) +
                       "); nothing was submitted");
    }
  }
}

std::vector<std::string> SlurmArray::submit(const SweepPlan& plan, const std::vector<std::size_t>& todo) {
  if (todo.empty()) return {};
  const fs::path base = fs::absolute(fs::path(dir_) / "slurm");
  for (const char* sub : {"tasks", "exit", "logs"}) fs::create_directories(base / sub);
  std::string script = kTaskScript;
  script.replace(script.find("@DIR@"), 5, quoted(base.string()));
  const std::string script_path = (base / "run-task.sh").string();
  io::write_atomically(script_path, script);
  fs::permissions(script_path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  for (std::size_t i : todo) {
    const SweepRun& r = plan.runs.at(i);
    const std::string out = fs::absolute(r.out_dir).lexically_normal().string();
    std::vector<std::string> args = {out + ".log", program_, "run", fs::absolute(r.config).lexically_normal().string(), "--out", out};
    for (const auto& s : r.sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    std::string text;
    for (const auto& a : args) {
      text += a;
      text.push_back('\0');
    }
    io::write_atomically((base / "tasks" / std::to_string(i)).string(), text);
    fs::remove(base / "exit" / std::to_string(i));
  }

  // Task ids stay below the cluster's MaxArraySize: run i goes to the array of offset
  // (i / size) * size as task i % size.
  std::size_t max_array = 1001;
  if (const std::string v = slurm_config("MaxArraySize"); !v.empty()) {
    try {
      max_array = std::max<std::size_t>(1, std::stoul(v));
    } catch (...) {
    }
  }
  std::map<std::size_t, std::vector<std::size_t>> chunks;  // offset -> task ids
  for (std::size_t i : todo) chunks[i / max_array * max_array].push_back(i % max_array);

  std::vector<std::string> jobs;
  const std::string name = "alm-" + fs::path(dir_).filename().string();
  for (auto& [offset, ids] : chunks) {
    std::sort(ids.begin(), ids.end());
    std::string array = ranges(ids);
    if (opt_.max_parallel > 0) array += "%" + std::to_string(opt_.max_parallel);
    std::vector<std::string> args = {"sbatch",
                                     "--parsable",
                                     "--job-name=" + name,
                                     "--array=" + array,
                                     "--output=" + (base / "logs" / "%A_%a.out").string(),
                                     "--chdir=" + fs::current_path().string()};
    if (!opt_.partition.empty()) args.push_back("--partition=" + opt_.partition);
    if (!opt_.time.empty()) args.push_back("--time=" + opt_.time);
    if (!opt_.mem.empty()) args.push_back("--mem=" + opt_.mem);
    // With a limit on parallel runs, each array waits for the one before it: the limit holds
    // for the whole sweep, not per array.
    if (opt_.max_parallel > 0 && !jobs.empty()) args.push_back("--dependency=afterany:" + jobs.back());
    args.insert(args.end(), opt_.extra.begin(), opt_.extra.end());
    args.push_back(script_path);
    args.push_back(std::to_string(offset));
    const Output o = capture(args);
    const std::string id = trim(o.out.substr(0, o.out.find(';')));
    if (o.code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
      const std::string why = first_line(o.err.empty() ? o.out : o.err);
      std::string msg = "sweep --slurm: sbatch refused the sweep (" + (why.empty() ? "exit " + std::to_string(o.code) : why) + ")";
      if (!jobs.empty()) {
        msg += "; arrays already submitted:";
        for (const auto& j : jobs) msg += " " + j;
      }
      throw SlurmError(msg);
    }
    jobs.push_back(id);
    for (std::size_t t : ids) task_of_[offset + t] = {id, t};
    std::string line = id + " offset=" + std::to_string(offset) + " array=" + array + "\n";
    std::string old;
    if (fs::exists(base / "jobs.txt")) old = io::read_file((base / "jobs.txt").string());
    io::write_atomically((base / "jobs.txt").string(), old + line);
  }
  return jobs;
}

std::string SlurmArray::end_state(std::size_t index) const {
  std::string state;
  const fs::path exit_file = fs::path(dir_) / "slurm" / "exit" / std::to_string(index);
  if (fs::exists(exit_file)) {
    const std::string v = trim(io::read_file(exit_file.string()));
    int code = -1;
    try {
      code = std::stoi(v);
    } catch (...) {
    }
    // bash reports a command killed by signal S as 128 + S, and alm itself exits 130 when
    // interrupted: both readings are given.
    state = "exit status " + v + (code > 128 ? " (128 + signal " + std::to_string(code - 128) + ")" : "");
  }
  const auto it = task_of_.find(index);
  if (it != task_of_.end()) {
    const std::string& job = it->second.first;
    const std::string task = std::to_string(it->second.second);
    std::string slurm;
    const Output a = on_path("sacct") ? capture({"sacct", "-n", "-P", "-X", "-j", job + "_" + task, "-o", "State,ExitCode"}) : Output{};
    if (a.code == 0 && !trim(a.out).empty()) {
      const std::string l = first_line(trim(a.out));
      const auto bar = l.find('|');
      slurm = "Slurm: " + l.substr(0, bar) + (bar != std::string::npos ? ", exit code " + l.substr(bar + 1) : "");
    } else if (slurm_config("JobCompType") == "jobcomp/filetxt") {
      const std::string loc = slurm_config("JobCompLoc");
      std::error_code ec;
      if (!loc.empty() && fs::exists(loc, ec)) {
        std::istringstream in(io::read_file(loc));
        const std::string a_job = " ArrayJobId=" + job + " ", a_task = " ArrayTaskId=" + task + " ";
        for (std::string line; std::getline(in, line);) {
          line += ' ';
          if (line.find(a_job) == std::string::npos || line.find(a_task) == std::string::npos) continue;
          auto field = [&](const std::string& key) {
            const auto p = line.find(" " + key + "=");
            if (p == std::string::npos) return std::string();
            const auto v = p + key.size() + 2;
            return line.substr(v, line.find(' ', v) - v);
          };
          slurm = "Slurm: " + field("JobState") + ", exit code " + field("ExitCode");
        }
      }
    }
    if (!slurm.empty()) state += (state.empty() ? "" : "; ") + slurm;
    state += (state.empty() ? "" : "; ") + std::string("job ") + job + "_" + task;
  }
  return state.empty() ? "ended without a summary.json" : state;
}

void SlurmArray::recall() {
  const fs::path jobs = fs::path(dir_) / "slurm" / "jobs.txt";
  if (!fs::exists(jobs)) return;
  std::istringstream in(io::read_file(jobs.string()));
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string id, offset, array;
    if (!(words >> id >> offset >> array) || offset.rfind("offset=", 0) != 0 || array.rfind("array=", 0) != 0) continue;
    std::size_t off = 0;
    try {
      off = std::stoul(offset.substr(7));
    } catch (...) {
      continue;
    }
    std::string spec = array.substr(6);
    spec = spec.substr(0, spec.find('%'));
    std::istringstream parts(spec);
    for (std::string part; std::getline(parts, part, ',');) {
      try {
        const auto dash = part.find('-');
        const std::size_t a = std::stoul(part.substr(0, dash)), b = dash == std::string::npos ? a : std::stoul(part.substr(dash + 1));
        for (std::size_t t = a; t <= b && t - a < 1000000; ++t) task_of_[off + t] = {id, t};
      } catch (...) {
      }
    }
  }
}

std::optional<std::map<std::size_t, std::string>> SlurmArray::queue(std::string* error) const {
  std::set<std::string> jobs;
  for (const auto& [i, jt] : task_of_) jobs.insert(jt.first);
  std::map<std::size_t, std::string> queued;
  if (jobs.empty()) return queued;
  std::string list;
  for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
  const Output q = capture({"squeue", "-h", "-r", "-j", list, "-o", "%F|%K|%t"});
  if (q.code != 0 && q.err.find("Invalid job id") == std::string::npos) {  // squeue says so of jobs that have left
    if (error) *error = first_line(q.err.empty() ? "exit " + std::to_string(q.code) : q.err);
    return std::nullopt;
  }
  std::map<std::pair<std::string, std::size_t>, std::size_t> index;
  for (const auto& [i, jt] : task_of_) index[jt] = i;
  std::istringstream in(q.code == 0 ? q.out : "");
  for (std::string line; std::getline(in, line);) {
    const auto a = line.find('|'), b = line.rfind('|');
    if (a == std::string::npos || a == b) continue;
    std::size_t task = 0;
    try {
      task = std::stoul(line.substr(a + 1, b - a - 1));
    } catch (...) {
      continue;
    }
    const auto it = index.find({line.substr(0, a), task});
    if (it != index.end()) queued[it->second] = trim(line.substr(b + 1));
  }
  return queued;
}

bool SlurmArray::wait(const SweepPlan& plan, const std::vector<std::string>& jobs, const std::vector<std::size_t>& todo,
                      const std::function<void(const RunOutcome&)>& on_end, const std::atomic<bool>* stop) {
  std::set<std::size_t> outstanding(todo.begin(), todo.end());
  std::string job_list;
  for (const auto& j : jobs) job_list += (job_list.empty() ? "" : ",") + j;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t finished = 0, failed = 0;
  std::string last;
  int failures = 0;
  const fs::path base = fs::path(dir_) / "slurm";
  while (!outstanding.empty()) {
    if (stop && stop->load()) return false;
    std::string err;
    const auto states = queue(&err);
    if (!states) {
      // The controller did not answer: the jobs are not lost, ask again; give up after a while.
      if (++failures == 1 && progress_) progress_("slurm: squeue fails (" + err + "); asking again");
      if (failures * opt_.poll_seconds > 120) {
        throw SlurmError("sweep --slurm: lost contact with the Slurm controller for 2 minutes (" + err + "); jobs " + job_list +
                         " may go on: `alm sweep SWEEP --out " + dir_ + " --tabulate` once they end");
      }
    } else {
      failures = 0;
      const auto& queued = *states;
      // Whatever left the queue has ended.
      for (auto it = outstanding.begin(); it != outstanding.end();) {
        if (queued.count(*it)) {
          ++it;
          continue;
        }
        const std::size_t i = *it;
        const SweepRun& r = plan.runs[i];
        RunOutcome o;
        o.index = i;
        o.log = r.out_dir + ".log";
        const fs::path exit_file = base / "exit" / std::to_string(i);
        const bool exit_ok = !fs::exists(exit_file) || trim(io::read_file(exit_file.string())) == "0";
        o.finished = exit_ok && fs::exists(fs::path(r.out_dir) / "summary.json") && !fs::exists(fs::path(r.out_dir) / "INCOMPLETE");
        if (!o.finished) {
          o.state = end_state(i);
          const auto jt = task_of_.find(i);
          if (jt != task_of_.end()) o.log += " and " + (base / "logs" / (jt->second.first + "_" + std::to_string(jt->second.second) + ".out")).string();
        }
        (o.finished ? finished : failed) += 1;
        on_end(o);
        it = outstanding.erase(it);
      }
      std::size_t running = 0, pending = 0;
      for (const auto& [i, st] : queued) (st == "R" || st == "CG" ? running : pending) += 1;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::string line = "slurm: job " + job_list + ": " + std::to_string(finished) + " finished, " + std::to_string(running) + " running, " +
                         std::to_string(pending) + " pending, " + std::to_string(failed) + " failed";
      if (line != last && progress_) {
        char t[32];
        std::snprintf(t, sizeof t, " (%.1f s)", s);
        progress_(line + t);
      }
      last = line;
      if (outstanding.empty()) break;
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt_.poll_seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (stop && stop->load()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  return true;
}

bool SlurmArray::execute(const SweepPlan& plan, const std::vector<std::size_t>& todo, const std::function<void(const RunOutcome&)>& on_end,
                         const std::atomic<bool>* stop) {
  check_reachable();
  const auto jobs = submit(plan, todo);
  if (progress_ && !jobs.empty()) {
    std::string list;
    for (const auto& j : jobs) list += (list.empty() ? "" : ", ") + j;
    progress_("slurm: submitted " + std::to_string(todo.size()) + " runs as array job " + list);
  }
  return wait(plan, jobs, todo, on_end, stop);
}

}  // namespace alm::experiment
