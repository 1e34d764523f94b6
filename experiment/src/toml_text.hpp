// TOML from users goes through here before toml++ sees it. toml++ 3.x (Debian 12) has two
// known traps on bytes a user can type: a table header whose name starts with '#' ("[#", "[[ #")
// fails an assertion (an abort in builds without NDEBUG), and a character in U+00A1..U+0499
// outside a string or comment reaches code it marks unreachable (undefined behaviour; UBSan
// stops there). TOML 1.0 allows characters outside ASCII only in strings and comments, so ALM
// refuses them elsewhere, refuses text that is not UTF-8 or holds control characters (a NUL would
// also cut messages short), refuses nameless table headers, and drops a UTF-8 byte-order mark.
// Everything is reported with the file and line.
#pragma once

#include "alm/experiment/error.hpp"

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace alm::experiment {

/// text without a leading byte-order mark; throws ConfigError("where:line: ...") as above.
std::string_view checked_toml_text(std::string_view text, const std::string& where);

/// The parsed file: read (a directory or a missing file is an error naming it), checked as
/// above, parsed; every error is a ConfigError with the file and line.
toml::table parse_toml_file(const std::string& path);
/// The same for text already read; `path` names it in messages.
toml::table parse_toml_text(std::string_view text, const std::string& path);

}  // namespace alm::experiment
