// alm/learn/async_learner.hpp — learning that never blocks control.
//
// A 1 kHz torque loop cannot wait for a model update. Here the control thread predicts from a
// published snapshot of the model and hands each sample over; a learner thread updates its own
// copy and publishes a new snapshot from time to time.
//
// * Samples go through a bounded single-producer single-consumer ring. push() never blocks,
//   locks or allocates: when the ring is full the sample is dropped (counted as dropped_full).
//   The learner thread keeps what it learns recent: when it falls more than max_lag samples
//   behind it skips the oldest (counted as dropped_lag), a subsampling of the stream.
// * Publication is a triple buffer (three snapshots: one the reader holds, one the writer
//   fills, one in the middle, exchanged through one atomic index). The reader's model() and
//   the writer's publication are each a single atomic exchange, so both are wait-free, and the
//   snapshot the reader predicts from never changes under it. A double buffer would make the
//   writer wait for the reader to let go of the old snapshot; a seqlock would make the reader
//   copy the model or retry; read-copy-update needs a grace period to free old snapshots. The
//   price: a snapshot is a full copy of the model, made on the learner thread, so publication
//   is rate-limited (publish_every updates and min_interval seconds between two).
//
// In the default synchronous mode ALM does not use this class and every sample is learned at
// once, so that results are reproducible; with it, what is learned when depends on the threads'
// timing.
#pragma once

#include "alm/learn/learner.hpp"

#include <atomic>
#include <chrono>
#include <memory>
#include <span>
#include <thread>
#include <vector>

namespace alm::learn {

class AsyncLearner {
 public:
  struct Options {
    std::size_t capacity = 4096;  ///< samples the ring holds
    std::size_t max_lag = 1000;   ///< the learner skips the oldest samples beyond this backlog
    long publish_every = 20;      ///< updates between two publications (at most)
    double min_interval = 0.005;  ///< and at least this many seconds between two
  };
  struct Counts {
    long pushed = 0;        ///< samples handed over
    long dropped_full = 0;  ///< refused by push() (ring full)
    long dropped_lag = 0;   ///< skipped by the learner (too far behind)
    long applied = 0;       ///< learned
    long rejected = 0;      ///< refused by the learner (non-finite values)
    long published = 0;     ///< snapshots published
  };

  /// Takes the model to start from (its first snapshot is published at once) and starts the
  /// learner thread. Throws std::invalid_argument for bad options.
  AsyncLearner(std::unique_ptr<Learner> model, Options options);
  AsyncLearner(std::unique_ptr<Learner> model) : AsyncLearner(std::move(model), Options{}) {}
  ~AsyncLearner();  ///< stops the learner thread (samples not yet learned are not)
  AsyncLearner(const AsyncLearner&) = delete;
  AsyncLearner& operator=(const AsyncLearner&) = delete;

  // The control thread (one at a time).
  /// The latest published snapshot; valid until the next call of model() or warm_next() on this
  /// thread. Once warm_next() has been called, model() takes no new snapshot itself: it serves
  /// the one warm_next() last took.
  const Learner& model();
  /// For the control thread's slack (after a tick's work, before the next): takes the latest
  /// published snapshot, if there is a newer one, and reads it once (Learner::warm), so that
  /// model() then serves it with its numbers in this thread's caches instead of the learner
  /// thread's: the first prediction from it costs about what the next ones do. Returns whether it
  /// took one. Wait-free like model(); the read costs O(the snapshot's size). With `near` (N
  /// numbers: where the loop last predicted, so near where it predicts next) it reads instead what
  /// a prediction there reads (Learner::warm_near): one prediction's cost, and the next
  /// prediction's numbers are the ones in this thread's caches (lwpr_bench's and ssgp_bench's
  /// predict_after_snapshot). A `near` of another size than N is taken as none.
  bool warm_next(std::span<const double> near = {});
  /// Hands one sample (x: n_in, y: n_out) to the learner; false if it was dropped.
  bool push(std::span<const double> x, std::span<const double> y);

  /// Statistics (any thread; each count is exact, their sum a moment's picture).
  Counts counts() const;
  /// Blocks until every pushed sample is learned or dropped, then publishes (not for the
  /// control loop: for the end of a run).
  void drain();
  /// The learner thread's own model; only after drain(), before the next push().
  const Learner& learned() const { return *model_; }

 private:
  void run();
  void publish();

  const Options options_;
  const int n_in_, n_out_, width_;
  std::unique_ptr<Learner> model_;  // the learner thread's
  // the ring
  std::vector<double> ring_;
  std::atomic<std::size_t> head_{0}, tail_{0};
  // the triple buffer: slots_[front_] is the reader's, slots_[back_] the writer's
  std::unique_ptr<Learner> slots_[3];
  int front_ = 0, back_ = 1;
  std::atomic<int> middle_{2};
  bool warming_ = false;  // warm_next() was called: model() leaves the exchange to it
  static constexpr int kNew = 4;
  // counts written by one thread each
  std::atomic<long> pushed_{0}, dropped_full_{0}, dropped_lag_{0}, applied_{0}, rejected_{0}, published_{0};
  std::atomic<bool> stop_{false};
  std::atomic<long> drained_request_{0}, drained_done_{0};
  std::thread thread_;
};

}  // namespace alm::learn
