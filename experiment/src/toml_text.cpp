#include "toml_text.hpp"

#include <alm/io/atomic_file.hpp>

namespace alm::experiment {

namespace {

// Length of the UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no surrogates, at most
// U+10FFFF), or 0 if it is not one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  auto cont = [&](std::size_t k) { return k < s.size() && (b(k) & 0xC0) == 0x80; };
  if (c >= 0xC2 && c <= 0xDF) return cont(i + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    if (!cont(i + 1) || !cont(i + 2)) return 0;
    if (c == 0xE0 && b(i + 1) < 0xA0) return 0;   // overlong
    if (c == 0xED && b(i + 1) >= 0xA0) return 0;  // surrogate
    return 3;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    if (!cont(i + 1) || !cont(i + 2) || !cont(i + 3)) return 0;
    if (c == 0xF0 && b(i + 1) < 0x90) return 0;   // overlong
    if (c == 0xF4 && b(i + 1) >= 0x90) return 0;  // beyond U+10FFFF
    return 4;
  }
  return 0;
}

bool key_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '"' || c == '\'';
}

}  // namespace

std::string_view checked_toml_text(std::string_view text, const std::string& where) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  enum class In { code, comment, basic, literal, ml_basic, ml_literal } in = In::code;
  int line = 1;
  bool line_start = true;  // only whitespace so far on this line (outside strings)
  int depth = 0;           // open '[' of array values (a '[' that starts a line outside them is a header)
  auto fail = [&](const std::string& why) -> void { throw ConfigError(where + ":" + std::to_string(line) + ": " + why); };
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const std::size_t len = utf8_length(text, i);
    if (len == 0) fail("the text is not UTF-8 (byte " + std::to_string(static_cast<unsigned char>(c)) + ")");
    // TOML allows no control character but tab, newline and carriage return, anywhere
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7F) fail("a control character (byte " + std::to_string(u) + ")");
    if (c == '\n') {
      ++line;
      if (in == In::comment || in == In::basic || in == In::literal) in = In::code;  // toml++ reports the open string
      line_start = in == In::code;
      ++i;
      continue;
    }
    auto next = [&](std::string_view s) { return text.substr(i, s.size()) == s; };
    switch (in) {
      case In::code:
        if (len > 1) fail("a character outside ASCII outside a string or comment");
        if (c == '#') {
          in = In::comment;
        } else if (next("\"\"\"")) {
          in = In::ml_basic, i += 2;
        } else if (next("'''")) {
          in = In::ml_literal, i += 2;
        } else if (c == '"') {
          in = In::basic;
        } else if (c == '\'') {
          in = In::literal;
        } else if (c == '[' && line_start && depth == 0) {  // a table header: its name must follow
          std::size_t k = i + 1;
          if (k < text.size() && text[k] == '[') ++k;
          while (k < text.size() && (text[k] == ' ' || text[k] == '\t')) ++k;
          if (k >= text.size() || !key_start(text[k])) fail("a table header needs a name");
          i = k - 1;  // on to the name (the header's ']' are not array brackets)
        } else if (c == '[') {
          ++depth;
        } else if (c == ']' && depth > 0) {
          --depth;
        }
        if (c != ' ' && c != '\t' && c != '\r') line_start = false;
        break;
      case In::comment:
        break;
      case In::basic:
        if (c == '\\')
          i += utf8_length(text, std::min(i + 1, text.size() - 1));  // skip what is escaped
        else if (c == '"')
          in = In::code;
        break;
      case In::literal:
        if (c == '\'') in = In::code;
        break;
      case In::ml_basic:
        if (c == '\\' && i + 1 < text.size() && text[i + 1] != '\n')
          i += 1;  // a line-ending backslash keeps its newline
        else if (next("\"\"\""))
          in = In::code, i += 2;
        break;
      case In::ml_literal:
        if (next("'''")) in = In::code, i += 2;
        break;
    }
    i += len;
  }
  return text;
}

toml::table parse_toml_file(const std::string& path) {
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  return parse_toml_text(text, path);
}

toml::table parse_toml_text(std::string_view text, const std::string& path) {
  const std::string_view body = checked_toml_text(text, path);
  try {
    return toml::parse(body, path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

}  // namespace alm::experiment
