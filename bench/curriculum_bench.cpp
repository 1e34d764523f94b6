// curriculum_bench — what choosing costs: an adaptive curriculum's choice among family.candidates
// members before each trial, against the trial's own time (its control steps, the plant, the
// learning; the family's scoring is not part of it), on the 7-DOF arm's figure-eight family by
// default. Runs each curriculum with each learner for a few trials, with the candidates previewed
// by inverse kinematics and every one scored in full (the defaults), then linearised and screened
// (family.preview = linear, family.screen = 8), then the same on 32 states a candidate
// (family.score_states = 32), and prints one JSON line per run: the median
// choice (previews and scores), the slowest, the median making of the chosen movement in full
// (what a fixed sequence pays before the run), the median trial, and the ratio of choice to trial.
//
//   curriculum_bench [--config CONFIG] [--trials N] [--set KEY=VALUE ...]
//
// The defaults: configs/arm7.toml, 4 trials, family.center_range = [0.03, 0.03, 0.03],
// family.size_range = [0.03, 0.02], family.period_range = 0.4, family.candidates = 64.
#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string config = ALM_SOURCE_DIR "/configs/arm7.toml";
    int trials = 4;
    std::vector<std::string> sets = {"family.center_range=[0.03, 0.03, 0.03]",
                                     "family.size_range=[0.03, 0.02]",
                                     "family.period_range=0.4",
                                     "family.candidates=64",
                                     "family.track_every=0",
                                     "arm.nmse_threshold=1e-9"};
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value (--config CONFIG --trials N --set KEY=VALUE)");
      if (a == "--config")
        config = argv[++i];
      else if (a == "--trials")
        trials = std::stoi(argv[++i]);
      else if (a == "--set")
        sets.push_back(argv[++i]);
      else
        throw std::runtime_error("unknown option '" + a + "' (--config CONFIG --trials N --set KEY=VALUE)");
    }
    if (trials < 2) throw std::runtime_error("--trials must be at least 2 (the first choice is made before the model knows anything)");
    const auto dir = std::filesystem::temp_directory_path() / ("alm-curriculum-bench-" + std::to_string(::getpid()));
    struct Setting {
      const char* preview;
      long screen, score_states;
    };
    for (const Setting setting : {Setting{"ik", 0, 64}, Setting{"linear", 8, 64}, Setting{"linear", 8, 32}})
      for (const char* learner : {"lwpr", "ssgp"})
        for (const char* curriculum : {"max_uncertainty", "info_gain", "learning_progress"}) {
          std::vector<std::string> s = {std::string("family.preview=") + setting.preview, "family.screen=" + std::to_string(setting.screen),
                                        "family.score_states=" + std::to_string(setting.score_states)};
          s.insert(s.end(), sets.begin(), sets.end());  // --set after: it may change either
          s.insert(s.end(), {std::string("learner=") + learner, std::string("curriculum=") + curriculum, "max_trials=" + std::to_string(trials)});
          alm::experiment::RunOptions o;
          o.out_dir = (dir / (std::string(setting.preview) + std::to_string(setting.score_states) + "-" + learner + "-" + curriculum)).string();
          const auto r = alm::experiment::run(alm::experiment::Config::load(config, s), o);
          std::vector<double> choose, member, trial;
          for (std::size_t t = 1; t < r.summary["choose_seconds"].size(); ++t) {  // trial 1's choice: before anything is known
            choose.push_back(r.summary["choose_seconds"][t].get<double>());
            member.push_back(r.summary["member_seconds"][t].get<double>());
            trial.push_back(r.summary["trial_seconds"][t].get<double>());
          }
          const double c = median(choose), t = median(trial);
          const std::string candidates = std::to_string(alm::experiment::Config::load(config, s).spec().family.candidates);
          const auto spec = alm::experiment::Config::load(config, s).spec();
          std::printf(
              "{\"learner\": \"%s\", \"curriculum\": \"%s\", \"preview\": \"%s\", \"screen\": %ld, \"score_states\": %ld, \"candidates\": %s, "
              "\"trials\": %zu, "
              "\"choose_s_median\": %.4f, \"choose_s_max\": %.4f, \"member_s_median\": %.4f, \"trial_s_median\": %.4f, "
              "\"choose_over_trial\": %.4f}\n",
              learner, curriculum, spec.family.preview.c_str(), spec.family.screen, spec.family.score_states, candidates.c_str(), choose.size(), c,
              *std::max_element(choose.begin(), choose.end()), median(member), t, c / t);
          std::fflush(stdout);
        }
    std::filesystem::remove_all(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
