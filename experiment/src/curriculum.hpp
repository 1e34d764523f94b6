// The curricula's helpers and the built-in curricula by name (the interface:
// alm/experiment/curriculum.hpp). Private to the experiment module.
#pragma once

#include "alm/experiment/curriculum.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/learn/learner.hpp>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

/// The states uncertainty() reads of a movement by default (a waypoint family's full movements).
constexpr std::size_t kUncertaintyStates = 200;

/// How little the model knows a movement's desired states (max_uncertainty's score): the share
/// of up to `states` evenly spaced states with no bound (sigma = inf), and between equal shares
/// the larger mean finite sigma (added as s / (1 + s) / (states + 1), less than one state's share).
double uncertainty(const std::vector<control::TrajectoryPoint>& movement, const learn::Learner& model, std::size_t states = kUncertaintyStates);

/// Up to `points` evenly spaced states of a movement as a learner's inputs (q, qd, qdd per
/// column), each standing for its share of the movement's `samples` (0: as many as it holds).
learn::Samples movement_samples(const std::vector<control::TrajectoryPoint>& movement, std::size_t points, std::size_t samples = 0);

/// The curriculum the specification names, over a family of `dims` numbers.
std::unique_ptr<Curriculum> make_curriculum(const Spec& s, std::size_t dims);

}  // namespace alm::experiment
