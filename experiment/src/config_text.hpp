// Configuration values as TOML spells them: a TOML node as a typed value, a value as the text
// that reads back as itself, a learner parameter in the syntax of its Params::set. Private to
// the experiment module.
#pragma once

#include "alm/experiment/value.hpp"
#include "keys.hpp"

#include <optional>
#include <string>

namespace toml {
inline namespace v3 {
class node;
}
}  // namespace toml

namespace alm::experiment {

/// The shortest text that reads back as the same value (TOML syntax).
std::string value_text(const Value& v);
/// A TOML node as a Value of the wanted type; nullopt if the type does not fit.
std::optional<Value> convert(const toml::node& n, Type t);
/// A learner parameter from TOML: a number, a boolean, a string or an array of numbers, in the
/// syntax of lwpr::Params::set / ssgp::Params::set.
std::optional<std::string> lwpr_text(const toml::node& n);

}  // namespace alm::experiment
