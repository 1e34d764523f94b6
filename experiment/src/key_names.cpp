// The names of unknown keys: what a configuration file or --set misspelt, named with the keys
// of its table, the nearest spelling where one is a slip of the keyboard away, or, for a table
// that does not exist, the nearest table that does (keys.hpp).
#include "keys.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace alm::experiment {

namespace {

// Optimal string alignment distance (Levenshtein with transpositions of neighbours), for the
// nearest known spelling of a mistyped key or table.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string table_of(const std::string& name) {
  const auto dot = name.find('.');
  return dot == std::string::npos ? "" : name.substr(0, dot);
}

}  // namespace

std::string nearest(const std::string& name, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::min<std::size_t>(3, std::max<std::size_t>(1, name.size() / 3)) + 1;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(name, n);
    if (d < best_d) best_d = d, best = n;
  }
  return best;
}

std::string known_near(const std::string& name) {
  const std::string table = table_of(name);
  std::string out;
  for (const auto& k : keys())
    if (table_of(k.name) == table) out += (out.empty() ? "" : ", ") + k.name;
  return out;
}

std::string unknown_key(const std::string& name, const std::vector<std::pair<std::string, std::string>>& other_tables) {
  const std::string table = table_of(name);
  std::vector<std::string> tables, here;
  for (const auto& k : keys()) {
    const std::string t = table_of(k.name);
    if (!t.empty() && std::find(tables.begin(), tables.end(), t) == tables.end()) tables.push_back(t);
    if (t == table) here.push_back(k.name);
  }
  for (const auto& [t, listed] : other_tables) tables.push_back(t);
  if (!table.empty() && here.empty()) {
    // a table no key lives in: name it, and the nearest one that exists
    std::string m = "unknown key '" + name + "': there is no table [" + table + "]";
    const std::string near = nearest(table, tables);
    for (const auto& [t, listed] : other_tables)
      if (t == near) return m + " (did you mean [" + near + "]? its keys: " + listed + ")";
    if (!near.empty()) return m + " (did you mean [" + near + "]? its keys: " + known_near(near + ".x") + ")";
    std::string all;
    for (const auto& t : tables) all += (all.empty() ? "" : ", ") + ("[" + t + "]");
    return m + " (the tables: " + all + ")";
  }
  std::string m = "unknown key '" + name + "'";
  const std::string near = nearest(name, here);
  if (!near.empty()) m += " (did you mean '" + near + "'?)";
  return m + " (known here: " + known_near(name) + ")";
}

}  // namespace alm::experiment
