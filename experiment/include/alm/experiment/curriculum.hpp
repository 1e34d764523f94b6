// alm/experiment/curriculum.hpp — what each trial practises: the interface of curricula, the
// built-in ones (experiment/src/curricula/, one file each) and those written in Python
// (alm.Curriculum, named "python:NAME" in a configuration; the run's caller supplies it).
//
// What each trial practises (key `curriculum`): a member of the arm's movement family
// (family.hpp), chosen before the trial. The strategies still decide the gains inside the
// movement practised.
//
//   fixed     the configured movement every trial (the thesis's protocol)
//   random    a fresh member, uniformly over the family's ranges
//   cover     members along a low-discrepancy (Halton) sequence over the ranges, shifted by the
//             run's seed: the family covered evenly, trial after trial
//   max_uncertainty
//             of family.candidates members drawn afresh before each trial, the one whose desired
//             states the model knows least: the largest share of states with no bound at all
//             (sigma = inf), then the largest mean sigma over them
//   info_gain of the candidates, the one whose samples would most reduce the model's predictive
//             variance summed over a reference sample of the family's states (drawn once per run
//             from its own stream, never the held-out set): learn::Learner::information_gain,
//             exact for SSGP, an approximation for LWPR; states without a bound that it would give
//             one count first
//   info_gain_weighted
//             info_gain with each reference state's reduction weighted by its variance now over
//             the mean variance (InformationGain::weighted_reduction): the least-known states count
//             most, so that the worst-known members are practised, not only the central ones
//   learning_progress
//             explauto's interest model (Oudeyer, Kaplan & Hafner 2007; Baranes & Oudeyer 2013):
//             the family's parameters split into family.regions regions (the nearest of as many
//             Halton anchors); after each trial, the robot's own error on the movement it practised
//             (the nMSE of the model's predictions just before each update, against the torques
//             applied) joins its region's history; a region's interest is how fast that error
//             changed lately (|mean of the older half - mean of the newer half| of its last four;
//             a region seen once: its error, never: first); of the candidates, the one in the most
//             interesting region, or with probability 0.2 a random one
#pragma once

#include "alm/experiment/resolve.hpp"
#include "alm/experiment/spec.hpp"

#include <alm/learn/learner.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

/// A member an adaptive curriculum may choose.
using Candidate = FamilyMember;

/// An adaptive curriculum's choice: the candidate practised, and how strongly it prefers each
/// candidate (larger: preferred; the chosen one's the largest unless it was chosen at random).
struct Choice {
  std::size_t index = 0;
  std::vector<double> scores;
};

/// The first candidate of the largest score (the same choice on every machine).
Choice best_of(std::vector<double> scores);

class Curriculum {
 public:
  virtual ~Curriculum() = default;
  virtual std::string name() const = 0;
  /// Whether it chooses among candidates before each trial (then choose(), else next() alone).
  virtual bool adaptive() const { return false; }
  /// Whether it needs set_reference() (a sample of the family's states) before choosing.
  virtual bool wants_reference() const { return false; }
  /// Whether choose() reads the candidates' movements (else only their points: no movement is
  /// made but the chosen one's).
  virtual bool reads_movements() const { return true; }
  /// The family point trial `trial` (1, 2, ...) practises; empty: the configured movement. An
  /// adaptive curriculum: the next candidate's point.
  virtual std::vector<double> next(int trial) = 0;
  /// An adaptive curriculum's choice among the candidates, by the model as it is.
  virtual Choice choose(const std::vector<Candidate>& candidates, const learn::Learner&) { return {0, std::vector<double>(candidates.size(), 0.0)}; }
  /// After the trial that practised the last choice: the robot's own error on it.
  virtual void practised(double /*error*/) {}
  /// The family's states info_gain scores by (one per column: q, qd, qdd).
  virtual void set_reference(Eigen::MatrixXd) {}
};

/// The seed of the practice stream, from which the built-in random, max_uncertainty and
/// info_gain curricula draw their points (the family's seed and the run's together).
std::uint64_t practice_stream_seed(const Spec& s);

}  // namespace alm::experiment
