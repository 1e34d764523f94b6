#include "alm/experiment/config.hpp"

#include <alm/explore/explorer.hpp>
#include <alm/learn/learner.hpp>
#include <alm/lwpr.hpp>
#include <alm/ssgp.hpp>
#include <alm/sim/surface.hpp>

#include "config_text.hpp"
#include "keys.hpp"
#include "toml_text.hpp"

#include <alm/io/atomic_file.hpp>
#include <alm/io/excerpt.hpp>

#include <algorithm>
#include <optional>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

namespace alm::experiment {

namespace {

std::string shown(std::string_view text) { return io::excerpt(text); }

std::string where(const toml::source_region& r, const std::string& path) { return path + ":" + std::to_string(r.begin.line); }

// The learners' parameter sections ([lwpr], [ssgp]): their parameter names, nullptr for any
// other section.
const std::vector<std::string>* learner_parameter_names(const std::string& section) {
  if (section == "lwpr") return &lwpr::Params::names();
  if (section == "ssgp") return &ssgp::Params::names();
  return nullptr;
}

std::string listed(const std::vector<std::string>& names) {
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

// A key config files cannot have, named with the tables there are (the learners' too).
std::string unknown_config_key(const std::string& key) {
  std::string lw, ss;
  for (const auto& n : lwpr::Params::names()) lw += (lw.empty() ? "" : ", ") + ("lwpr." + n);
  for (const auto& n : ssgp::Params::names()) ss += (ss.empty() ? "" : ", ") + ("ssgp." + n);
  return alm::experiment::unknown_key(key, {{"lwpr", lw}, {"ssgp", ss}});
}

// A learner's parameter that does not exist, with the nearest that does.
std::string unknown_parameter(const std::string& section, const std::string& name, const std::vector<std::string>& names) {
  const std::string near = nearest(name, names);
  return std::string("unknown ") + (section == "lwpr" ? "LWPR" : "SSGP") + " parameter '" + name + "'" +
         (near.empty() ? "" : " (did you mean '" + near + "'?)") + " (there are: " + listed(names) + ")";
}

}  // namespace

Config::Config() = default;

namespace {

const Key& key_named(const std::string& key) {
  const Key* k = find_key(key);
  if (!k) throw ConfigError("config: no key '" + key + "'");
  return *k;
}

}  // namespace

Value Config::value(const std::string& key) const { return key_named(key).get(spec_); }

std::string Config::origin(const std::string& key) const {
  (void)key_named(key);
  const auto it = origin_.find(key);
  return it == origin_.end() ? "default" : it->second;
}

std::string Config::key_at(const std::string& key) const {
  const std::string o = origin(key);
  if (is_set(o)) return o + ": key '" + key + "'";
  return (path_.empty() ? std::string("config") : path_) + ": key '" + key + "' (" + o + ")";
}

void Config::assign(const std::string& key, const Value& v, const std::string& origin) {
  const Key* k = find_key(key);
  if (!k) throw ConfigError(origin + ": " + unknown_config_key(key));
  if (k->check) {
    const std::string problem = k->check(v);
    if (!problem.empty()) throw ConfigError(origin + ": key '" + key + "' " + problem);
  }
  k->set(spec_, v);
  origin_[key] = origin;
  // one key, two members: the flailing baseline checks the task as often as the task does, and
  // moves with the completion gains
  spec_.explore.random.eval_every = spec_.arm.eval_every;
  spec_.explore.random.gains = spec_.explore.completion;
}

Config Config::load(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    const bool run_dir = std::filesystem::exists(std::filesystem::path(path) / "config.toml", ec);
    throw ConfigError(
        path + ": is a directory, not a configuration file" +
        (run_dir ? " (a run directory? its resolved configuration is " + (std::filesystem::path(path) / "config.toml").string() + ")" : ""));
  }
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  return from_text(text, path, overrides);
}

Config Config::from_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  Config c;
  c.path_ = path;
  const toml::table root = parse_toml_text(text, path);
  // An empty file is more likely a mistake (the wrong path, a file not yet written) than a wish
  // for every default.
  if (root.empty() && overrides.empty())
    throw ConfigError(path + ": the configuration has no keys (a run on every default would be the particle's; to mean that, write task = \"particle\")");
  std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& t, const std::string& prefix) {
    for (const auto& [k, node] : t) {
      const std::string key = prefix + std::string(k.str());
      const std::string origin = where(node.source(), path);
      const std::string section = prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1);
      if (const auto* names = learner_parameter_names(section)) {
        auto text = lwpr_text(node);
        if (std::find(names->begin(), names->end(), std::string(k.str())) == names->end()) {
          throw ConfigError(origin + ": key '" + key + "': " + unknown_parameter(section, std::string(k.str()), *names));
        }
        if (!text) throw ConfigError(origin + ": key '" + key + "' must be a number, boolean, string or array of numbers");
        c.learner_[section][std::string(k.str())] = *text;
        c.learner_origin_[section][std::string(k.str())] = origin;
        continue;
      }
      if (const auto* sub = node.as_table()) {
        if (!prefix.empty()) throw ConfigError(origin + ": unknown section '" + key + "'");
        walk(*sub, key + ".");
        continue;
      }
      const Key* s = find_key(key);
      if (!s) throw ConfigError(origin + ": " + unknown_config_key(key));
      auto v = convert(node, s->type);
      if (!v) throw ConfigError(origin + ": key '" + key + "' must be " + a_type_name(s->type));
      c.assign(key, *v, origin);
    }
  };
  walk(root, "");
  c.set(overrides);  // all of them, then the checks: keys that must agree may change together
  return c;
}

