// `alm fit --learner lwpr|ssgp`: train and evaluate either learner on logged data.
#pragma once

#include "lwpr_commands.hpp"

#include <string>

namespace alm::app {

/// `alm lwpr fit` for the named learner: the same options, the same JSON keys (for SSGP,
/// n_rfs holds the basis functions per output and conf_scale is null). Exit code.
int learner_fit(const FitOptions& o, const std::string& learner);

}  // namespace alm::app
