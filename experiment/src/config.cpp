#include "alm/experiment/config.hpp"

#include <alm/explore/explorer.hpp>
#include <alm/learn/learner.hpp>
#include <alm/lwpr.hpp>
#include <alm/ssgp.hpp>
#include <alm/sim/surface.hpp>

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

enum class Type { integer, number, boolean, text, numbers, table, gains };

struct Schema {
  std::string key;
  Type type;
  Value def;
  std::string help;
  std::function<std::string(const Value&)> check;  ///< empty string: fine, else the complaint
};

std::string type_name(Type t) {
  switch (t) {
    case Type::integer:
      return "integer";
    case Type::number:
      return "number";
    case Type::boolean:
      return "boolean";
    case Type::text:
      return "string";
    case Type::numbers:
      return "array of numbers";
    case Type::table:
      return "array of arrays of numbers";
    case Type::gains:
      return "number or array of numbers";
  }
  return "?";
}

std::string shown(std::string_view text) { return io::excerpt(text); }

// The type with its article, for "is not a number", "is not an integer".
std::string a_type_name(Type t) {
  const std::string n = type_name(t);
  return (n[0] == 'a' || n[0] == 'i' ? "an " : "a ") + n;
}

auto positive = [](const Value& v) -> std::string {
  const double x = std::holds_alternative<double>(v) ? std::get<double>(v) : static_cast<double>(std::get<std::int64_t>(v));
  return x > 0 ? "" : "must be > 0";
};
auto non_negative = [](const Value& v) -> std::string {
  const double x = std::holds_alternative<double>(v) ? std::get<double>(v) : static_cast<double>(std::get<std::int64_t>(v));
  return x >= 0 ? "" : "must be >= 0";
};
auto positive_finite = [](const Value& v) -> std::string {
  const double x = std::holds_alternative<double>(v) ? std::get<double>(v) : static_cast<double>(std::get<std::int64_t>(v));
  return x > 0 && std::isfinite(x) ? "" : "must be > 0 and finite";
};
auto non_negative_finite = [](const Value& v) -> std::string {
  const double x = std::get<double>(v);
  return x >= 0 && std::isfinite(x) ? "" : "must be >= 0 and finite";
};
auto fraction = [](const Value& v) -> std::string {
  const double x = std::get<double>(v);
  return x > 0 && x <= 1 ? "" : "must be in (0, 1]";
};
auto finite = [](const Value& v) -> std::string { return std::isfinite(std::get<double>(v)) ? "" : "must be finite"; };
auto gains = [](const Value& v) -> std::string {
  const auto& g = std::get<NumberList>(v);
  if (g.empty()) return "needs one gain for every joint or one per joint";
  for (double x : g)
    if (!(x >= 0) || !std::isfinite(x)) return "must be >= 0 and finite (every entry)";
  return "";
};
auto one_of(std::vector<std::string> options) {
  return [options](const Value& v) -> std::string {
    const auto& s = std::get<std::string>(v);
    if (std::find(options.begin(), options.end(), s) != options.end()) return "";
    std::string all;
    for (const auto& o : options) all += (all.empty() ? "" : ", ") + o;
    return "must be one of " + all + " (got '" + s + "')";
  };
}

constexpr double kInf = std::numeric_limits<double>::infinity();

