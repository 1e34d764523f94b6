// A sweep's scores: the pooled nMSE (every model of a seed on the states all runs of that seed
// visited) and the table of every group's metrics over the seeds.
#include "alm/experiment/sweep.hpp"

#include "alm/experiment/config.hpp"
#include "alm/experiment/run.hpp"

#include <alm/learn/learner.hpp>
#include <alm/learn/nmse.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace alm::experiment {

namespace fs = std::filesystem;

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

namespace {

// The number a summary holds for a metric (NaN if none). Arrays: n_rfs sums, the per-trial
// ones take the last trial; booleans count as 0/1.
double metric_of(const nlohmann::json& s, const std::string& m) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (m == "family_learned") {  // a family run reached its threshold (counted like reached_goal)
    if (!s.contains("nmse_family")) return nan;
    return s.contains("samples_to_family_threshold") && !s["samples_to_family_threshold"].is_null() ? 1.0 : 0.0;
  }
  if (m == "tracking_family_vs_true") {  // the learned model's held-out tracking over the true model's
    const double learned = metric_of(s, "tracking_family"), truth = metric_of(s, "tracking_family_true");
    return learned / truth;
  }
  if (m == "first_trial_success") {
    if (!s.contains("reached_goal") || !s.contains("trials")) return nan;
    return s["reached_goal"].get<bool>() && s["trials"].get<int>() == 1 ? 1.0 : 0.0;
  }
  for (const char* table : {"coverage_trusted", "coverage_family"})
    for (const char* k : {"1sigma", "2sigma", "bounded"}) {
      if (m == std::string(table) + "_" + k) {
        if (!s.contains(table) || !s[table].contains(k) || s[table][k].is_null()) return nan;
        return s[table][k].get<double>();
      }
    }
  if (!s.contains(m) || s[m].is_null()) return nan;
  const auto& v = s[m];
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  if (v.is_array() && !v.empty()) {
    if (m == "n_rfs") {
      double sum = 0;
      for (const auto& x : v) sum += x.get<double>();
      return sum;
    }
    if (m == "peak_torque") {  // the largest over the joints
      double most = 0;
      for (const auto& x : v) most = std::max(most, x.get<double>());
      return most;
    }
    const auto& last = v.back();
    return last.is_number() ? last.get<double>() : nan;
  }
  return nan;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

// A number as a table shows it: whole numbers from 100 on (2224, not 2223.5 or 2.22e+03), three
// significant digits below (0.00571, 0.583, 14.5). table.csv keeps six.
std::string rounded(double v) {
  if (!std::isfinite(v)) return "";
  char buf[48];
  if (std::abs(v) >= 100)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

void add_pooled_nmse(const SweepPlan& plan, std::vector<std::vector<double>>& metrics, const std::function<void(const std::string&)>& progress,
                     int threads) {
  const auto pooled_at = static_cast<std::size_t>(std::find(table_metrics().begin(), table_metrics().end(), "nmse_pooled") - table_metrics().begin());
  std::map<std::int64_t, std::vector<std::size_t>> by_seed;
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    if (i < metrics.size() && !metrics[i].empty()) by_seed[plan.runs[i].seed].push_back(i);
  const std::vector<std::pair<std::int64_t, std::vector<std::size_t>>> seeds(by_seed.begin(), by_seed.end());
  // Seeds are scored in parallel, each by one thread into its own runs' summaries (the same
  // numbers with any number of threads). Plants are made one at a time (MuJoCo's parser is not
  // known to be thread-safe); the models are read and the predictions made at once.
  std::mutex make, say;
  std::atomic<std::size_t> next{0}, started{0};
  std::vector<std::exception_ptr> errors(seeds.size());
  auto score = [&](std::size_t k) {
    const auto& [seed, runs] = seeds[k];
    if (progress) {
      std::lock_guard<std::mutex> lock(say);
      progress("seed " + std::to_string(seed) + " (" + std::to_string(++started) + " of " + std::to_string(seeds.size()) + ")");
    }
    std::vector<Eigen::VectorXd> pool;
    for (std::size_t i : runs) {
      auto states = visited_states(plan.runs[i].out_dir);
      pool.insert(pool.end(), std::make_move_iterator(states.begin()), std::make_move_iterator(states.end()));
    }
    if (pool.empty()) return;
    const Eigen::Index n3 = pool.front().size();
    if (std::any_of(pool.begin(), pool.end(), [&](const Eigen::VectorXd& x) { return x.size() != n3; })) return;  // plants differ
    const Eigen::Index n = n3 / 3;
    for (std::size_t i : runs) {
      const auto& r = plan.runs[i];
      std::unique_ptr<sim::Plant> plant;
      std::unique_ptr<learn::Learner> model;
      {
        std::lock_guard<std::mutex> lock(make);
        plant = make_plant(Config::load(r.config, r.sets));
      }
      if (const std::string f = model_file(r.out_dir); !f.empty()) model = learn::load(f);
      if (!model || plant->dof() != n) continue;
      learn::Nmse e;
      for (const auto& x : pool) e.add(plant->inverse_dynamics(x.head(n), x.segment(n, n), x.tail(n)), model->predict(x).y);
      const double v = e.value();
      metrics[i][pooled_at] = std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN();
    }
  };
  auto work = [&] {
    for (std::size_t k; (k = next++) < seeds.size();) {
      try {
        score(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool_threads;
  for (int t = 1; t < std::min<int>(std::max(threads, 1), static_cast<int>(seeds.size())); ++t) pool_threads.emplace_back(work);
  work();
  for (auto& t : pool_threads) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);  // the first seed's error, whatever the threads' order
}

const std::vector<std::string>& table_metrics() {
  static const std::vector<std::string> metrics = {"reached_goal",
               "first_trial_success",
               "trials",
               "samples_total",
               "samples_exploration",
               "samples_high_gain",
               "setpoints",
               "n_rfs",
               "nmse_all",
               "nmse_controlled",
               "nmse_pooled",
               "exploration_in_x_-1_3",
               "samples_to_threshold",
               "tracking_rmse",
               "nmse_task",
               "nmse_heldout",
               "family_learned",
               "samples_to_family_threshold",
               "nmse_family",
               "nmse_family_worst",
               "tracking_family",
               "tracking_family_true",
               "tracking_family_pid",
               "tracking_family_vs_true",
               "peak_torque",
               "coverage_trusted_1sigma",
               "coverage_trusted_2sigma",
               "coverage_family_1sigma",
               "coverage_family_2sigma",
               "false_trust",
               "rejected_updates",
               "wall_seconds",
               "x_realtime"};
  return metrics;
}

std::vector<double> run_metrics(const nlohmann::json& summary) {
  std::vector<double> v;
  for (const auto& m : table_metrics()) v.push_back(metric_of(summary, m));
  return v;
}

SweepTable tabulate(const SweepPlan& plan, const std::vector<nlohmann::json>& summaries) {
  std::vector<std::vector<double>> metrics(summaries.size());
  for (std::size_t i = 0; i < summaries.size(); ++i)
    if (!summaries[i].is_null()) metrics[i] = run_metrics(summaries[i]);
  return tabulate(plan, metrics);
}

SweepTable tabulate(const SweepPlan& plan, const std::vector<std::vector<double>>& metrics) {
  SweepTable t;
  t.metrics = table_metrics();
  for (const auto& g : plan.groups) {
    SweepTable::Row row;
    row.group = g;
    std::vector<std::vector<double>> values(t.metrics.size());
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      if (plan.runs[i].group != g) continue;
      ++row.runs;
      if (i >= metrics.size() || metrics[i].empty()) continue;
      ++row.complete;
      for (std::size_t m = 0; m < t.metrics.size(); ++m) values[m].push_back(metrics[i][m]);
    }
    for (const auto& v : values) {
      row.median.push_back(quantile(v, 0.5));
      row.q25.push_back(quantile(v, 0.25));
      row.q75.push_back(quantile(v, 0.75));
      row.n.push_back(static_cast<int>(std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); })));
      double sum = 0;
      for (double x : v)
        if (std::isfinite(x)) sum += x;
      row.mean.push_back(row.n.back() ? sum / row.n.back() : std::numeric_limits<double>::quiet_NaN());
    }
    t.rows.push_back(row);
  }
  return t;
}

std::string SweepTable::csv() const {
  std::string out = "group,runs,complete,metric,n,median,q25,q75,mean\n";
  for (const auto& r : rows)
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      if (r.n[m] == 0) continue;
      out += r.group + "," + std::to_string(r.runs) + "," + std::to_string(r.complete) + "," + metrics[m] + "," + std::to_string(r.n[m]) + "," +
             fmt(r.median[m]) + "," + fmt(r.q25[m]) + "," + fmt(r.q75[m]) + "," + fmt(r.mean[m]) + "\n";
    }
  return out;
}

