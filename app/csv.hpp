// Numeric CSV tables: no header, '#' comment lines and blank lines skipped, comma-separated.
#pragma once

#include <string>
#include <vector>

namespace alm::app {

struct Table {
  int cols = 0;
  std::vector<double> values;  ///< row-major, rows() x cols
  std::vector<int> line;       ///< source line of each row, for messages
  std::size_t rows() const { return line.size(); }
  const double* row(std::size_t i) const { return values.data() + i * static_cast<std::size_t>(cols); }
};

/// Reads `path`, requiring exactly `cols` numbers per row. Throws std::runtime_error naming the
/// file and line of the first problem (missing file, wrong column count, a value that is not a
/// number). NaN and infinite values are read as such; the learner refuses them.
Table read_csv(const std::string& path, int cols);

/// Writes rows of numbers as CSV with shortest round-trip formatting.
std::string to_csv(const std::vector<std::vector<double>>& rows);

}  // namespace alm::app
