// The strategies' constructors (one file each); make_explorer picks among them by name.
#pragma once

#include "alm/explore/explorer.hpp"

namespace alm::explore {

std::unique_ptr<Explorer> make_setpoint_cloud(const CloudParams& p);
std::unique_ptr<Explorer> make_shifting_setpoint(const ShiftParams& p);
std::unique_ptr<Explorer> make_pid_completion(const CompletionParams& p);
std::unique_ptr<Explorer> make_pid_always(const CompletionParams& p);
std::unique_ptr<Explorer> make_random(const RandomParams& p);
std::unique_ptr<Explorer> make_none();

}  // namespace alm::explore