void Config::set(const std::string& assignment) {
  assign_override(assignment);
  derive_dependent();
  validate_all();
}

void Config::set(const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) assign_override(a);
  derive_dependent();
  validate_all();
}

Config Config::with(const std::vector<std::pair<std::string, Value>>& values, const std::string& origin) const {
  Config c = *this;
  for (const auto& [key, v] : values) c.assign(key, v, origin);
  c.derive_dependent();
  c.validate_all();
  return c;
}

bool Config::derive(const std::string& key, const Value& value, const std::string& why) {
  if (origin(key) != "default") return false;
  assign(key, value, why);
  validate_all();
  return true;
}

bool Config::derive_learner(const std::string& section, const std::string& name, const std::string& value, const std::string& why) {
  const auto* names = learner_parameter_names(section);
  if (!names || std::find(names->begin(), names->end(), name) == names->end()) throw ConfigError("config: no learner parameter '" + section + "." + name + "'");
  if (learner_origin(section, name) != "default") return false;
  learner_[section][name] = value;
  learner_origin_[section][name] = why;
  validate_all();
  return true;
}

std::string Config::learner_origin(const std::string& section, const std::string& name) const {
  const auto s = learner_origin_.find(section);
  if (s == learner_origin_.end()) return "default";
  const auto n = s->second.find(name);
  return n == s->second.end() ? "default" : n->second;
}

void Config::assign_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const std::string origin = "--set " + key;
  const auto dot = key.find('.');
  if (const auto* names = dot == std::string::npos ? nullptr : learner_parameter_names(key.substr(0, dot))) {
    const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
    if (std::find(names->begin(), names->end(), name) == names->end())
      throw ConfigError(origin + ": " + unknown_parameter(section, name, *names));
    std::string value = text;
    if (value.size() >= 2 && value.front() == '[' && value.back() == ']') value = value.substr(1, value.size() - 2);
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    learner_[section][name] = value;
    learner_origin_[section][name] = origin;
    return;
  }
  const Key* s = find_key(key);
  if (!s) throw ConfigError(origin + ": " + unknown_config_key(key));
  // Parse the value as TOML; a bare word is taken as a string.
  toml::table t;
  bool parsed = false;
  try {
    const std::string assignment = "v = " + text;  // checked as it is parsed: "[]" alone would look like a table header
    t = toml::parse(std::string(checked_toml_text(assignment, origin)));
    parsed = true;
  } catch (const toml::parse_error&) {
  } catch (const ConfigError&) {
  }
  if (!parsed) {
    if (s->type != Type::text) throw ConfigError(origin + ": '" + shown(text) + "' is not " + a_type_name(s->type));
    t = toml::table{{"v", text}};
  }
  auto v = convert(*t.get("v"), s->type);
  if (!v) throw ConfigError(origin + ": '" + shown(text) + "' is not " + a_type_name(s->type));
  assign(key, *v, origin);
}

