// What each trial practises (key `curriculum`): a member of the arm's movement family
// (family.hpp), chosen before the trial. The strategies still decide the gains inside the
// movement practised. Private to the experiment module.
//
//   fixed   the configured movement every trial (the thesis's protocol)
//   random  a fresh member, uniformly over the family's ranges
//   cover   members along a low-discrepancy (Halton) sequence over the ranges, shifted by the
//           run's seed: the family covered evenly, trial after trial
//   max_uncertainty
//           of family.candidates members drawn afresh before each trial, the one whose desired
//           states the model knows least: the largest share of states with no bound at all
//           (sigma = inf), then the largest mean sigma over them
#pragma once

#include "alm/experiment/spec.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/learn/learner.hpp>

#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

class Curriculum {
 public:
  virtual ~Curriculum() = default;
  virtual std::string name() const = 0;
  /// Whether it chooses by the model (then choose(), else next()).
  virtual bool adaptive() const { return false; }
  /// The family point trial `trial` (1, 2, ...) practises; empty: the configured movement. An
  /// adaptive curriculum: the next candidate point.
  virtual std::vector<double> next(int trial) = 0;
  /// An adaptive curriculum's choice among candidate movements (their desired states), by the
  /// model as it is: the index of the one to practise.
  virtual std::size_t choose(const std::vector<std::vector<control::TrajectoryPoint>>&, const learn::Learner&) { return 0; }
};

/// How little the model knows a movement's desired states (max_uncertainty's score): the share
/// of up to 200 evenly spaced states with no bound (sigma = inf), and between equal shares the
/// larger mean finite sigma (added as s / (1 + s) / (states + 1), less than one state's share).
double uncertainty(const std::vector<control::TrajectoryPoint>& movement, const learn::Learner& model);

/// The curriculum the specification names, over a family of `dims` numbers.
std::unique_ptr<Curriculum> make_curriculum(const Spec& s, std::size_t dims);

}  // namespace alm::experiment
