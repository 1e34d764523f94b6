// learning_progress: explauto's interest model over the family's parameters (curriculum.hpp).
#include "curricula.hpp"

#include <cmath>
#include <deque>
#include <limits>

namespace alm::experiment::curricula {

namespace {

constexpr std::size_t kWindow = 4;     // the errors a region's interest looks at
constexpr double kExploreShare = 0.2;  // the share of trials that practise a random member

class LearningProgress final : public Curriculum {
 public:
  LearningProgress(const Spec& s, std::size_t dims) : draws_(practice_seed(s), dims), coin_(practice_seed(s, 1), 1) {
    for (long r = 1; r <= s.family.regions; ++r) anchors_.push_back(halton(static_cast<std::uint64_t>(r), dims));
    history_.resize(anchors_.size());
  }
  std::string name() const override { return "learning_progress"; }
  bool adaptive() const override { return true; }
  bool reads_movements() const override { return false; }  // it chooses by the points' regions
  std::vector<double> next(int) override { return draws_.next(); }
  // A candidate's score: its region's interest (+inf: a region never practised).
  Choice choose(const std::vector<Candidate>& candidates, const learn::Learner&) override {
    std::vector<double> scores;
    for (const auto& c : candidates) scores.push_back(interest(region(c.u)));
    Choice choice = best_of(std::move(scores));
    if (coin_.uniform() < kExploreShare) choice.index = 0;  // a random member: the candidates are fresh draws
    last_ = region(candidates[choice.index].u);
    return choice;
  }
  void practised(double error) override {
    if (last_ >= history_.size() || !std::isfinite(error)) return;
    auto& h = history_[last_];
    h.push_back(error);
    if (h.size() > kWindow) h.pop_front();
  }

 private:
  std::size_t region(const std::vector<double>& u) const {
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < anchors_.size(); ++r) {
      double d = 0;
      for (std::size_t i = 0; i < u.size(); ++i) d += (u[i] - anchors_[r][i]) * (u[i] - anchors_[r][i]);
      if (d < best) nearest = r, best = d;
    }
    return nearest;
  }
  // how fast the region's error changed lately; +inf for a region never practised
  double interest(std::size_t r) const {
    const auto& h = history_[r];
    if (h.empty()) return std::numeric_limits<double>::infinity();
    if (h.size() == 1) return h.front();
    const std::size_t half = h.size() / 2;
    double older = 0, newer = 0;
    for (std::size_t k = 0; k < half; ++k) older += h[k];
    for (std::size_t k = half; k < h.size(); ++k) newer += h[k];
    return std::abs(older / static_cast<double>(half) - newer / static_cast<double>(h.size() - half));
  }

  Draws draws_, coin_;
  std::vector<std::vector<double>> anchors_;
  std::vector<std::deque<double>> history_;
  std::size_t last_ = std::numeric_limits<std::size_t>::max();
};

}  // namespace

std::unique_ptr<Curriculum> make_learning_progress(const Spec& s, std::size_t dims) { return std::make_unique<LearningProgress>(s, dims); }

}  // namespace alm::experiment::curricula
