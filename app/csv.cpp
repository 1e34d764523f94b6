#include "csv.hpp"

#include <alm/io/excerpt.hpp>

#include <charconv>
#include <fstream>
#include <stdexcept>

namespace alm::app {

Table read_csv(const std::string& path, int cols) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (missing or unreadable)");
  Table t;
  t.cols = cols;
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    if (line_no == 1 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 byte-order mark
    if (!text.empty() && text.back() == '\r') text.pop_back();
    std::size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    int count = 0;
    const char* p = text.c_str();
    const char* end = p + text.size();
    while (true) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      const char* stop = p;
      while (stop < end && *stop != ',') ++stop;
      const char* tok_end = stop;
      while (tok_end > p && (tok_end[-1] == ' ' || tok_end[-1] == '\t')) --tok_end;
      double v = 0;
      auto r = std::from_chars(p, tok_end, v);
      if (p == tok_end || r.ec != std::errc() || r.ptr != tok_end) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": column " + std::to_string(count + 1) + " is not a number ('" +
                                 io::excerpt(std::string_view(p, static_cast<std::size_t>(tok_end - p))) + "')");
      }
      if (count < cols) t.values.push_back(v);
      ++count;
      if (stop >= end) break;
      p = stop + 1;
    }
    if (count != cols) {
      t.values.resize(t.rows() * static_cast<std::size_t>(cols));
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(cols) +
                               " columns (inputs then outputs), found " + std::to_string(count));
    }
    t.line.push_back(line_no);
  }
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return t;
}

std::string to_csv(const std::vector<std::vector<double>>& rows) {
  std::string out;
  char buf[32];
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i) out += ',';
      auto res = std::to_chars(buf, buf + sizeof buf, r[i]);
      out.append(buf, res.ptr);
    }
    out += '\n';
  }
  return out;
}

}  // namespace alm::app