const std::vector<Schema>& schema() {
  static const std::vector<Schema> s = {
      {"seed", Type::integer, std::int64_t{1}, "seed of the run's random generator", non_negative},
      {"task", Type::text, std::string("particle"), "particle (reach a goal) or arm (track a movement)", one_of({"particle", "arm"})},
      {"strategy", Type::text, std::string("setpoint_cloud"),
       "exploration (alm::explore): setpoint_cloud or shifting_setpoint (particle), pid_completion or pid_always (arm), random (baseline) or none "
       "(pure exploitation)",
       one_of(explore::strategy_names())},
      {"learner", Type::text, std::string("lwpr"), "the learner (alm::learn); its parameters are in the section of its name",
       one_of(learn::learner_kinds())},
      {"theta", Type::number, 2.0, "confidence threshold: the model is trusted while its bound is below it (N or N m)", positive},
      {"confidence", Type::text, std::string("sigma"),
       "what is compared with theta: sigma (the model's one-sigma bound) or interval (its width, 2 sigma)", one_of({"sigma", "interval"})},
      {"max_trials", Type::integer, std::int64_t{10}, "trials before the run gives up", positive},
      {"max_steps", Type::integer, std::int64_t{20000}, "samples per trial (all modes) before it is abandoned", positive},
      {"dt", Type::number, 0.01,
       "control step, s: the torque is held over it; a whole multiple of an MJCF model's timestep (left out: the model's timestep on mujoco, 0.001 "
       "on ode and analytic, 0.01 on the particle)",
       positive},
      {"initial_cloud", Type::integer, std::int64_t{100}, "random actions that initialise the model at the start (thesis: 100)", non_negative},
      {"initial_std", Type::number, 1.0, "their standard deviation, N or N m (thesis: N(0, 1))", positive_finite},

      {"plant.engine", Type::text, std::string("particle"), "particle, mujoco, ode or analytic", one_of({"particle", "mujoco", "ode", "analytic"})},
      {"plant.mass", Type::number, 1.0, "particle mass m, kg", positive_finite},
      {"plant.drag", Type::number, 0.5, "particle drag coefficient c, N s/m", non_negative},
      {"plant.surface", Type::text, std::string("4*exp(-(1-x)^2)+sin(x)"), "surface f(x) (muParser formula in x; eq. 4.7)", {}},
      {"plant.slope", Type::text, std::string("(8-8*x)*exp(-(1-x)^2)+cos(x)"), "its derivative f'(x); empty: numeric", {}},
      {"plant.x0", Type::number, -6.0, "particle start position, m", finite},
      {"plant.v0", Type::number, 0.0, "particle start velocity, m/s", finite},
      {"plant.max_force", Type::number, kInf, "|tau| limit per degree of freedom, N or N m (inf: none)", positive},
      {"plant.model", Type::text, std::string("../models/arm2.xml"), "MJCF file (mujoco), relative to the config file", {}},
      {"plant.integrator", Type::text, std::string("model"), "mujoco: model, euler or rk4; analytic: rk4, euler or semi_implicit_euler",
       one_of({"model", "euler", "rk4", "semi_implicit_euler"})},
      {"plant.gravity", Type::number, 9.81, "gravity for the arms, m/s^2", finite},
      {"plant.q0", Type::numbers, NumberList{}, "arm start angles, rad (empty: the model's / hanging down)", {}},

      {"goal.x", Type::number, 6.0, "particle goal position, m", finite},
      {"goal.v", Type::number, 0.0, "particle goal velocity, m/s", finite},
      {"goal.tol_x", Type::number, 0.1, "reached within this distance, m", positive},
      {"goal.tol_v", Type::number, 0.1, "and this speed difference, m/s", positive},
      {"goal.duration", Type::number, 10.0, "bang-bang time to the goal from the start of a trial, s", positive_finite},
      {"goal.min_horizon", Type::number, 1.0, "the re-planned bang-bang never looks less far ahead than this, s", positive_finite},
      {"goal.max_accel", Type::number, 2.0, "a re-planned bang-bang asking more than this acceleration is stretched in time, m/s^2", positive},

      {"explore.cloud_size", Type::integer, std::int64_t{100}, "random actions per setpoint (thesis: 100)", positive},
      {"explore.until_confident", Type::boolean, false, "variable cloud: stop once the bound at the setpoint is below theta", {}},
      {"explore.cloud_max", Type::integer, std::int64_t{500}, "most actions of a variable cloud", positive},
      {"explore.cloud_std", Type::number, 1.0, "spread of the random actions around the setpoint's torque, N or N m", positive_finite},
      {"explore.return", Type::text, std::string("reset"),
       "after each action: reset (put the simulated plant back on the setpoint) or pid (drive it back)", one_of({"reset", "pid"})},
      {"explore.return_steps", Type::integer, std::int64_t{50}, "pid return: steps per return", positive},
      {"explore.return_kp", Type::number, 20.0, "pid return gain, N/m or N m/rad", non_negative},
      {"explore.return_kd", Type::number, 5.0, "pid return damping, N s/m or N m s/rad", non_negative},
      {"explore.completion_kp", Type::gains, NumberList{100.0},
       "pid_completion and flailing: high gain, N m/rad, one or one per joint (left out: from the model's inertia, omega 20 rad/s)", gains},
      {"explore.completion_kd", Type::gains, NumberList{10.0},
       "pid_completion and flailing: high damping, N m s/rad, one or one per joint (left out: from the model's inertia, zeta 1)", gains},
      {"explore.completion_feedforward",
       Type::boolean,
       false,
       "pid_completion (ALM's variant): the high-gain PD adds to the model's torque instead of replacing it",
       {}},
      {"explore.completion_resume",
       Type::boolean,
       false,
       "pid_completion (ALM's variant): the composite controller takes over again wherever the bound passes theta",
       {}},

      {"shift.random_actions", Type::integer, std::int64_t{20}, "shifting_setpoint step 1: one-step random actions where a stage starts unsupported",
       positive},
      {"shift.spread", Type::number, 1.0, "shifting_setpoint step 1: std of those actions around the last stage's torque, N or N m", positive_finite},
      {"shift.lq_actions", Type::integer, std::int64_t{10}, "shifting_setpoint steps 4, 6: one-step actions with the LQ controller per cloud",
       positive},
      {"shift.perturb", Type::number, 0.05, "shifting_setpoint steps 4, 6: std of their start states around the setpoint, m (rad) and m/s (rad/s)",
       non_negative_finite},
      {"shift.lq_spread", Type::number, 0.3, "shifting_setpoint steps 4, 6: std added to the LQ controller's torque, N or N m", non_negative_finite},
      {"shift.rate", Type::number, 0.5, "shifting_setpoint step 5: fraction of the Gauss-Newton step towards the goal per shift, (0, 1]", fraction},
      {"shift.max_shifts", Type::integer, std::int64_t{20}, "shifting_setpoint step 5: most shifts per round", positive},
      {"shift.max_rounds", Type::integer, std::int64_t{3}, "shifting_setpoint steps 5-6: most rounds before a stage acts on the model as it is",
       positive},
      {"shift.tolerance", Type::number, 0.02, "shifting_setpoint step 5: goal reached when a shift would move the torque less, N or N m",
       positive_finite},
      {"shift.width_q", Type::number, 0.5, "shifting_setpoint forward model: kernel width in position, m or rad", positive_finite},
      {"shift.width_qd", Type::number, 0.5, "shifting_setpoint forward model: kernel width in velocity, m/s or rad/s", positive_finite},
      {"shift.width_tau", Type::number, 1.0, "shifting_setpoint forward model: kernel width in torque, N or N m", positive_finite},
      {"shift.ridge", Type::number, 0.1, "shifting_setpoint forward model: ridge on the local slopes, per kernel width", non_negative_finite},
      {"shift.prior_sd", Type::number, 1.0, "shifting_setpoint confidence: one pseudo-sample of this error, N or N m", non_negative_finite},

      {"random.every", Type::integer, std::int64_t{3}, "baseline: one random action after every this many controlled ones (thesis: 3)", positive},
      {"random.std", Type::number, 1.0, "baseline: spread of the random actions (thesis: N(0, 1))", positive_finite},
      {"random.stuck_steps", Type::integer, std::int64_t{300}, "stuck: this many steps slower than stuck_speed away from the goal", positive},
      {"random.stuck_speed", Type::number, 0.05, "stuck speed, m/s", positive_finite},
      {"random.retrain_points", Type::integer, std::int64_t{100}, "random actions where the particle got stuck or overshot (thesis: 100)",
       non_negative},

      {"arm.movement", Type::text, std::string("waypoints"),
       "waypoints (minimum jerk in joint space), figure8 or reach (the tip's Cartesian path, by inverse kinematics from plant.q0)",
       one_of({"waypoints", "figure8", "reach"})},
      {"arm.waypoints", Type::table, NumberTable{{-M_PI / 2, 0.0}, {0.0, M_PI / 2}, {-M_PI / 2, 0.0}}, "joint-space waypoints, rad", {}},
      {"arm.durations", Type::numbers, NumberList{1.5, 1.5}, "minimum-jerk segment durations, s", {}},
      {"arm.site", Type::text, std::string(""), "figure8, reach: the MJCF site that follows the path (empty: the model's last site)", {}},
      {"arm.center", Type::numbers, NumberList{}, "figure8: its centre; reach: home, m, world frame (empty: the tip at plant.q0)", {}},
      {"arm.size", Type::numbers, NumberList{0.1, 0.06}, "figure8: half-width and half-height, m", {}},
      {"arm.plane", Type::text, std::string("yz"), "figure8: the plane it lies in (width along the first axis)", one_of({"yz", "xz", "xy"})},
      {"arm.loops", Type::integer, std::int64_t{2}, "figure8: loops in one movement", positive},
      {"arm.period", Type::number, 2.0, "figure8: seconds per loop (minimum-jerk timing over all loops)", positive_finite},
      {"arm.targets", Type::table, NumberTable{}, "reach: targets (x, y, z), m, world frame, each reached from home and back", {}},
      {"arm.reach_duration", Type::number, 1.0, "reach: seconds per straight leg, rest to rest", positive_finite},
      {"arm.kp", Type::gains, NumberList{10.0},
       "low-gain feedback on the learned model, N m/rad, one or one per joint (left out: from the model's inertia, omega 5 rad/s)", gains},
      {"arm.kd", Type::gains, NumberList{1.0}, "low-gain damping, N m s/rad, one or one per joint (left out: from the model's inertia, zeta 0.5)", gains},
      {"arm.nmse_threshold", Type::number, 0.05, "stop once the model's nMSE on the movement is below this", positive},
      {"arm.flail_steps", Type::integer, std::int64_t{500}, "random flailing: steps per random target", positive},
      {"arm.flail_budget", Type::integer, std::int64_t{60000}, "random flailing: most samples", positive},
      {"arm.eval_every", Type::integer, std::int64_t{500},
       "samples between two checks of the nMSE on the movement (flailing, and within every trial)", positive},

      {"heldout.center", Type::numbers, NumberList{}, "held-out movement of the same family: arm.center replaced (empty: not replaced)", {}},
      {"heldout.size", Type::numbers, NumberList{}, "held-out movement: arm.size replaced", {}},
      {"heldout.period", Type::number, 0.0, "held-out movement: arm.period replaced (0: not)", non_negative_finite},
      {"heldout.targets", Type::table, NumberTable{}, "held-out movement: arm.targets replaced", {}},
      {"heldout.waypoints", Type::table, NumberTable{}, "held-out movement: arm.waypoints replaced (arm.durations kept)", {}},

      {"output.model_format", Type::text, std::string("alm"), "final model file: alm or xml (LWPR), ssgp (SSGP); left at the default, the learner's own",
       one_of({"alm", "xml", "ssgp"})},
  };
  return s;
}

