// `alm doctor`: a configuration as a run would use it, without running it.
#pragma once

#include <string>
#include <vector>

namespace alm::app {

/// Prints the resolved configuration (every key with its value and where it came from: the
/// default, the file or --set, derived from the model or the movement), what was checked with
/// its margin, and the warnings; writes nothing. Exit code 0; a configuration that cannot work
/// throws (error: naming the key).
int doctor(const std::string& config, const std::vector<std::string>& sets);

}  // namespace alm::app
