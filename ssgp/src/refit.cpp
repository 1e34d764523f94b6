// Fits beside the updates (Params::refit_lag): a fit of the samples kept when it fell due runs on
// the model's worker thread, then learns, one by one and in order, the samples that arrive meanwhile;
// the model swaps it in at a fixed sample, so that what the model is after any sample depends on
// the samples only, never on the threads' timing.
//
// The worker reads the kept samples through pointers into the model's buffers, which were
// reserved for every sample up to the swap before it started: the updates append behind what it
// reads and never move what it has. `available` says how many it may read.
#include "state.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace alm::ssgp::detail {

struct RefitJob {
  State next;             ///< the new fit: standardisation, hyper-parameters, frequencies, R and u
  Samples kept{};         ///< the model's buffers (x and y; n unused)
  std::int64_t fit_n = 0;  ///< fit on the first fit_n
  std::int64_t end = 0;    ///< and learn those up to end (exclusive): the swap's sample
  std::int64_t available = 0;  ///< kept samples the worker may read (guarded by m)
  bool stop = false;           ///< the model is going: stop learning (guarded by m)
  bool done = false;           ///< the worker is through with it (guarded by m)
  std::mutex m;
  std::condition_variable cv;
  std::exception_ptr error;

  void run() {
    try {
      fit_and_rebuild(next, {kept.x, kept.y, static_cast<std::size_t>(fit_n)});
      for (std::int64_t k = fit_n; k < end; ++k) {
        {
          std::unique_lock lock(m);
          cv.wait(lock, [&] { return stop || available > k; });
          if (stop) break;
        }
        learn(next, kept.x[k], kept.y[k], false, nullptr);  // refused ones were counted when they came
      }
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard lock(m);
      done = true;
    }
    cv.notify_all();
  }
  void wait_done() {
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return done; });
  }
};

RefitSlot::~RefitSlot() {
  reset();
  if (worker_.joinable()) {
    {
      std::lock_guard lock(m_);
      quit_ = true;
    }
    cv_.notify_one();
    worker_.join();
  }
}

void RefitSlot::post(std::function<void()> task) {
  {
    std::lock_guard lock(m_);
    tasks_.push_back(std::move(task));
  }
  cv_.notify_one();
  start();
}

void RefitSlot::start() {
  if (!worker_.joinable()) {
    worker_ = std::thread([this] {
      for (;;) {
        std::function<void()> t;
        {
          std::unique_lock lock(m_);
          cv_.wait(lock, [&] { return quit_ || !tasks_.empty(); });
          if (tasks_.empty()) return;  // quit, with nothing left to do
          t = std::move(tasks_.front());
          tasks_.pop_front();
        }
        t();
      }
    });
  }
}

void RefitSlot::reset() {
  spare.reset();
  if (!job) return;
  {
    std::lock_guard lock(job->m);
    job->stop = true;
  }
  job->cv.notify_all();
  job->wait_done();
  job.reset();
}

// A fit that fell due at `due` is pending after due, ..., due + lag updates (it comes in at the
// start of the next one); with no lag it is made inside the update that makes it due.
Schedule schedule_at(const Params& p, std::int64_t kept, bool started) {
  const std::int64_t lag = p.refit_lag;
  if (!started) return {lag > 0 && kept >= p.init_samples ? p.init_samples : 0, 0};
  // the start fell due at init_samples and came in lag samples later
  std::int64_t due = next_refit(p, p.init_samples + lag);
  while (due > 0) {
    if (kept < due) return {0, due};
    if (lag > 0 && kept <= due + lag) return {due, 0};
    due = next_refit(p, due + lag);
  }
  return {0, 0};
}