// A value as a file spells it: one gain for every joint as a number.
Value as_written(const Schema& s, const Value& v) {
  if (s.type == Type::gains && std::get<NumberList>(v).size() == 1) return std::get<NumberList>(v)[0];
  return v;
}

const Schema* find_key(const std::string& key) {
  for (const auto& s : schema())
    if (s.key == key) return &s;
  return nullptr;
}

std::string known_near(const std::string& key) {
  // the section's keys, to help a typo
  const auto dot = key.find('.');
  const std::string section = dot == std::string::npos ? "" : key.substr(0, dot + 1);
  std::string out;
  for (const auto& s : schema()) {
    const bool same = section.empty() ? s.key.find('.') == std::string::npos : s.key.rfind(section, 0) == 0;
    if (same) out += (out.empty() ? "" : ", ") + s.key;
  }
  return out;
}

std::string value_text(const Value& v) {
  std::ostringstream o;
  o.precision(17);
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>) {
          o << toml::value<std::string>(x);
        } else if constexpr (std::is_same_v<T, bool>) {
          o << (x ? "true" : "false");
        } else if constexpr (std::is_same_v<T, double>) {
          if (std::isinf(x))
            o << (x > 0 ? "inf" : "-inf");
          else if (std::isnan(x))
            o << "nan";
          else {
            char buf[32];  // the shortest text that reads back as the same double
            const auto r = std::to_chars(buf, buf + sizeof buf, x);
            std::string t(buf, r.ptr);
            if (t.find_first_of(".eE") == std::string::npos) t += ".0";
            o << t;
          }
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          o << x;
        } else if constexpr (std::is_same_v<T, NumberList>) {
          o << "[";
          for (std::size_t i = 0; i < x.size(); ++i) o << (i ? ", " : "") << value_text(Value(x[i]));
          o << "]";
        } else {
          o << "[";
          for (std::size_t i = 0; i < x.size(); ++i) o << (i ? ", " : "") << value_text(Value(x[i]));
          o << "]";
        }
      },
      v);
  return o.str();
}