void Config::derive_dependent() {
  if (origin("plant.surface") != "default" && origin("plant.slope") == "default") {
    spec_.plant.slope.clear();  // numeric: the default slope belongs to the default surface
    origin_["plant.slope"] = origin("plant.surface") + " (plant.slope derived from plant.surface)";
  }
}

const std::map<std::string, std::string>& Config::learner_section(const std::string& name) const {
  static const std::map<std::string, std::string> none;
  const auto it = learner_.find(name);
  return it == learner_.end() ? none : it->second;
}

std::string Config::to_toml(Origins origins) const {
  std::ostringstream o;
  o << "# resolved configuration: every key with its final value\n";
  std::string section;
  // A derived value says where it came from: a run directory's configuration tells what it used;
  // with Origins::every, every value does (alm doctor).
  auto note = [origins](std::string origin) {
    if (origins == Origins::derived && !is_derived(origin)) return std::string();
    std::replace(origin.begin(), origin.end(), '\n', ' ');  // a comment is one line
    if (origin != "default" && !is_derived(origin)) origin = "set: " + origin;
    return "  # " + origin;
  };
  auto emit = [&](const std::string& key, const std::string& value) {
    const auto dot = key.find('.');
    const std::string sec = dot == std::string::npos ? "" : key.substr(0, dot);
    if (sec != section) {
      o << "\n[" << sec << "]\n";
      section = sec;
    }
    o << (dot == std::string::npos ? key : key.substr(dot + 1)) << " = " << value << note(origin(key)) << "\n";
  };
  for (const auto& k : keys())
    if (k.name.find('.') == std::string::npos) emit(k.name, value_text(k.get(spec_)));
  for (const auto& k : keys()) {
    if (k.name.find('.') == std::string::npos) continue;
    Value v = as_written(k, k.get(spec_));
    // a file named relative to this configuration is written as an absolute path, so that the
    // resolved configuration repeats the run from wherever it lies (the run directory)
    if (k.name == "plant.model" && !path_.empty()) {
      const std::string& file = std::get<std::string>(v);
      if (!file.empty() && !std::filesystem::path(file).is_absolute())
        v = std::filesystem::absolute(std::filesystem::path(path_).parent_path() / file).lexically_normal().string();
    }
    emit(k.name, value_text(v));
  }
  for (const auto& [section, values] : learner_) {
    if (values.empty()) continue;
    o << "\n[" << section << "]\n";
    // A value is written bare only where it reads back as itself (a string such as "7  ", "1."
    // or "1 2" stays a string): the resolved file reproduces itself.
    auto reads_back = [](const std::string& v, const std::string& written) {
      if (v.empty() || v.find_first_not_of("0123456789+-.eE,inf") != std::string::npos) return false;
      try {
        const auto t = toml::parse("v = " + written);
        const auto again = lwpr_text(*t.get("v"));
        return again && *again == v;
      } catch (const toml::parse_error&) {
        return false;
      }
    };
    for (const auto& [k, v] : values) {
      const std::string why = note(learner_origin(section, k));
      if (reads_back(v, v))
        o << k << " = " << v << why << "\n";
      else if (reads_back(v, "[" + v + "]"))
        o << k << " = [" << v << "]" << why << "\n";
      else
        o << k << " = " << toml::value<std::string>(v) << why << "\n";
    }
  }
  return o.str();
}

std::vector<KeyDoc> documented_keys() {
  std::vector<KeyDoc> out;
  const Spec defaults;  // a key's default is its member's initialiser
  for (const auto& k : keys()) out.push_back({k.name, type_name(k.type), value_text(as_written(k, k.get(defaults))), k.help});
  // what resolve() derives from the task where a configuration leaves them unset (learner_defaults.hpp)
  auto lwpr_default = [](const std::string& n) -> std::string {
    if (n == "conf_rate") return "0 (experiments; library: 0.01)";
    if (n == "norm_in" || n == "init_D" || n == "update_D") return "arm: from the movement; else library default";
    return "library default";
  };
  for (const auto& n : lwpr::Params::names()) out.push_back({"lwpr." + n, "as alm lwpr fit --set", lwpr_default(n), "LWPR parameter"});
  for (const auto& n : ssgp::Params::names())
    out.push_back({"ssgp." + n, "as alm fit --learner ssgp --set", n == "fit_region" ? "from the task's states" : "library default", "SSGP parameter"});
  return out;
}

}  // namespace alm::experiment
