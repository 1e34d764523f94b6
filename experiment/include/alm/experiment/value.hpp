// alm/experiment/value.hpp — one configuration key's value, as a file or --set gives it.
#pragma once

#include "alm/experiment/spec.hpp"

#include <cstdint>
#include <string>
#include <variant>

namespace alm::experiment {

using Value = std::variant<std::int64_t, double, bool, std::string, NumberList, NumberTable>;

}  // namespace alm::experiment
