#include "alm/learn/async_learner.hpp"

#include <stdexcept>

namespace alm::learn {

AsyncLearner::AsyncLearner(std::unique_ptr<Learner> model, Options options)
    : options_(options), n_in_(model ? model->n_in() : 0), n_out_(model ? model->n_out() : 0), width_(n_in_ + n_out_), model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("async learner: no model");
  if (options_.capacity < 2 || options_.max_lag < 1 || options_.max_lag > options_.capacity || options_.publish_every < 1 ||
      !(options_.min_interval >= 0))
    throw std::invalid_argument("async learner: capacity >= 2, 1 <= max_lag <= capacity, publish_every >= 1, min_interval >= 0");
  ring_.assign(options_.capacity * static_cast<std::size_t>(width_), 0.0);
  for (auto& s : slots_) s = model_->clone();
  thread_ = std::thread([this] { run(); });
}

AsyncLearner::~AsyncLearner() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

const Learner& AsyncLearner::model() {
  if (!warming_ && (middle_.load(std::memory_order_acquire) & kNew)) front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kNew;
  return *slots_[front_];
}

bool AsyncLearner::warm_next(std::span<const double> near) {
  warming_ = true;
  if (!(middle_.load(std::memory_order_acquire) & kNew)) return false;
  front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kNew;
  if (static_cast<int>(near.size()) == n_in_)
    slots_[front_]->warm_near(near);
  else
    slots_[front_]->warm();
  return true;
}

bool AsyncLearner::push(std::span<const double> x, std::span<const double> y) {
  if (x.size() != static_cast<std::size_t>(n_in_) || y.size() != static_cast<std::size_t>(n_out_)) return false;
  const std::size_t h = head_.load(std::memory_order_relaxed), t = tail_.load(std::memory_order_acquire);
  if (h - t >= options_.capacity) {
    dropped_full_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  double* slot = ring_.data() + (h % options_.capacity) * static_cast<std::size_t>(width_);
  for (int i = 0; i < n_in_; ++i) slot[i] = x[static_cast<std::size_t>(i)];
  for (int i = 0; i < n_out_; ++i) slot[n_in_ + i] = y[static_cast<std::size_t>(i)];
  head_.store(h + 1, std::memory_order_release);
  pushed_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

AsyncLearner::Counts AsyncLearner::counts() const {
  Counts c;
  c.pushed = pushed_.load();
  c.dropped_full = dropped_full_.load();
  c.dropped_lag = dropped_lag_.load();
  c.applied = applied_.load();
  c.rejected = rejected_.load();
  c.published = published_.load();
  return c;
}

void AsyncLearner::publish() {
  model_->copy_into(slots_[back_]);  // the copy happens on this thread, into the slot's own memory
  back_ = middle_.exchange(back_ | kNew, std::memory_order_acq_rel) & ~kNew;
  published_.fetch_add(1, std::memory_order_relaxed);
}

void AsyncLearner::drain() {
  const long ticket = drained_request_.fetch_add(1) + 1;
  while (drained_done_.load(std::memory_order_acquire) < ticket) std::this_thread::sleep_for(std::chrono::microseconds(200));
}

void AsyncLearner::run() {
  using Clock = std::chrono::steady_clock;
  Eigen::VectorXd x(n_in_), y(n_out_);
  long since_publish = 0;
  auto last_publish = Clock::now();
  const auto interval = std::chrono::duration<double>(options_.min_interval);
  while (!stop_.load(std::memory_order_acquire)) {
    std::size_t t = tail_.load(std::memory_order_relaxed);
    const std::size_t h = head_.load(std::memory_order_acquire);
    if (h - t > options_.max_lag) {  // too far behind: the oldest go
      const std::size_t skip = h - t - options_.max_lag;
      dropped_lag_.fetch_add(static_cast<long>(skip), std::memory_order_relaxed);
      t += skip;
      tail_.store(t, std::memory_order_release);
    }
    if (h != t) {
      const double* slot = ring_.data() + (t % options_.capacity) * static_cast<std::size_t>(width_);
      for (int i = 0; i < n_in_; ++i) x[i] = slot[i];
      for (int i = 0; i < n_out_; ++i) y[i] = slot[n_in_ + i];
      tail_.store(t + 1, std::memory_order_release);  // the slot is free again
      try {
        model_->update(x, y);
        applied_.fetch_add(1, std::memory_order_relaxed);
        ++since_publish;
      } catch (const std::exception&) {
        rejected_.fetch_add(1, std::memory_order_relaxed);
      }
      if (since_publish >= options_.publish_every && Clock::now() - last_publish >= interval) {
        publish();
        since_publish = 0;
        last_publish = Clock::now();
      }
      continue;
    }
    // nothing to learn: publish what is unpublished (when it is time, or asked to by drain()),
    // answer drain(), rest a little
    const bool asked_to_drain = drained_done_.load(std::memory_order_relaxed) < drained_request_.load(std::memory_order_acquire);
    if (since_publish > 0 && (asked_to_drain || Clock::now() - last_publish >= interval)) {
      publish();
      since_publish = 0;
      last_publish = Clock::now();
    }
    const long asked = drained_request_.load(std::memory_order_acquire);
    if (drained_done_.load(std::memory_order_relaxed) < asked) {
      // the samples pushed before the request are visible now: learn them first
      if (head_.load(std::memory_order_acquire) != tail_.load(std::memory_order_relaxed)) continue;
      drained_done_.store(asked, std::memory_order_release);
      continue;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

}  // namespace alm::learn
