// alm/io/excerpt.hpp — a piece of user input fit to quote in an error message: at most `max`
// bytes of it (a 50 MB token must not make a 50 MB message), with control bytes and NUL written
// as \xHH (a NUL would cut the message short where it is printed).
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace alm::io {

inline std::string excerpt(std::string_view s, std::size_t max = 40) {
  std::string out;
  const std::size_t n = s.size() < max ? s.size() : max;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > max) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace alm::io
