// What a sweep keeps of a finished run (compact_run) and the states nmse_pooled scores a run's model
// on (visited_states): a run's steps.csv, or, once a sweep has compacted the run, the digests
// that replace it (visited.csv.gz, trusted.csv.gz, learning.csv.gz).
#include "alm/experiment/sweep.hpp"

#include "alm/experiment/manifest.hpp"
#include "alm/experiment/steps_csv.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/gzip.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace alm::experiment {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kPerRun = 2000;  // the states nmse_pooled reads of each run

// (q, qd, observed qdd) of at most `most` rows of a run's steps.csv, evenly spaced: two passes,
// so that a long run's file is never held in memory (count the rows, then take every stride-th);
// whether any step was trusted into `trusted`.
std::vector<Eigen::VectorXd> steps_states(const std::string& steps, std::size_t most, bool* trusted = nullptr) {
  StepRecord r;
  std::size_t rows = 0;
  bool any = false;
  for (StepsReader in(steps); in.next(r);) ++rows, any = any || r.trusted;
  if (trusted) *trusted = any;
  const std::size_t stride = std::max<std::size_t>(1, (rows + most - 1) / most);
  std::vector<Eigen::VectorXd> out;
  StepsReader in(steps);
  const Eigen::Index n = in.dof();
  for (std::size_t row = 0; in.next(r); ++row) {
    if (row % stride != 0) continue;
    Eigen::VectorXd x(3 * n);
    x << r.q, r.qd, r.qdd_observed;
    if (x.allFinite()) out.push_back(std::move(x));
  }
  return out;
}

// visited.csv (stored as visited.csv.gz): a header of the columns (q0.., qd0.., qdd_observed0..), then one state a row,
// each number with 17 significant digits (read back to the same double).
std::string visited_csv(const std::vector<Eigen::VectorXd>& states, Eigen::Index n) {
  std::string out;
  for (const char* c : {"q", "qd", "qdd_observed"})
    for (Eigen::Index i = 0; i < n; ++i) out += (out.empty() ? "" : ",") + std::string(c) + std::to_string(i);
  out += "\n";
  char b[32];
  for (const auto& x : states) {
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      std::snprintf(b, sizeof b, "%.17g", x[i]);
      out += (i ? "," : "") + std::string(b);
    }
    out += "\n";
  }
  return out;
}

// What the sweep's figures read of a run whose steps go (compact_run), each number with 17
// significant digits (read back to the same double), gzip-compressed: trusted.csv.gz, the trusted steps' true
// torque, prediction and bound (the calibration figures and tables), where the strategy consults
// the bound; learning.csv.gz, every step's prediction before learning it and its torque (the
// particle's learning curves).
void write_digests(const std::string& steps, const std::string& dir, bool trusted_steps, bool learning) {
  StepsReader in(steps);
  const Eigen::Index n = in.dof();
  auto header = [n](std::initializer_list<const char*> groups) {
    std::string h;
    for (const char* c : groups)
      for (Eigen::Index i = 0; i < n; ++i) h += (h.empty() ? "" : ",") + std::string(c) + std::to_string(i);
    return h + "\n";
  };
  std::string trusted = header({"tau_true", "tau_predicted", "conf"}), curve = header({"tau_before", "tau"});
  char b[32];
  auto put = [&b](std::string& out, std::initializer_list<const Eigen::VectorXd*> vs) {
    bool first = true;
    for (const auto* v : vs)
      for (Eigen::Index i = 0; i < v->size(); ++i) {
        std::snprintf(b, sizeof b, "%.17g", (*v)[i]);
        out += (first ? "" : ",") + std::string(b);
        first = false;
      }
    out += "\n";
  };
  for (StepRecord r; in.next(r);) {
    if (trusted_steps && r.trusted) put(trusted, {&r.tau_true, &r.tau_predicted, &r.conf});
    if (learning) put(curve, {&r.tau_before, &r.tau});
  }
  if (trusted_steps) io::write_atomically((fs::path(dir) / "trusted.csv.gz").string(), io::gzip(trusted));
  if (learning) io::write_atomically((fs::path(dir) / "learning.csv.gz").string(), io::gzip(curve));
}

std::vector<Eigen::VectorXd> read_visited(const std::string& path) {
  std::istringstream in(io::read_text(path));  // visited.csv.gz inflated
  std::string line;
  if (!std::getline(in, line) || line.rfind("q0", 0) != 0) throw std::runtime_error(path + ":1: not a visited.csv (no header q0,...)");
  const auto cols = static_cast<Eigen::Index>(std::count(line.begin(), line.end(), ',') + 1);
  if (cols % 3 != 0) throw std::runtime_error(path + ":1: " + std::to_string(cols) + " columns, not three per joint");
  std::vector<Eigen::VectorXd> out;
  for (long at = 2; std::getline(in, line); ++at) {
    Eigen::VectorXd x(cols);
    const char* p = line.c_str();
    for (Eigen::Index i = 0; i < cols; ++i) {
      char* end = nullptr;
      x[i] = std::strtod(p, &end);
      if (end == p || (i + 1 < cols ? *end != ',' : *end != '\0') || !std::isfinite(x[i]))
        throw std::runtime_error(path + ":" + std::to_string(at) + ": column " + std::to_string(i + 1) + " is not a finite number");
      p = end + 1;
    }
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace

std::vector<Eigen::VectorXd> visited_states(const std::string& run_dir) {
  const fs::path steps = fs::path(run_dir) / "steps.csv";
  if (fs::exists(steps)) return steps_states(steps.string(), kPerRun);
  for (const char* name : {"visited.csv.gz", "visited.csv"})  // a sweep's compaction writes the first (the second: before ALM compressed it)
    if (const fs::path v = fs::path(run_dir) / name; fs::exists(v)) return read_visited(v.string());
  return steps_states(steps.string(), kPerRun);  // says it is missing
}

bool compact_run(const SweepPlan& plan, std::size_t index, const nlohmann::json& summary) {
  if (plan.keep_steps == "all") return false;
  const SweepRun& r = plan.runs[index];
  const bool first_seed = std::none_of(plan.runs.begin(), plan.runs.end(), [&](const SweepRun& o) { return o.group == r.group && o.seed < r.seed; });
  if (first_seed) return false;  // alm plot draws a group's first run
  const fs::path steps = fs::path(r.out_dir) / "steps.csv";
  if (!fs::exists(steps)) return false;
  // The new manifest hashes the files as they are: a run damaged since its own manifest (a file
  // edited, cut short) would be taken in as whole. Such a run stays as it is, for the next check
  // to name its damage.
  if (check_run(r.out_dir).state != RunCheck::verified) return false;
  bool trusted = false;
  const auto states = steps_states(steps.string(), kPerRun, &trusted);
  if (states.empty()) return false;
  // what the figures read of it instead: the calibration its trusted steps (where it consults
  // the bound), the particle's learning curves every step's prediction
  write_digests(steps.string(), r.out_dir, trusted && summary.value("strategy", std::string()) != "random",
                summary.value("task", std::string()) != "arm");
  const Eigen::Index n = states.empty() ? 0 : states.front().size() / 3;
  io::write_atomically((fs::path(r.out_dir) / "visited.csv.gz").string(), io::gzip(visited_csv(states, n)));
  write_manifest(r.out_dir, {"steps.csv"});  // before the steps go: a run is never without a manifest that matches it
  fs::remove(steps);
  return true;
}

}  // namespace alm::experiment
