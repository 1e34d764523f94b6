// alm/experiment/error.hpp — the error of a configuration that cannot run: its message names the
// key and where it was set (file and line, or --set), or the file and line of a text that is not
// TOML.
#pragma once

#include <stdexcept>

namespace alm::experiment {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace alm::experiment
