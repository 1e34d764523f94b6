// Helpers shared by the test programs.
#pragma once

#include <alm/lwpr.hpp>

#include <functional>
#include <string>

namespace alm::test {

/// The message of the alm::lwpr::Error that f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const alm::lwpr::Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace alm::test
