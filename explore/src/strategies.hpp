// The strategies' constructors (one file each); make_explorer picks among them by name.
#pragma once

#include "alm/explore/explorer.hpp"

#include <alm/control/pid.hpp>

namespace alm::explore {

/// The PD (a PID without its integral term) of gains kp, kd on every joint of the context.
inline control::Pid pd(const Context& c, double kp, double kd) { return control::Pid(control::PidGains::uniform(c.dof(), kp, 0.0, kd)); }
/// The same with one gain for every joint or one per joint.
inline control::Pid pd(const Context& c, const std::vector<double>& kp, const std::vector<double>& kd) {
  return control::Pid(control::PidGains::pd(c.dof(), kp, kd));
}

std::unique_ptr<Explorer> make_setpoint_cloud(const CloudParams& p);
std::unique_ptr<Explorer> make_shifting_setpoint(const ShiftParams& p);
std::unique_ptr<Explorer> make_pid_completion(const CompletionParams& p);
std::unique_ptr<Explorer> make_pid_always(const CompletionParams& p);
std::unique_ptr<Explorer> make_random(const RandomParams& p);
std::unique_ptr<Explorer> make_none();

}  // namespace alm::explore
