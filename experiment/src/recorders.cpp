#include "recorders.hpp"

#include <alm/learn/nmse.hpp>

#include <cmath>
#include <cstring>
#include <limits>

namespace alm::experiment {

StepsCsvWriter::StepsCsvWriter(const std::string& path, int dof) : log_(path) { log_.append(steps_csv::header(dof)); }

void StepsCsvWriter::record(const StepRecord& r) {
  row_.clear();
  steps_csv::append_row(r, row_);
  log_.append(row_);
}

void Scorer::record(const StepRecord& r) {
  const auto n = r.tau.size();
  for (auto m : {explore::Mode::initial, explore::Mode::controlled, explore::Mode::exploring})
    if (std::strcmp(r.mode, explore::mode_name(m)) == 0) ++counts_[static_cast<int>(m)];
  high_gain_ += r.high_gain;
  if (peak_torque_.size() != n) peak_torque_ = Eigen::VectorXd::Zero(n);
  peak_torque_ = peak_torque_.cwiseMax(r.tau.cwiseAbs());
  if (!r.trusted) return;
  ++calib_.steps;
  bool over = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double err = std::abs(r.tau_true[i] - r.tau_predicted[i]);
    ++calib_.pairs;
    calib_.within_1sigma += err <= r.conf[i];
    calib_.within_2sigma += err <= 2.0 * r.conf[i];
    over |= err > rule_->theta;
  }
  calib_.over_theta += over;
}

Visited score_visited(const std::string& steps_csv, const sim::Plant& plant, const learn::Learner& model) {
  StepsReader in(steps_csv);
  const int n = in.dof();
  learn::Nmse all, controlled;
  long exploring = 0, in_region = 0;
  StepRecord r;
  Eigen::VectorXd x(3 * n);
  while (in.next(r)) {
    x << r.q, r.qd, r.qdd_observed;
    const Eigen::VectorXd truth = plant.inverse_dynamics(r.q, r.qd, r.qdd_observed), pred = model.predict(x).y;
    all.add(truth, pred);
    if (std::strcmp(r.mode, "controlled") == 0) controlled.add(truth, pred);
    if (std::strcmp(r.mode, "exploring") == 0) {
      ++exploring;
      in_region += r.q[0] >= -1.0 && r.q[0] <= 3.0;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {all.value(), controlled.value(), exploring ? static_cast<double>(in_region) / static_cast<double>(exploring) : nan};
}

}  // namespace alm::experiment
