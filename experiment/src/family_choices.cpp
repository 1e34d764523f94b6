#include "alm/experiment/family_choices.hpp"

#include <alm/io/csv_row.hpp>
#include <alm/io/excerpt.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace alm::experiment::family_choices {

namespace {

void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

double number(std::string_view cell) {
  double v = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc() || end != cell.data() + cell.size()) throw std::invalid_argument("'" + io::excerpt(cell) + "' is not a number");
  return v;
}

}  // namespace

void append(std::string& csv, const FamilyChoice& choice) {
  if (choice.points.empty()) return;
  if (csv.empty()) {
    csv = "trial,candidate,chosen,score";
    for (std::size_t i = 1; i <= choice.points.front().size(); ++i) csv.append(",u").append(std::to_string(i));
    csv += "\n";
  }
  for (std::size_t k = 0; k < choice.points.size(); ++k) {
    csv.append(std::to_string(choice.trial)).append(",").append(std::to_string(k + 1)).append(k == choice.chosen ? ",1," : ",0,");
    put(csv, k < choice.scores.size() ? choice.scores[k] : NAN);
    for (double u : choice.points[k]) csv += ",", put(csv, u);
    csv += "\n";
  }
}

std::map<int, FamilyChoice> read(const std::string& run_dir) {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(run_dir) / "family_choices.csv";
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path.string() + ": cannot be read");
  return parse(text.str(), path.string());
}

std::map<int, FamilyChoice> parse(const std::string& text, const std::string& path) {
  std::map<int, FamilyChoice> out;
  std::map<int, int> marked;  // per trial, the candidates marked chosen
  std::istringstream in(text);
  std::string line;
  std::vector<std::string_view> cells;
  std::getline(in, line);  // the header: trial,candidate,chosen,score,u1,...
  io::split_row(line, cells);
  const std::size_t columns = cells.size();
  if (columns < 5 || line.rfind("trial,candidate,chosen,score,u1", 0) != 0)
    throw std::runtime_error(path + ":1: not the header of family_choices.csv (trial,candidate,chosen,score,u1,...)");
  for (long n = 2; std::getline(in, line); ++n) {
    io::split_row(line, cells);
    try {
      if (cells.size() != columns) throw std::invalid_argument(std::to_string(cells.size()) + " cells, the header has " + std::to_string(columns));
      const double trial = number(cells[0]), candidate = number(cells[1]), chosen = number(cells[2]);
      constexpr double kMost = 1e9;  // more trials or candidates than any run has
      if (!(trial >= 1 && trial <= kMost) || trial != std::floor(trial) || !(candidate >= 1 && candidate <= kMost) || candidate != std::floor(candidate) ||
          (chosen != 0 && chosen != 1))
        throw std::invalid_argument("trial and candidate must be whole numbers from 1 (at most 1e9), chosen 0 or 1");
      auto& c = out[static_cast<int>(trial)];
      if (static_cast<std::size_t>(candidate) != c.points.size() + 1)
        throw std::invalid_argument("candidate " + std::to_string(static_cast<long>(candidate)) + " of trial " + std::to_string(static_cast<long>(trial)) +
                                    " follows candidate " + std::to_string(c.points.size()));
      c.trial = static_cast<int>(trial);
      if (chosen == 1) c.chosen = c.points.size();
      c.scores.push_back(number(cells[3]));
      std::vector<double> u;
      for (std::size_t k = 4; k < cells.size(); ++k) {
        u.push_back(number(cells[k]));
        if (!(u.back() >= 0 && u.back() <= 1)) throw std::invalid_argument("a point's coordinate outside [0, 1]");
      }
      c.points.push_back(std::move(u));
      if (chosen == 1 && ++marked[c.trial] > 1) throw std::invalid_argument("a second candidate of trial " + std::to_string(c.trial) + " marked chosen");
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": not a row of family_choices.csv (" + e.what() + ")");
    }
  }
  for (const auto& [trial, c] : out)
    if (!marked.count(trial)) throw std::runtime_error(path + ": trial " + std::to_string(trial) + " has no candidate marked chosen");
  return out;
}

}  // namespace alm::experiment::family_choices