// A TOML node as a Value of the wanted type; empty optional if the type does not fit.
std::optional<Value> convert(const toml::node& n, Type t) {
  switch (t) {
    case Type::integer:
      if (auto v = n.value_exact<std::int64_t>()) return Value(*v);
      return std::nullopt;
    case Type::number:
      if (auto v = n.value_exact<double>()) return Value(*v);
      if (auto v = n.value_exact<std::int64_t>()) return Value(static_cast<double>(*v));
      return std::nullopt;
    case Type::boolean:
      if (auto v = n.value_exact<bool>()) return Value(*v);
      return std::nullopt;
    case Type::text:
      if (auto v = n.value_exact<std::string>()) return Value(*v);
      return std::nullopt;
    case Type::numbers: {
      const auto* a = n.as_array();
      if (!a) return std::nullopt;
      NumberList out;
      for (const auto& e : *a) {
        auto x = convert(e, Type::number);
        if (!x) return std::nullopt;
        out.push_back(std::get<double>(*x));
      }
      return Value(out);
    }
    case Type::gains: {  // one gain for every joint, or one per joint
      if (auto v = convert(n, Type::number)) return Value(NumberList{std::get<double>(*v)});
      return convert(n, Type::numbers);
    }
    case Type::table: {
      const auto* a = n.as_array();
      if (!a) return std::nullopt;
      NumberTable out;
      for (const auto& e : *a) {
        auto row = convert(e, Type::numbers);
        if (!row) return std::nullopt;
        out.push_back(std::get<NumberList>(*row));
      }
      return Value(out);
    }
  }
  return std::nullopt;
}

