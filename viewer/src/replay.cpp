#include "replay.hpp"

#include <alm/io/csv_row.hpp>
#include <alm/learn/learner.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <vector>

namespace alm::viewer {

namespace fs = std::filesystem;

namespace {

double number(std::string_view cell, const std::string& where) {
  const std::string text(cell);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) throw std::runtime_error(where + ": '" + text.substr(0, 40) + "' is not a number");
  return v;
}

// The run's final model: what the model panels show during a replay.
std::unique_ptr<learn::Learner> final_model(const std::string& run_dir) {
  if (const std::string f = experiment::model_file(run_dir); !f.empty()) return learn::load(f);
  std::string names;
  for (const auto& ext : learn::model_extensions()) names += (names.empty() ? "model." : ", model.") + ext;
  throw std::runtime_error(run_dir + ": no final model (" + names + ") to replay with");
}

void replay(RunThread& r, const learn::Learner& model, double after, bool want_shot) {
  const std::string path = (fs::path(r.out_dir) / "steps.csv").string();
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty");
  std::vector<std::string_view> header_cells, c;
  io::split_row(line, header_cells);
  const std::vector<std::string> header(header_cells.begin(), header_cells.end());
  // step, trial, time, then nine groups of dof columns, then trusted, mode, setpoint, rfs
  if (header.size() < 16 || (header.size() - 7) % 9 != 0 || header[0] != "step") throw std::runtime_error(path + ":1: not a run's steps.csv header");
  const int n = static_cast<int>((header.size() - 7) / 9);
  experiment::StepRecord rec;
  for (auto* v : {&rec.q, &rec.qd, &rec.qdd_desired, &rec.qdd_observed, &rec.tau, &rec.tau_predicted, &rec.conf, &rec.tau_before, &rec.tau_true})
    v->resize(n);
  rec.model = &model;
  std::string mode;
  long line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (r.s.stop.load()) return;
    io::split_row(line, c);
    const std::string where = path + ":" + std::to_string(line_no);
    if (c.size() != header.size())
      throw std::runtime_error(where + ": " + std::to_string(c.size()) + " cells, the header has " + std::to_string(header.size()));
    rec.step = static_cast<long>(number(c[0], where));
    rec.trial = static_cast<int>(number(c[1], where));
    rec.time = number(c[2], where);
    int k = 3;
    for (auto* v : {&rec.q, &rec.qd, &rec.qdd_desired, &rec.qdd_observed, &rec.tau, &rec.tau_predicted, &rec.conf, &rec.tau_before, &rec.tau_true})
      for (int i = 0; i < n; ++i) (*v)[i] = number(c[static_cast<std::size_t>(k++)], where);
    rec.trusted = c[static_cast<std::size_t>(k++)] == "1";
    mode.assign(c[static_cast<std::size_t>(k++)]);
    if (mode != "initial" && mode != "controlled" && mode != "exploring")
      throw std::runtime_error(where + ": unknown mode '" + mode.substr(0, 20) + "'");
    rec.mode = mode.c_str();
    rec.setpoint = static_cast<int>(number(c[static_cast<std::size_t>(k++)], where));
    rec.rfs = static_cast<int>(number(c[static_cast<std::size_t>(k++)], where));
    observe(r.s, rec, after, want_shot, r.start);
  }
}

}  // namespace

bool replayable(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::exists(fs::path(dir) / "config.toml", ec) && fs::exists(fs::path(dir) / "steps.csv", ec);
}

std::unique_ptr<RunThread> launch_replay(const std::string& run_dir, const experiment::Config& config, double speed, bool density, double after,
                                         bool want_shot, long scrub) {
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
  RunThread* self = r.get();
  start_thread(*r, [self, model, after, want_shot] {
    replay(*self, *model, after, want_shot);
    return true;
  });
  return r;
}

}  // namespace alm::viewer
