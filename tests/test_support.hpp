// Helpers shared by the test programs.
#pragma once

#include <alm/lwpr.hpp>

#include <cstdint>
#include <cstdio>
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

/// An ALM model file's text with its last line's checksum made again (FNV-1a 64 of everything
/// before "end"), so that what a test sees refused is the value it changed, not the checksum.
inline std::string resigned(const std::string& text) {
  const std::string body = text.substr(0, text.rfind("end "));
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : body) h = (h ^ c) * 1099511628211ull;
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(h));
  return body + "end " + sum + "\n";
}

}  // namespace alm::test
