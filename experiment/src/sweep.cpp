// A sweep: its plan (the grid of groups and seeds read from its file) and what is left to run
// when it resumes. Scoring and tables: sweep_scores.cpp.
#include "alm/experiment/sweep.hpp"

#include "alm/experiment/resolve.hpp"

#include "alm/experiment/config.hpp"
#include "alm/experiment/manifest.hpp"
#include "alm/experiment/run.hpp"

#include <alm/io/atomic_file.hpp>
#include "toml_text.hpp"


#include <algorithm>
#include <atomic>
#include <thread>
#include <exception>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

namespace alm::experiment {

namespace fs = std::filesystem;

namespace {

std::string at(const toml::node& n, const std::string& path) { return path + ":" + std::to_string(n.source().begin.line); }

std::string toml_text(const toml::node& n) {
  std::ostringstream o;
  if (auto v = n.value_exact<std::string>()) return *v;
  if (auto v = n.value_exact<bool>()) return *v ? "true" : "false";
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  if (auto v = n.value_exact<double>()) {
    o.precision(17);
    o << *v;
    return o.str();
  }
  if (const auto* a = n.as_array()) {
    o << "[";
    for (std::size_t i = 0; i < a->size(); ++i) o << (i ? "," : "") << toml_text((*a)[i]);
    o << "]";
    return o.str();
  }
  return "?";
}

// A safe directory name for a grid value.
std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
  return out;
}

}  // namespace

SweepPlan plan_sweep(const std::string& path, const std::string& out_dir, const std::vector<std::string>& extra) {
  const toml::table root = parse_toml_file(path);
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (key != "seeds" && key != "group" && key != "grid" && key != "keep_steps") {
      throw ConfigError(at(v, path) + ": unknown key '" + key + "' (a sweep has seeds, keep_steps, [[group]] and [grid])");
    }
  }
  std::string keep_steps = "needed";
  if (const auto* k = root.get("keep_steps")) {
    const auto s = k->value<std::string>();
    if (!s || (*s != "needed" && *s != "all")) throw ConfigError(at(*k, path) + ": key 'keep_steps' is \"needed\" or \"all\"");
    keep_steps = *s;
  }
  std::vector<std::int64_t> seeds;
  if (const auto* s = root.get("seeds")) {
    if (auto count = s->value_exact<std::int64_t>()) {
      if (*count < 1) throw ConfigError(at(*s, path) + ": key 'seeds' must be >= 1");
      for (std::int64_t i = 1; i <= *count; ++i) seeds.push_back(i);
    } else if (const auto* a = s->as_array()) {
      for (const auto& e : *a) {
        auto v = e.value_exact<std::int64_t>();
        if (!v || *v < 0) throw ConfigError(at(e, path) + ": key 'seeds' holds non-negative integers");
        seeds.push_back(*v);
      }
    } else {
      throw ConfigError(at(*s, path) + ": key 'seeds' is a count or an array of integers");
    }
  } else {
    seeds = {1};
  }
  if (seeds.empty()) throw ConfigError(path + ": key 'seeds' is empty");

  // grid: the cartesian product of every key's values
  std::vector<std::vector<std::string>> points = {{}};
  if (const auto* g = root.get("grid")) {
    const auto* t = g->as_table();
    if (!t) throw ConfigError(at(*g, path) + ": [grid] must be a table of key = [values]");
    for (const auto& [k, v] : *t) {
      const auto* values = v.as_array();
      if (!values || values->empty()) throw ConfigError(at(v, path) + ": grid key '" + std::string(k.str()) + "' needs an array of values");
      std::vector<std::vector<std::string>> next;
      for (const auto& p : points)
        for (const auto& value : *values) {
          auto q = p;
          q.push_back(std::string(k.str()) + "=" + toml_text(value));
          next.push_back(q);
        }
      points = next;
    }
  }

  const auto* groups = root.get("group") ? root.get("group")->as_array() : nullptr;
  if (!groups || groups->empty()) throw ConfigError(path + ": a sweep needs at least one [[group]]");
  SweepPlan plan;
  const fs::path base = fs::path(path).parent_path();
  for (const auto& gnode : *groups) {
    const auto* g = gnode.as_table();
    if (!g) throw ConfigError(at(gnode, path) + ": [[group]] must be a table");
    std::string name, config;
    std::vector<std::string> sets;
    for (const auto& [k, v] : *g) {
      const std::string key(k.str());
      if (key == "name")
        name = v.value_or<std::string>("");
      else if (key == "config")
        config = v.value_or<std::string>("");
      else if (key == "set") {
        const auto* a = v.as_array();
        if (!a) throw ConfigError(at(v, path) + ": group key 'set' is an array of \"key=value\" strings");
        for (const auto& e : *a) {
          auto s = e.value_exact<std::string>();
          if (!s) throw ConfigError(at(e, path) + ": group key 'set' is an array of \"key=value\" strings");
          sets.push_back(*s);
        }
      } else {
        throw ConfigError(at(v, path) + ": unknown group key '" + key + "' (name, config, set)");
      }
    }
    if (name.empty()) throw ConfigError(at(gnode, path) + ": every [[group]] needs a name");
    if (config.empty()) throw ConfigError(at(gnode, path) + ": group '" + name + "' needs a config");
    if (std::find(plan.groups.begin(), plan.groups.end(), name) != plan.groups.end()) {
      throw ConfigError(at(gnode, path) + ": group name '" + name + "' is used twice");
    }
    const std::string config_path = fs::path(config).is_absolute() ? config : (base / config).lexically_normal().string();
    for (const auto& point : points) {
      std::string label = name;
      for (const auto& a : point) {
        label += '-';
        label += slug(a);
      }
      plan.groups.push_back(label);
      // Check the configuration once per group and point, before anything runs.
      auto all = sets;
      all.insert(all.end(), point.begin(), point.end());
      all.insert(all.end(), extra.begin(), extra.end());
      for (const auto& w : resolve(Config::load(config_path, all)).warnings)  // what the runs will derive and check, too
        plan.warnings.push_back(label + ": " + w);
      for (std::int64_t seed : seeds) {
        SweepRun r;
        r.group = label;
        r.config = config_path;
        r.sets = all;
        r.sets.push_back("seed=" + std::to_string(seed));
        r.seed = seed;
        r.out_dir = (fs::path(out_dir) / label / ("seed" + std::to_string(seed))).string();
        plan.runs.push_back(r);
      }
    }
  }
  plan.keep_steps = keep_steps;
  return plan;
}

