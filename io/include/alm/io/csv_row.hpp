// One row of a run's CSV records (steps.csv) split into its cells, without copying.
#pragma once

#include <string_view>
#include <vector>

namespace alm::io {

/// cells: the row's comma-separated cells, views into `row` (cleared first).
inline void split_row(std::string_view row, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (std::size_t k = 0; k <= row.size(); ++k) {
    if (k == row.size() || row[k] == ',') {
      cells.emplace_back(row.data() + start, k - start);
      start = k + 1;
    }
  }
}

}  // namespace alm::io
