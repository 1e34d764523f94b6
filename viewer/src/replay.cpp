#include "replay.hpp"

#include <alm/experiment/steps_csv.hpp>
#include <alm/learn/learner.hpp>

#include <alm/io/csv_row.hpp>

#include <charconv>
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

// family_choices.csv (experiment/src/session.hpp): each trial's candidates, scores and the one
// chosen; a file that is not there gives none, a damaged one an error naming its line.
std::map<int, experiment::FamilyChoice> read_choices(const std::string& run_dir) {
  std::map<int, experiment::FamilyChoice> out;
  const fs::path path = fs::path(run_dir) / "family_choices.csv";
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  std::vector<std::string_view> cells;
  std::getline(in, line);  // the header: trial,candidate,chosen,score,u1,...
  io::split_row(line, cells);
  const std::size_t columns = cells.size();
  if (columns < 5 || line.rfind("trial,candidate,chosen,score,u1", 0) != 0)
    throw std::runtime_error(path.string() + ":1: not the header of family_choices.csv (trial,candidate,chosen,score,u1,...)");
  auto number = [](std::string_view cell) {
    double v = 0;
    const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (ec != std::errc() || end != cell.data() + cell.size()) throw std::invalid_argument("'" + std::string(cell) + "' is not a number");
    return v;
  };
  for (long n = 2; std::getline(in, line); ++n) {
    io::split_row(line, cells);
    try {
      if (cells.size() != columns) throw std::invalid_argument(std::to_string(cells.size()) + " cells, the header has " + std::to_string(columns));
      const double trial = number(cells[0]), candidate = number(cells[1]), chosen = number(cells[2]);
      if (trial < 1 || trial != std::floor(trial) || candidate < 1 || candidate != std::floor(candidate) || (chosen != 0 && chosen != 1))
        throw std::invalid_argument("trial and candidate must be whole numbers from 1, chosen 0 or 1");
      auto& c = out[static_cast<int>(trial)];
      c.trial = static_cast<int>(trial);
      if (chosen == 1) c.chosen = c.points.size();
      c.scores.push_back(number(cells[3]));
      std::vector<double> u;
      for (std::size_t k = 4; k < cells.size(); ++k) {
        u.push_back(number(cells[k]));
        if (!(u.back() >= 0 && u.back() <= 1)) throw std::invalid_argument("a point's coordinate outside [0, 1]");
      }
      c.points.push_back(std::move(u));
    } catch (const std::exception& e) {
      throw std::runtime_error(path.string() + ":" + std::to_string(n) + ": not a row of family_choices.csv (" + e.what() + ")");
    }
  }
  return out;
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
  auto choices = read_choices(run_dir);                                  // and a damaged record of the choices
  RunThread* self = r.get();
  start_thread(*r, [self, model, after, want_shot, choices = std::move(choices), preview = std::move(preview)]() mutable {
    replay(*self, *model, after, want_shot, std::move(choices), preview);
    return true;
  });
  return r;
}

}  // namespace alm::viewer