// An LWPR parameter from TOML: a number, a boolean, a string or an array of numbers, in the
// syntax of alm::lwpr::Params::set.
std::optional<std::string> lwpr_text(const toml::node& n) {
  // numbers in their shortest round-trip form (0.1, not 0.10000000000000001): the text reads back
  // as the same double and as itself
  auto shortest = [](std::string& out, double x) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, x);
    out.append(b, r.ptr);
  };
  if (auto v = n.value_exact<bool>()) return std::string(*v ? "1" : "0");
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  std::string o;
  if (auto v = n.value_exact<double>()) {
    shortest(o, *v);
    return o;
  }
  if (auto v = n.value_exact<std::string>()) return *v;
  if (const auto* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      auto x = convert((*a)[i], Type::number);
      if (!x) return std::nullopt;
      if (i) o += ',';
      shortest(o, std::get<double>(*x));
    }
    return o;
  }
  return std::nullopt;
}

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

}  // namespace

Config::Config() {
  for (const auto& s : schema()) entries_[s.key] = Entry{s.def, "default"};
}

const Config::Entry& Config::entry(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw ConfigError("config: no key '" + key + "'");
  return it->second;
}

void Config::assign(const std::string& key, const Value& v, const std::string& origin) {
  const Schema* s = find_key(key);
  if (!s) throw ConfigError(origin + ": unknown key '" + key + "' (known here: " + known_near(key) + ")");
  if (s->check) {
    const std::string problem = s->check(v);
    if (!problem.empty()) throw ConfigError(origin + ": key '" + key + "' " + problem);
  }
  entries_[key] = Entry{v, origin};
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
  std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& t, const std::string& prefix) {
    for (const auto& [k, node] : t) {
      const std::string key = prefix + std::string(k.str());
      const std::string origin = where(node.source(), path);
      const std::string section = prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1);
      if (const auto* names = learner_parameter_names(section)) {
        auto text = lwpr_text(node);
        if (std::find(names->begin(), names->end(), std::string(k.str())) == names->end()) {
          throw ConfigError(origin + ": unknown key '" + key + "' (" + (section == "lwpr" ? "LWPR" : "SSGP") + " parameters: " + listed(*names) + ")");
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
      const Schema* s = find_key(key);
      if (!s) throw ConfigError(origin + ": unknown key '" + key + "' (known here: " + known_near(key) + ")");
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

bool Config::derive(const std::string& key, const Value& value, const std::string& why) {
  if (entry(key).origin != "default") return false;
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
      throw ConfigError(origin + ": unknown " + (section == "lwpr" ? "LWPR" : "SSGP") + " parameter '" + name + "' (there are: " + listed(*names) + ")");
    std::string value = text;
    if (value.size() >= 2 && value.front() == '[' && value.back() == ']') value = value.substr(1, value.size() - 2);
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    learner_[section][name] = value;
    learner_origin_[section][name] = origin;
    return;
  }
  const Schema* s = find_key(key);
  if (!s) throw ConfigError(origin + ": unknown key '" + key + "' (known here: " + known_near(key) + ")");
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
  Entry& slope = entries_.at("plant.slope");
  const Entry& surface = entries_.at("plant.surface");
  if (surface.origin != "default" && slope.origin == "default") {
    slope.value = std::string();  // numeric: the default slope belongs to the default surface
    slope.origin = surface.origin + " (plant.slope derived from plant.surface)";
  }
}

namespace {

// A particle's slope formula must be the derivative of its surface: checked against muParser's
// numeric derivative over the stretch the particle travels (start and goal, 2 m either side).
void check_slope(const std::string& surface, const std::string& slope, double a, double b, const std::string& surface_origin,
                 const std::string& where) {
  std::optional<sim::Surface> exact, numeric;
  try {
    numeric.emplace(surface, "");
  } catch (const std::exception& e) {
    throw ConfigError(surface_origin + ": key 'plant.surface': " + e.what());
  }
  if (slope.empty()) return;  // derived numerically
  try {
    exact.emplace(surface, slope);
  } catch (const std::exception& e) {
    throw ConfigError(where + ": key 'plant.slope': " + e.what());
  }
  const double lo = std::min(a, b) - 2, hi = std::max(a, b) + 2;
  for (int k = 0; k <= 400; ++k) {
    const double x = lo + (hi - lo) * k / 400.0;
    const double d = exact->slope(x), n = numeric->slope(x);
    if (!std::isfinite(d) || !std::isfinite(n)) continue;
    if (std::abs(d - n) > 1e-4 * (1 + std::abs(n))) {
      std::ostringstream m;
      m.precision(6);
      m << where << ": key 'plant.slope' ('" << shown(slope) << "') is not the derivative of plant.surface ('" << shown(surface) << "'): at x = " << x
        << " it gives " << d << ", the surface's numeric derivative " << n << " (leave plant.slope empty to derive it)";
      throw ConfigError(m.str());
    }
  }
}

}  // namespace

void Config::validate_all() const {
  // The learner's parameters must make a valid model for the task's dimensions.
  // The arm has as many joints as its waypoints have angles (the plant is checked against
  // them when it is built); the particle has one.
  const std::string task = std::get<std::string>(entry("task").value);
  if (task == "particle") {
    const auto& slope = std::get<std::string>(entry("plant.slope").value);
    if (entry("plant.surface").origin != "default" || entry("plant.slope").origin != "default")
      check_slope(std::get<std::string>(entry("plant.surface").value), slope, std::get<double>(entry("plant.x0").value),
                  std::get<double>(entry("goal.x").value), entry("plant.surface").origin, entry("plant.slope").origin);
  }
  const auto& wp = std::get<NumberTable>(entry("arm.waypoints").value);
  const auto& du = std::get<NumberList>(entry("arm.durations").value);
  const std::string& movement = std::get<std::string>(entry("arm.movement").value);
  const auto& q0 = std::get<NumberList>(entry("plant.q0").value);
  auto key_error = [&](const std::string& key, const std::string& what) { return ConfigError(entry(key).origin + ": key '" + key + "' " + what); };
  auto check_points = [&](const std::string& key, const NumberTable& t) {
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k].size() != 3)
        throw key_error(key, "needs (x, y, z) per target: target " + std::to_string(k + 1) + " has " + std::to_string(t[k].size()));
  };
  auto check_waypoints = [&](const std::string& key, const NumberTable& w) {
    if (w.size() < 2) throw key_error(key, "needs at least two waypoints");
    if (w[0].empty()) throw key_error(key, "has a waypoint without angles");
    for (std::size_t k = 0; k < w.size(); ++k)
      for (double a : w[k])
        if (!std::isfinite(a)) throw key_error(key, "has an angle that is not finite in waypoint " + std::to_string(k + 1));
    for (std::size_t k = 1; k < w.size(); ++k) {
      if (w[k].size() != w[0].size()) {
        throw ConfigError(entry(key).origin + ": key '" + key + "': waypoint " + std::to_string(k + 1) + " has " + std::to_string(w[k].size()) +
                          " angles, the first " + std::to_string(w[0].size()) + " (one per joint)");
      }
    }
  };
  if (task == "arm" && movement != "waypoints") {
    // a Cartesian movement: the joints are plant.q0's, where the inverse kinematics starts
    if (std::get<std::string>(entry("plant.engine").value) != "mujoco")
      throw key_error("arm.movement", "= " + movement + " needs plant.engine = mujoco (the tip's Jacobians come from MuJoCo)");
    if (q0.empty()) throw key_error("plant.q0", "is needed for arm.movement = " + movement + ": the posture the movement starts from");
    for (const char* key : {"arm.center", "heldout.center"}) {
      const auto& c = std::get<NumberList>(entry(key).value);
      if (!c.empty() && c.size() != 3) throw key_error(key, "needs (x, y, z), got " + std::to_string(c.size()) + " numbers");
    }
    for (const char* key : {"arm.size", "heldout.size"}) {
      const auto& sz = std::get<NumberList>(entry(key).value);
      if (sz.empty() && std::string(key) == "heldout.size") continue;
      if (sz.size() != 2 || !(sz[0] > 0) || !(sz[1] > 0) || !std::isfinite(sz[0]) || !std::isfinite(sz[1]))
        throw key_error(key, "needs two positive sizes (half-width, half-height), m");
    }
    if (movement == "reach" && std::get<NumberTable>(entry("arm.targets").value).empty())
      throw key_error("arm.targets", "needs at least one target for arm.movement = reach");
    check_points("arm.targets", std::get<NumberTable>(entry("arm.targets").value));
    check_points("heldout.targets", std::get<NumberTable>(entry("heldout.targets").value));
    if (!std::get<NumberTable>(entry("heldout.waypoints").value).empty()) throw key_error("heldout.waypoints", "is for arm.movement = waypoints");
  } else if (task == "arm") {
    for (const char* key : {"heldout.center", "heldout.size"})
      if (!std::get<NumberList>(entry(key).value).empty()) throw key_error(key, "is for a Cartesian arm.movement (figure8, reach)");
    if (!std::get<NumberTable>(entry("heldout.targets").value).empty()) throw key_error("heldout.targets", "is for arm.movement = reach");
    const auto& hw = std::get<NumberTable>(entry("heldout.waypoints").value);
    if (!hw.empty()) {
      check_waypoints("heldout.waypoints", hw);
      if (hw.size() != wp.size() || hw[0].size() != wp[0].size())
        throw key_error("heldout.waypoints", "needs as many waypoints and angles as arm.waypoints (" + std::to_string(wp.size()) + " of " +
                                                 std::to_string(wp.empty() ? 0 : wp[0].size()) + "), for arm.durations");
    }
  }
  if (task == "arm" && movement == "waypoints") {
    check_waypoints("arm.waypoints", wp);
    if (du.size() != wp.size() - 1) {
      throw ConfigError(entry("arm.durations").origin + ": key 'arm.durations' needs one duration per segment (" + std::to_string(wp.size() - 1) +
                        " for " + std::to_string(wp.size()) + " waypoints, got " + std::to_string(du.size()) + ")");
    }
    for (double d : du)
      if (!(d > 0) || !std::isfinite(d)) throw ConfigError(entry("arm.durations").origin + ": key 'arm.durations' must be positive and finite");
    if (!q0.empty() && q0.size() != wp[0].size()) {
      throw ConfigError(entry("plant.q0").origin + ": key 'plant.q0' has " + std::to_string(q0.size()) + " angles; arm.waypoints (" +
                        entry("arm.waypoints").origin + ") have " + std::to_string(wp[0].size()) + " (one per joint)");
    }
  }
  const int dof = task != "arm" ? 1 : movement == "waypoints" ? static_cast<int>(wp[0].size()) : static_cast<int>(q0.size());
  const int n_in = 3 * dof, n_out = dof;
  lwpr::Params p(n_in, n_out);
  p.conf_rate = kExperimentConfRate;
  const auto& lwpr_set = lwpr();
  const auto& lwpr_from = learner_origin_.count("lwpr") ? learner_origin_.at("lwpr") : std::map<std::string, std::string>{};
  for (const auto& [k, v] : lwpr_set) {
    try {
      p.set(k, v);
    } catch (const lwpr::Error& e) {
      throw ConfigError(lwpr_from.at(k) + ": key 'lwpr." + k + "': " + e.what());
    }
  }
  try {
    p.validate();
  } catch (const lwpr::Error& e) {
    std::string origin = "lwpr";
    for (const auto& [k, o] : lwpr_from)
      if (std::string(e.what()).find("'" + k + "'") != std::string::npos) origin = o;
    throw ConfigError(origin + ": " + e.what());
  }
  // SSGP's parameters (each set() validates the whole set).
  ssgp::Params q;
  q.n_in = n_in;
  q.n_out = n_out;
  if (learner_.count("ssgp"))
    for (const auto& [k, v] : learner_.at("ssgp")) {
      try {
        q.set(k, v);
      } catch (const ssgp::Error& e) {
        throw ConfigError(learner_origin_.at("ssgp").at(k) + ": key 'ssgp." + k + "': " + e.what());
      }
    }
}

