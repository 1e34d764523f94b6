// max_uncertainty: of fresh candidates, the one whose desired states the model knows least
// (uncertainty(), curriculum.hpp). With family.screen, every candidate is scored on an eighth of
// its states (family.score_states) first and the best family.screen of them on all; a candidate
// screened out keeps its screening score.
#include "curricula.hpp"

namespace alm::experiment::curricula {

namespace {

class MaxUncertainty final : public Curriculum {
 public:
  MaxUncertainty(const Spec& s, std::size_t dims) : spec_(s), draws_(practice_seed(s), dims) {}
  std::string name() const override { return "max_uncertainty"; }
  bool adaptive() const override { return true; }
  std::vector<double> next(int) override { return draws_.next(); }
  Choice choose(const std::vector<Candidate>& candidates, const learn::Learner& model) override {
    std::vector<double> scores;
    const bool screen = screens(spec_, candidates.size());
    // in full, at least uncertainty()'s default states: a movement not previewed (waypoints) is read as before
    const std::size_t states = std::max(kUncertaintyStates, score_states(spec_));
    for (const auto& c : candidates) scores.push_back(uncertainty(c.movement, model, screen ? screen_states(spec_) : states));
    if (!screen) return best_of(std::move(scores));
    const auto kept = finalists(scores, static_cast<std::size_t>(spec_.family.screen));
    for (std::size_t k : kept) scores[k] = uncertainty(candidates[k].movement, model, states);
    Choice choice{kept.front(), std::move(scores)};
    for (std::size_t k : kept)
      if (choice.scores[k] > choice.scores[choice.index]) choice.index = k;
    return choice;
  }

 private:
  Spec spec_;
  Draws draws_;  // the candidates: fresh members from the practice stream
};

}  // namespace

std::unique_ptr<Curriculum> make_max_uncertainty(const Spec& s, std::size_t dims) { return std::make_unique<MaxUncertainty>(s, dims); }

}  // namespace alm::experiment::curricula
