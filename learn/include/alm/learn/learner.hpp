// alm/learn/learner.hpp — what the experiment, the viewer and the command line ask of a learner.
//
// A learner maps an input x (N) to an output y (M) and gives, with every prediction, a bound:
// one standard deviation of the prediction's error per output (eq. 4.4's role), +inf where it
// knows nothing. It learns one sample at a time, in order.
//
// Contract (as alm/lwpr.hpp's): the const calls may run on several threads at once; update,
// and nothing else at the same time, needs exclusive access.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace alm::learn {

struct Prediction {
  Eigen::VectorXd y;     ///< (M)
  Eigen::VectorXd conf;  ///< (M) one sigma of the prediction's error; +inf where nothing is known
};

struct Diagnostics {
  long rejected_updates = 0;  ///< updates undone because they would have left a non-finite state
};

/// Samples a learner might be given: one per column of x (N rows), each standing for `weight`
/// samples (a movement sampled sparsely stands for all of its samples).
struct Samples {
  Eigen::MatrixXd x;
  double weight = 1.0;
};

/// What learning a batch of samples would tell about a set of reference points (their outputs
/// unknown): the quantity an information-driven curriculum maximises.
struct InformationGain {
  /// (reference point, output) pairs with no bound now (sigma = inf) that the samples would give one
  double newly_bounded = 0;
  /// the predictive variance they would remove at the other pairs, summed, in squared output units
  double variance_reduction = 0;
  /// the same with each pair's reduction weighted by its variance now over the mean variance of
  /// the bounded pairs (of its output): the least-known pairs count most
  double weighted_reduction = 0;
  /// Ordered by newly_bounded, then variance_reduction.
  bool operator<(const InformationGain& o) const {
    return newly_bounded < o.newly_bounded || (newly_bounded == o.newly_bounded && variance_reduction < o.variance_reduction);
  }
};

class Learner {
 public:
  virtual ~Learner() = default;

  /// The learner's name as configurations spell it ("lwpr").
  virtual std::string kind() const = 0;
  virtual int n_in() const = 0;
  virtual int n_out() const = 0;

  /// Learns (x (N), y (M)); returns the prediction for x made just before. Throws on wrong
  /// sizes or non-finite values, leaving the learner unchanged.
  virtual Eigen::VectorXd update(const Eigen::VectorXd& x, const Eigen::VectorXd& y) = 0;
  /// The prediction for x (N) with its bound.
  virtual Prediction predict(const Eigen::VectorXd& x) const = 0;
  /// The same into y (M) and conf (M), for a control loop: a learner that can overrides it so
  /// that it does not allocate (LWPR's never does for N <= 2048).
  virtual void predict(std::span<const double> x, std::span<double> y, std::span<double> conf) const;

  /// How new x (N) is to the model, per output (M), in [0, 1]: near 0 where its samples have
  /// pinned the prediction down, near 1 where they say nothing about it (SSGP: the weights' share
  /// of the predictive variance; LWPR: the share of x its fields' projections leave unexplained).
  /// What a bound calibrated on data new to the model sorts its errors by (novelty_scale.hpp).
  /// The default, for a learner without such a measure: 0 everywhere. Throws on wrong sizes.
  virtual void novelty(std::span<const double> x, std::span<double> out) const;

  /// How big the model has grown, per output (LWPR: receptive fields), and the unit's name.
  virtual std::vector<int> size() const = 0;
  /// The sum of size() over the outputs, without allocating.
  virtual int total_size() const = 0;
  virtual std::string size_unit() const = 0;
  virtual Diagnostics diagnostics() const = 0;

  /// Writes the model to `path` (crash-safe); `format` is "" for the learner's own format or a
  /// name from formats(). Throws on failure.
  virtual void save(const std::string& path, const std::string& format = "") const = 0;
  /// The file formats save() writes, the learner's own first: {name, file extension}.
  virtual std::vector<std::pair<std::string, std::string>> formats() const = 0;

  /// An independent copy (a snapshot for another thread).
  virtual std::unique_ptr<Learner> clone() const = 0;
  /// Makes `into` what clone() would return, reusing the storage of the learner it already
  /// holds where that is of the same kind (a snapshot refreshed again and again: no allocation,
  /// no first touch of every page). The default clones.
  virtual void copy_into(std::unique_ptr<Learner>& into) const { into = clone(); }
  /// Makes `into` a learner that predicts as this one does, bit for bit (predict, the bound,
  /// novelty), and may refuse to learn or be saved (a copy to score new samples against). The
  /// default: copy_into.
  virtual void copy_for_prediction_into(std::unique_ptr<Learner>& into) const { copy_into(into); }
  /// Reads, once, what a prediction may read, so that a model made on another thread is in this
  /// thread's caches before its first prediction (AsyncLearner::warm_next). Changes nothing.
  virtual void warm() const {}
  /// Reads what a prediction near x (N) reads, by predicting at x (its result dropped): for a
  /// control thread that knows where it will query next (its last state, a tick ago). A
  /// prediction near x then finds its fields (LWPR) or its features (SSGP) in this thread's
  /// caches, at the cost of one prediction instead of warm()'s read of the whole model. Changes
  /// nothing; a wrong size or a non-finite x reads nothing.
  void warm_near(std::span<const double> x) const;

  /// The caller starts another movement (a trial): a learner that scores itself on data new to
  /// it may take its copy here (NoveltyScaled with segment 0). The default: nothing.
  virtual void new_movement() {}

  /// For each candidate batch, what learning it (alone, from the model as it is) would tell
  /// about `reference` (one point per column). Each learner says how exactly (SSGP: exact for
  /// its Bayesian linear regression; LWPR: an approximation from the fields the batch reaches).
  /// Throws std::invalid_argument on a wrong number of rows.
  virtual std::vector<InformationGain> information_gain(const std::vector<Samples>& candidates, const Eigen::MatrixXd& reference) const = 0;
};

/// The learners a configuration may name.
const std::vector<std::string>& learner_kinds();

/// The file extension of every model format a learner writes (LWPR: alm, xml; SSGP: ssgp), in the
/// order a run directory is searched for its final model.
const std::vector<std::string>& model_extensions();

/// Reads a model file of any learner (detected from its content), with its novelty scale where
/// a `<path>.novelty` lies beside it (novelty_scale.hpp). Throws std::runtime_error naming the
/// file.
std::unique_ptr<Learner> load(const std::string& path);

}  // namespace alm::learn