std::string SweepTable::markdown() const {
  std::string out;
  if (!missing.empty()) {
    int runs = 0;
    for (const auto& r : rows) runs += r.runs;
    out += "**Incomplete sweep: " + std::to_string(missing.size()) + " of " + std::to_string(runs) +
           " runs have no result**; the columns are over the runs that finished:\n\n";
    for (const auto& m : missing) out += "- " + m + "\n";
    out += "\n";
  }
  // one column per group, one row per metric: median [q25, q75]
  out += "| metric |";
  for (const auto& r : rows) {
    out += ' ';
    out += r.group;
    out += " (" + std::to_string(r.complete) + "/" + std::to_string(r.runs) + " runs) |";
  }
  out += "\n|---|";
  for (std::size_t i = 0; i < rows.size(); ++i) out += "---|";
  out += "\n";
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    bool any = false;
    for (const auto& r : rows) any |= r.n[m] > 0;
    if (!any) continue;
    out.append("| ").append(metrics[m]).append(" |");
    for (const auto& r : rows) {
      const bool fraction = metrics[m] == "reached_goal" || metrics[m] == "first_trial_success" || metrics[m] == "family_learned";
      std::string cell;
      if (fraction && r.n[m] > 0) {
        cell = std::to_string(static_cast<int>(std::lround(r.mean[m] * r.n[m]))) + "/" + std::to_string(r.n[m]);
      } else if (r.n[m] > 0) {
        cell = rounded(r.median[m]) + " [" + rounded(r.q25[m]) + ", " + rounded(r.q75[m]) + "]";
      }
      out.append(" ").append(cell).append(" |");
    }
    out += "\n";
  }
  out +=
      "\nmedian [interquartile range] over the runs of each group, rounded (table.csv has six digits); reached_goal, first_trial_success and "
      "family_learned count the runs.\n";
  return out;
}

}  // namespace alm::experiment
