#include "replay.hpp"

#include <alm/experiment/family_choices.hpp>
#include <alm/experiment/steps_csv.hpp>
#include <alm/learn/learner.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

namespace alm::viewer {

namespace fs = std::filesystem;

namespace {

// The run's final model: what the model panels show during a replay.
std::unique_ptr<learn::Learner> final_model(const std::string& run_dir) {
  if (const std::string f = experiment::model_file(run_dir); !f.empty()) return learn::load(f);
  std::string names;
  for (const auto& ext : learn::model_extensions()) names += (names.empty() ? "model." : ", model.") + ext;
  throw std::runtime_error(run_dir + ": no final model (" + names + ") to replay with");
}

void replay(RunThread& r, const learn::Learner& model, double after, bool want_shot, std::map<int, experiment::FamilyChoice> choices,
            const Preview& preview) {
  experiment::StepsReader in((fs::path(r.out_dir) / "steps.csv").string());
  experiment::StepRecord rec;
  int trial = -1;
  while (!r.s.stop.load() && in.next(rec)) {
    if (rec.trial != trial) {  // a trial begins: the choice that chose its movement
      trial = rec.trial;
      if (auto it = choices.find(trial); it != choices.end() && preview) {
        for (const auto& u : it->second.points) it->second.previews.push_back(preview(u));
        observe_choice(r.s, it->second);
      }
    }
    rec.model = &model;
    observe(r.s, rec, after, want_shot, r.start);
  }
}

}  // namespace

bool replayable(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::exists(fs::path(dir) / "config.toml", ec) && fs::exists(fs::path(dir) / "steps.csv", ec);
}

std::unique_ptr<RunThread> launch_replay(const std::string& run_dir, const experiment::Config& config, double speed, bool density, double after,
                                         bool want_shot, long scrub, Preview preview) {
  auto r = std::make_unique<RunThread>();
  r->config = config;
  r->out_dir = run_dir;
  r->s.speed = speed;
  r->s.density = density;
  r->s.replay_of = run_dir;
  r->s.shown = scrub;
  r->s.strategy = -1;
  r->start = Clock::now();
  auto model = std::shared_ptr<learn::Learner>(final_model(run_dir));  // before the thread: a missing model is the caller's error
  auto choices = experiment::family_choices::read(run_dir);                                  // and a damaged record of the choices
  RunThread* self = r.get();
  start_thread(*r, [self, model, after, want_shot, choices = std::move(choices), preview = std::move(preview)]() mutable {
    replay(*self, *model, after, want_shot, std::move(choices), preview);
    return true;
  });
  return r;
}

}  // namespace alm::viewer