void launch_refit(State& s) {
  if (!s.started) reserve_kept(s);  // once, for every fit to come
  const auto last = static_cast<std::size_t>(s.fit_at + s.params.refit_lag);
  s.buffer_x.reserve(last);  // (a copy, or a model read from a file)
  s.buffer_y.reserve(last);
  // The posterior the last swap replaced is this fit's memory: the same sizes, so the fit writes
  // into it and nothing is freed (or unmapped: a stall for every thread of the process) here.
  auto job = std::make_shared<RefitJob>();
  if (s.refit.spare) job->next = std::move(*s.refit.spare);
  s.refit.spare.reset();
  job->next.params = s.params;
  job->next.kappa = s.kappa;
  job->kept = {s.buffer_x.data(), s.buffer_y.data(), 0};
  job->fit_n = s.fit_at;
  job->end = static_cast<std::int64_t>(last);
  job->available = static_cast<std::int64_t>(s.buffer_x.size());
  RefitJob* j = job.get();
  s.refit.job = std::move(job);
  s.refit.post([j] { j->run(); });  // the slot keeps the job until the worker is through with it
}

void publish_kept(State& s) {
  RefitJob* j = s.refit.job.get();
  if (!j) return;
  {
    std::lock_guard lock(j->m);
    j->available = static_cast<std::int64_t>(s.buffer_x.size());
  }
  j->cv.notify_one();
}

void finish_refit(State& s) {
  if (!s.refit.job) launch_refit(s);  // a copy, or a model read from a file: made here
  RefitJob& j = *s.refit.job;
  j.wait_done();
  if (j.error) {
    const std::exception_ptr e = j.error;
    s.refit.job.reset();
    std::rethrow_exception(e);
  }
  State& t = j.next;
  // exchanged, not moved: the old posterior's memory goes to the next fit (launch_refit)
  std::swap(s.scales, t.scales);
  s.sf = t.sf;
  s.sn = t.sn;
  s.mean_y.swap(t.mean_y);
  s.std_y.swap(t.std_y);
  s.omega.swap(t.omega);
  std::swap(s.R, t.R);
  s.u.swap(t.u);
  s.started = true;
  s.refit.spare = std::make_shared<State>(std::move(t));
  s.refit.job.reset();
  s.fit_at = 0;
  s.next_refit = next_refit(s.params, static_cast<std::int64_t>(s.buffer_x.size()));
  if (s.next_refit == 0) {
    // no fit after this one: its memory and the kept samples go, on a thread of their own (tens
    // of thousands of frees)
    // the kept samples are freed a few at a time by the updates to come (free_some_kept): tens of
    // thousands of frees at once, here or on another thread contending for the allocator, stall
    // an update for milliseconds; the spare stays until the model goes (unmapping it would too)
    s.freeing_x = std::move(s.buffer_x);
    s.freeing_y = std::move(s.buffer_y);
    release_kept(s);
  }
}

void free_some_kept(State& s) {
  constexpr std::size_t kPerUpdate = 64;
  for (std::size_t k = 0; k < kPerUpdate && !s.freeing_x.empty(); ++k) {
    s.freeing_x.pop_back();
    s.freeing_y.pop_back();
  }
  if (s.freeing_x.empty() && s.freeing_x.capacity() > 0) {
    std::vector<Eigen::VectorXd>().swap(s.freeing_x);
    std::vector<Eigen::VectorXd>().swap(s.freeing_y);
  }
}

void reserve_kept(State& s) {
  if (s.params.refit_lag <= 0) return;
  std::int64_t last = s.params.init_samples, due = next_refit(s.params, s.params.init_samples + s.params.refit_lag);
  while (due > 0) {
    last = due;
    due = next_refit(s.params, due + s.params.refit_lag);
  }
  // (at most a million: beyond, each fit's launch reserves what it needs)
  const auto n = static_cast<std::size_t>(std::min<std::int64_t>(last + s.params.refit_lag, std::int64_t{1} << 20));
  s.buffer_x.reserve(n);
  s.buffer_y.reserve(n);
}

}  // namespace alm::ssgp::detail
