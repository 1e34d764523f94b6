// alm/experiment/steps_csv.hpp — one control step, and steps.csv, the file of them.
//
// A run records every control step once, as a StepRecord; the run's recorders (the steps.csv
// writer, the scorer, the live view's feed) each take it from there. This file owns steps.csv's
// schema: its writer (header(), append_row()) and its one reader (StepsReader), which every
// program that reads a run's steps uses (the run's final scoring, sweeps, the replay, Python's
// alm.load_run). Columns, for a plant with n joints:
//   step, trial, time,
//   q0..q{n-1}, qd*, qdd_desired*, qdd_observed*, tau*, tau_predicted*, conf*, tau_before*, tau_true*,
//   trusted, mode, setpoint, rfs
// Numbers are written in their shortest form that reads back exactly (std::to_chars); a value
// that does not exist at a step (no prediction, no desired acceleration) is `nan`.
#pragma once

#include <alm/explore/explorer.hpp>
#include <alm/learn/learner.hpp>
#include <alm/sim/plant.hpp>

#include <Eigen/Core>

#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace alm::experiment {

/// One control step as it was recorded (steps.csv's row).
struct StepRecord {
  long step = 0;
  int trial = 0;
  double time = 0;                                                             ///< simulated s
  Eigen::VectorXd q, qd, qdd_desired, qdd_observed, tau, tau_predicted, conf;  ///< (dof); NaN where none
  Eigen::VectorXd tau_before;                                                  ///< (dof) the model's prediction of this sample before learning it
  Eigen::VectorXd tau_true;  ///< (dof) true inverse dynamics where the model was asked (q, qd, qdd_desired); NaN where it was not
  bool trusted = false;      ///< the bound passed the threshold where the model was asked
  const char* mode = "";     ///< initial, controlled, exploring (explore::mode_name)
  int setpoint = -1;
  int rfs = 0;
  // Not in steps.csv: what the run knows while it steps (read back: high_gain false, pointers null).
  bool high_gain = false;                 ///< the step was under the high-gain PID
  const learn::Learner* model = nullptr;  ///< the learner after this step: valid during the call only
  const sim::Plant* plant = nullptr;      ///< the plant after this step: valid during the call only
};

namespace steps_csv {

/// The groups of dof columns, in their order ("q" gives q0, q1, ...).
const std::vector<const char*>& vector_columns();
/// The header line (with its newline) for a plant with `dof` joints.
std::string header(int dof);
/// Appends the record's row (with its newline) to `out`.
void append_row(const StepRecord& r, std::string& out);

}  // namespace steps_csv

/// Reads a run's steps.csv row by row (a long run's file is never held in memory). Throws
/// std::runtime_error naming the file, and for a damaged row `steps.csv:LINE`, with what is wrong.
class StepsReader {
 public:
  /// Opens the file and checks its header.
  explicit StepsReader(std::string path);
  int dof() const { return dof_; }
  const std::vector<std::string>& columns() const { return columns_; }
  /// The next row into `rec` (its vectors sized dof); false after the last.
  bool next(StepRecord& rec);
  /// The line of the row next() returned last (the header is line 1).
  long line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> columns_;
  int dof_ = 0;
  long line_ = 1;
  std::string text_;
  std::vector<std::string_view> cells_;
};

}  // namespace alm::experiment
