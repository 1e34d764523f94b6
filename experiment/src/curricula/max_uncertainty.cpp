// max_uncertainty: of fresh candidates, the one whose desired states the model knows least
// (uncertainty(), curriculum.hpp).
#include "curricula.hpp"

namespace alm::experiment::curricula {

namespace {

class MaxUncertainty final : public Curriculum {
 public:
  MaxUncertainty(const Spec& s, std::size_t dims) : draws_(practice_seed(s), dims) {}
  std::string name() const override { return "max_uncertainty"; }
  bool adaptive() const override { return true; }
  std::vector<double> next(int) override { return draws_.next(); }
  Choice choose(const std::vector<Candidate>& candidates, const learn::Learner& model) override {
    std::vector<double> scores;
    for (const auto& c : candidates) scores.push_back(uncertainty(c.movement, model));
    return best_of(std::move(scores));
  }

 private:
  Draws draws_;  // the candidates: fresh members from the practice stream
};

}  // namespace

std::unique_ptr<Curriculum> make_max_uncertainty(const Spec& s, std::size_t dims) { return std::make_unique<MaxUncertainty>(s, dims); }

}  // namespace alm::experiment::curricula
