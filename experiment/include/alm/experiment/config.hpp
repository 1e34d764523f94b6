// alm/experiment/config.hpp — experiment configurations: TOML files parsed once into a checked
// specification (spec.hpp).
//
// Every key is declared once against a member of Spec, with its type, default and check; a file
// may set any of them, `--set key=value` overrides any of them (key as section.name, value in
// TOML syntax or bare). Unknown keys, wrong types and bad values are errors that name the key and
// where it was set (file and line, or the command line). A Config is its Spec, every value's
// origin, and the learners' own parameters; programs read spec(). The resolved configuration
// (every key, final value) is written into each run directory, so a run can be repeated from it
// alone.
#pragma once

#include "alm/experiment/error.hpp"
#include "alm/experiment/spec.hpp"
#include "alm/experiment/value.hpp"

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace alm::experiment {

/// The experiments' default for lwpr.conf_rate: 0, the calibrated bound without its online
/// (conformal) scale. The residuals a learner sees in the closed loop, mostly exploration clouds
/// and samples at the observed rather than the desired acceleration, are not exchangeable with
/// the controller's queries; the scale learned from them halves the coverage on trusted steps
/// (docs/experiments.md, "A calibrated bound").
inline constexpr double kExperimentConfRate = 0.0;


class Config {
 public:
  /// The defaults only.
  Config();
  /// Reads `path`, then applies the overrides ("key=value") in order. Throws ConfigError.
  static Config load(const std::string& path, const std::vector<std::string>& overrides = {});
  /// The same from a file's content in memory; `path` names it in messages and is where
  /// relative paths in it start from.
  static Config from_text(const std::string& text, const std::string& path, const std::vector<std::string>& overrides = {});
  /// Applies one override; throws ConfigError naming the key.
  void set(const std::string& assignment);
  /// Applies every override, then checks the result (so that keys that must agree, such as
  /// arm.waypoints and arm.durations, can change together); throws ConfigError naming the key.
  void set(const std::vector<std::string>& assignments);

  /// The specification: every key's value, typed, checked.
  const Spec& spec() const { return spec_; }
  /// One key's value by its name (what the configuration's own tools need: alm doctor, tests).
  Value value(const std::string& key) const;
  /// A learner's parameters as set (its section, [lwpr] or [ssgp]): name -> value in the syntax
  /// of its Params::set.
  const std::map<std::string, std::string>& learner_section(const std::string& name) const;
  const std::map<std::string, std::string>& lwpr() const { return learner_section("lwpr"); }
  const std::map<std::string, std::string>& ssgp() const { return learner_section("ssgp"); }

  /// A copy with each (key, value) assigned from `origin` (a family's member: "family member 3 of
  /// family.waypoint_range") and checked as a file's values are; throws ConfigError naming the key.
  Config with(const std::vector<std::pair<std::string, Value>>& values, const std::string& origin) const;
  /// Gives `key` a value the run derives (the control step from the model's timestep, ...) where
  /// the configuration left it at its default; `why` is its origin from then on ("derived from
  /// the model: ..."). Returns whether it did. Throws ConfigError if the value fails a check.
  bool derive(const std::string& key, const Value& value, const std::string& why);
  /// The same for a learner parameter ([lwpr] or [ssgp], in the syntax of its Params::set) the
  /// configuration did not set.
  bool derive_learner(const std::string& section, const std::string& name, const std::string& value, const std::string& why);

  /// Where a key got its value: "FILE:LINE", "--set", "default" or "derived ...".
  std::string origin(const std::string& key) const;
  /// Where a learner parameter got its value; "default" where it was not set (the library's).
  std::string learner_origin(const std::string& section, const std::string& name) const;
  /// Whether an origin is one the run derived (Config::derive).
  static bool is_derived(const std::string& origin) { return origin.rfind("derived", 0) == 0; }
  /// Whether the user set it (a file or --set): neither the default nor derived.
  static bool is_set(const std::string& origin) { return origin != "default" && !is_derived(origin); }
  /// A key as an error names it: "FILE:LINE: key 'K'" (or "--set: key 'K'") where it was set,
  /// "FILE: key 'K' (default)" or "FILE: key 'K' (derived ...)" where it was not.
  std::string key_at(const std::string& key) const;
  /// Which values to_toml() annotates with their origin in a comment.
  enum class Origins { derived, every };
  /// Every key with its final value, as TOML; derived values (or all) say where they came from.
  std::string to_toml(Origins origins = Origins::derived) const;
  /// The file this configuration was read from ("" for defaults only).
  const std::string& path() const { return path_; }

 private:
  void assign(const std::string& key, const Value& v, const std::string& origin);
  void assign_override(const std::string& assignment);
  /// Values that follow from others: plant.slope is derived (numerically) from a plant.surface
  /// set without it.
  void derive_dependent();
  void validate_all() const;

  Spec spec_;
  std::map<std::string, std::string> origin_;  ///< key -> where it was set; absent: "default"
  std::map<std::string, std::map<std::string, std::string>> learner_, learner_origin_;  ///< section -> name -> value, origin
  std::string path_;
};

/// The documented keys: name, type, default, one line of help (for docs/configuration.md and --help).
struct KeyDoc {
  std::string key, type, default_value, help;
};
std::vector<KeyDoc> documented_keys();

}  // namespace alm::experiment
