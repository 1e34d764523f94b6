#include "run_thread.hpp"

#include <alm/explore/explorer.hpp>

#include <algorithm>

namespace alm::viewer {

std::unique_ptr<RunThread> launch_run(experiment::Config config, std::string out_dir, double speed, bool density, double after, bool want_shot,
                                      bool replace) {
  auto r = std::make_unique<RunThread>();
  r->config = std::move(config);
  r->out_dir = std::move(out_dir);
  r->s.speed = speed;
  r->s.theta = static_cast<float>(r->config.spec().trust.theta);
  {  // the strategy the run starts with (-1: one that cannot be switched to later)
    const auto& names = explore::switchable_strategies(experiment::task_kind(r->config));
    const auto it = std::find(names.begin(), names.end(), r->config.spec().strategy);
    r->s.strategy = it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }
  r->s.density = density;
  r->options.out_dir = r->out_dir;
  r->options.replace = replace;
  r->options.stop = &r->s.stop;
  r->start = Clock::now();
  RunThread* self = r.get();
  r->options.on_step = [self, after, want_shot](const experiment::StepRecord& rec) { observe(self->s, rec, after, want_shot, self->start); };
  r->options.on_choice = [self](const experiment::FamilyChoice& c) { observe_choice(self->s, c); };
  r->options.between_trials = [self](int) {
    std::lock_guard lock(self->s.m);
    auto p = std::move(self->s.pending);
    self->s.pending.clear();
    return p;
  };
  start_thread(*r, [self] { return experiment::run(self->config, self->options).complete; });
  return r;
}

void start_thread(RunThread& r, std::function<bool()> work) {
  RunThread* self = &r;
  r.thread = std::thread([self, work = std::move(work)] {
    try {
      const bool complete = work();
      std::lock_guard lock(self->s.m);
      self->s.complete = complete;
    } catch (const std::exception& e) {
      std::lock_guard lock(self->s.m);
      self->s.error = e.what();
    }
    std::lock_guard lock(self->s.m);
    self->s.finished = true;
    self->s.cv.notify_all();
  });
}

void finish_run(RunThread& r, bool interrupt) {
  {
    std::lock_guard lock(r.s.m);
    if (interrupt && !r.s.finished) r.s.stop = true;
    r.s.shot_done = true;
    r.s.paused = false;
    r.s.speed = 0;  // finish as fast as possible
    r.s.cv.notify_all();
  }
  if (r.thread.joinable()) r.thread.join();
}

}  // namespace alm::viewer