bool run_finished(const SweepRun& r) {
  std::error_code ec;
  return fs::exists(fs::path(r.out_dir) / "summary.json", ec) && !fs::exists(fs::path(r.out_dir) / "INCOMPLETE", ec);
}

std::string run_state(const SweepRun& r) {
  std::error_code ec;
  const fs::path dir(r.out_dir);
  if (!fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) return "not started";
  if (fs::exists(dir / "INCOMPLETE", ec)) {
    std::string why;
    try {
      why = io::read_file((dir / "INCOMPLETE").string());
    } catch (const std::exception&) {
    }
    why = why.substr(0, why.find('\n'));
    return "INCOMPLETE" + (why.empty() ? std::string() : ": " + why);
  }
  return fs::exists(dir / "summary.json", ec) ? "finished" : "no summary.json";
}

std::vector<std::size_t> unfinished_runs(const SweepPlan& plan) {
  std::vector<std::size_t> todo;
  // A finished run's config.toml is its configuration resolved; the seed (the last --set of a
  // run) changes nothing else in it, so each group is resolved once.
  std::map<std::string, Config> resolved;
  auto expected = [&](const SweepRun& r) {
    std::string group = r.config;
    for (std::size_t k = 0; k + 1 < r.sets.size(); ++k) group += '\n' + r.sets[k];
    auto it = resolved.find(group);
    if (it == resolved.end())
      it = resolved.emplace(group, resolve(Config::load(r.config, std::vector<std::string>(r.sets.begin(), r.sets.end() - 1))).config).first;
    Config c = it->second;
    c.set(r.sets.back());
    return c.to_toml();
  };
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const SweepRun& r = plan.runs[i];
    if (!run_finished(r)) {
      todo.push_back(i);
      continue;
    }
    const std::string path = (fs::path(r.out_dir) / "config.toml").string();
    std::string have;
    try {
      have = io::read_file(path);
    } catch (const std::exception&) {
      throw ConfigError(path + ": cannot be read; a finished run is never redone (remove " + r.out_dir + " to run it again)");
    }
    if (have != expected(r)) {
      throw ConfigError(path + ": this finished run was made with another configuration than the sweep now gives it (the sweep file, " + r.config +
                        " or --set changed): nothing was run; resume with the sweep as it was, or use a new --out");
    }
  }
  return todo;
}

Verification verify_runs(const SweepPlan& plan, int threads) {
  // finished: a summary.json, or a manifest (a run that lost its summary is damaged, not
  // unstarted), and no INCOMPLETE
  std::vector<std::size_t> finished;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    std::error_code ec;
    const fs::path dir(plan.runs[i].out_dir);
    if (run_finished(plan.runs[i]) || (fs::exists(dir / kManifest, ec) && !fs::exists(dir / "INCOMPLETE", ec))) finished.push_back(i);
  }
  std::vector<RunCheck> checks(plan.runs.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next++) < finished.size();) {
      const std::size_t i = finished[k];
      const std::string& dir = plan.runs[i].out_dir;
      checks[i] = check_run(dir);
      if (checks[i].state != RunCheck::no_manifest) continue;
      try {  // made before manifests: at least its summary must be readable
        const auto summary = nlohmann::json::parse(io::read_file((fs::path(dir) / "summary.json").string()));
        (void)summary;
      } catch (const std::exception& e) {
        checks[i].state = RunCheck::damaged;
        checks[i].problems.push_back(std::string("summary.json: not readable JSON (") + e.what() + ")");
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  Verification v;
  for (std::size_t i : finished) {
    if (checks[i].state == RunCheck::verified)
      ++v.verified;
    else if (checks[i].state == RunCheck::no_manifest)
      ++v.unverified;
    else
      v.damaged.push_back({i, checks[i].what(plan.runs[i].out_dir)});
  }
  return v;
}

std::string move_damaged_aside(const SweepPlan& plan, std::size_t index, const std::string& out) {
  const SweepRun& r = plan.runs[index];
  const std::string to = move_aside(r.out_dir, (fs::path(out) / "damaged").string(), r.group + "/seed" + std::to_string(r.seed));
  std::error_code ec;
  if (fs::exists(r.out_dir + ".log", ec)) fs::rename(r.out_dir + ".log", to + ".log");
  return to;
}

}  // namespace alm::experiment
