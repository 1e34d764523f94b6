// alm/experiment/family_choices.hpp — family_choices.csv, the record of an adaptive curriculum's
// choices: one row per candidate of every trial,
//   trial, candidate (from 1), chosen (0 or 1), score, u1..ud (the candidate's point in the
//   family's [0, 1]^d)
// (a larger score is preferred; inf: a region never practised). Its writer (the run) and its one
// reader (the replay, Python's alm.load_run) are here together.
#pragma once

#include "alm/experiment/resolve.hpp"

#include <map>
#include <string>

namespace alm::experiment::family_choices {

/// Appends one trial's choice to `csv` (the header first when `csv` is empty); numbers in their
/// shortest exact form. A choice without candidates adds nothing.
void append(std::string& csv, const FamilyChoice& choice);

/// Each trial's choice from a run directory's family_choices.csv (no previews; chosen: the index
/// of the row marked 1); a file that is not there gives none. Throws std::runtime_error naming the
/// file, and for a damaged row `family_choices.csv:LINE`, with what is wrong.
std::map<int, FamilyChoice> read(const std::string& run_dir);

}  // namespace alm::experiment::family_choices
