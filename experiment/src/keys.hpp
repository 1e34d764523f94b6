// The configuration's keys, each declared once against a member of Spec (spec.hpp): its type,
// the check of its range, one line of documentation, and how its value is read from and written
// to the Spec. The default is the member's initialiser. Private to the experiment module: the
// only place where a key's name meets its member.
#pragma once

#include "alm/experiment/spec.hpp"
#include "alm/experiment/value.hpp"

#include <functional>
#include <string>
#include <vector>

namespace alm::experiment {

enum class Type { integer, number, boolean, text, numbers, table, gains };

std::string type_name(Type t);
/// The type with its article, for "is not a number", "is not an integer".
std::string a_type_name(Type t);

struct Key {
  std::string name;  ///< section.name, or name for a top-level key
  Type type;
  std::string help;
  std::function<std::string(const Value&)> check;  ///< empty string: fine, else the complaint
  std::function<Value(const Spec&)> get;
  std::function<void(Spec&, const Value&)> set;
};

/// Every key, in the order of the documentation and of config.toml.
const std::vector<Key>& keys();
/// The key called `name`, or nullptr.
const Key* find_key(const std::string& name);
/// The keys of `name`'s section, to help a typo.
std::string known_near(const std::string& name);
/// "unknown key 'NAME' ...": the keys of its table (and the nearest spelling of the key, if one is
/// near), or, for a table that does not exist, the nearest table that does; other_tables: tables
/// whose keys are not keys() (the learners'), with their keys listed.
std::string unknown_key(const std::string& name, const std::vector<std::pair<std::string, std::string>>& other_tables = {});
/// Of `names`, the one nearest to `name` if it is near enough to be a slip of the keyboard (a
/// third of its letters, at most 3 edits, a swap of neighbours one), else "".
std::string nearest(const std::string& name, const std::vector<std::string>& names);
/// A value as a file spells it: one gain for every joint as a number.
Value as_written(const Key& k, const Value& v);

}  // namespace alm::experiment
