// The objects a specification describes: its strategy and its learner's parameters. Private
// to the experiment module.
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/parts.hpp"
#include "alm/experiment/resolve.hpp"

#include <alm/explore/explorer.hpp>
#include <alm/explore/trust.hpp>
#include <alm/learn/learner.hpp>
#include <alm/lwpr.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace alm::experiment {

/// The strategy the configuration names, for the task it names (a Python strategy, "python:NAME":
/// the one `given` makes, which must be called so); throws ConfigError naming the key when the
/// task cannot use it, or for a Python strategy none was given for.
std::unique_ptr<explore::Explorer> make_explorer(const Config& c, const ExplorerFactory& given = {});

/// The learner's parameters for a plant with `dof` joints: inputs (q, qd, qdd), outputs tau.
lwpr::Params learner_params(const Config& c, int dof);

}  // namespace alm::experiment
