// What each trial practises (key `curriculum`): a member of the arm's movement family
// (family.hpp), chosen before the trial. The strategies still decide the gains inside the
// movement practised. Private to the experiment module.
//
//   fixed   the configured movement every trial (the thesis's protocol)
//   random  a fresh member, uniformly over the family's ranges
//   cover   members along a low-discrepancy (Halton) sequence over the ranges, shifted by the
//           run's seed: the family covered evenly, trial after trial
#pragma once

#include "alm/experiment/spec.hpp"

#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

class Curriculum {
 public:
  virtual ~Curriculum() = default;
  virtual std::string name() const = 0;
  /// The family point trial `trial` (1, 2, ...) practises; empty: the configured movement.
  virtual std::vector<double> next(int trial) = 0;
};

/// The curriculum the specification names, over a family of `dims` numbers.
std::unique_ptr<Curriculum> make_curriculum(const Spec& s, std::size_t dims);

}  // namespace alm::experiment
