// Helpers shared by the test programs.
#pragma once

#include <alm/lwpr.hpp>

#include <functional>
#include <string>

namespace alm::test {

/// The message of the error of type E that f throws, or "(no error)".
template <class E = alm::lwpr::Error>
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace alm::test
