// Small pieces of the messages the experiment module writes for people (checks, warnings,
// errors). Private to the experiment module.
#pragma once

#include <cstdio>
#include <string>

namespace alm::experiment {

/// "a, b, c": appends one item to a list written out.
inline void add_item(std::string& list, const std::string& item) {
  if (!list.empty()) list += ", ";
  list += item;
}

/// A number for a message: `digits` significant digits (%g).
inline std::string short_number(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace alm::experiment
