// alm/experiment/family_choices.hpp — family_choices.csv, the record of an adaptive curriculum's
// choices: one row per candidate of every trial,
//   trial, candidate (from 1), chosen (0 or 1), score, u1..ud (the candidate's point in the
//   family's [0, 1]^d)
// (a larger score is preferred; inf: a region never practised). Its writer (the run) and its one
// reader (the replay, Python's alm.load_run) are here together.
#pragma once

#include <alm/control/min_jerk.hpp>

#include <map>
#include <string>
#include <vector>

namespace alm::experiment {

/// What an adaptive curriculum chose among before a trial: each candidate's point, its score
/// (larger: preferred by the curriculum) and, where made, its preview (a few hundred states of its
/// movement); the index of the one practised.
struct FamilyChoice {
  int trial = 0;
  std::vector<std::vector<double>> points;
  std::vector<double> scores;
  std::vector<std::vector<control::TrajectoryPoint>> previews;  ///< empty where the curriculum reads none and no one watches
  std::size_t chosen = 0;
  /// wall time making the chosen one's movement in full (inverse kinematics at every step, the
  /// torque check): what any curriculum pays for the movement it practises, s
  double member_seconds = 0;
};

}  // namespace alm::experiment

namespace alm::experiment::family_choices {

/// Appends one trial's choice to `csv` (the header first when `csv` is empty); numbers in their
/// shortest exact form. A choice without candidates adds nothing.
void append(std::string& csv, const FamilyChoice& choice);

/// Each trial's choice from a run directory's family_choices.csv (no previews; chosen: the index
/// of the row marked 1); a file that is not there gives none. Throws std::runtime_error naming the
/// file, and for a damaged row `family_choices.csv:LINE`, with what is wrong.
std::map<int, FamilyChoice> read(const std::string& run_dir);
/// The same from the file's text; `path` names it in errors.
std::map<int, FamilyChoice> parse(const std::string& text, const std::string& path);

}  // namespace alm::experiment::family_choices