const std::map<std::string, std::string>& Config::learner_section(const std::string& name) const {
  static const std::map<std::string, std::string> none;
  const auto it = learner_.find(name);
  return it == learner_.end() ? none : it->second;
}

std::int64_t Config::integer(const std::string& key) const { return std::get<std::int64_t>(entry(key).value); }
double Config::number(const std::string& key) const { return std::get<double>(entry(key).value); }
bool Config::flag(const std::string& key) const { return std::get<bool>(entry(key).value); }
const std::string& Config::text(const std::string& key) const { return std::get<std::string>(entry(key).value); }
const NumberList& Config::numbers(const std::string& key) const { return std::get<NumberList>(entry(key).value); }
const NumberTable& Config::table(const std::string& key) const { return std::get<NumberTable>(entry(key).value); }
std::string Config::origin(const std::string& key) const { return entry(key).origin; }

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
    o << (dot == std::string::npos ? key : key.substr(dot + 1)) << " = " << value << note(entries_.at(key).origin) << "\n";
  };
  for (const auto& s : schema())
    if (s.key.find('.') == std::string::npos) emit(s.key, value_text(entries_.at(s.key).value));
  for (const auto& s : schema()) {
    if (s.key.find('.') == std::string::npos) continue;
    Value v = entries_.at(s.key).value;
    v = as_written(s, v);
    // a file named relative to this configuration is written as an absolute path, so that the
    // resolved configuration repeats the run from wherever it lies (the run directory)
    if (s.key == "plant.model" && !path_.empty()) {
      const std::string& file = std::get<std::string>(v);
      if (!file.empty() && !std::filesystem::path(file).is_absolute())
        v = std::filesystem::absolute(std::filesystem::path(path_).parent_path() / file).lexically_normal().string();
    }
    emit(s.key, value_text(v));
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
  for (const auto& s : schema()) out.push_back({s.key, type_name(s.type), value_text(as_written(s, s.def)), s.help});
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
