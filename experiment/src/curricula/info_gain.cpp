// info_gain: of fresh candidates, the one whose samples would most reduce the model's predictive
// variance over a reference sample of the family's states (learn::Learner::information_gain);
// info_gain_weighted: the same with each state's reduction weighted by its variance now;
// info_gain_rate: the same per sample of the candidate's movement (what it would teach for what
// practising it costs: a short movement that teaches nearly as much is preferred).
#include "curricula.hpp"

#include <algorithm>

namespace alm::experiment::curricula {

namespace {

// Screening reads every this-th state of the reference (4 of each reference member's 16).
constexpr Eigen::Index kScreenReferenceStride = 4;

class InfoGain final : public Curriculum {
 public:
  InfoGain(const Spec& s, std::size_t dims)
      : draws_(practice_seed(s), dims),
        weighted_(s.curriculum == "info_gain_weighted"),
        rate_(s.curriculum == "info_gain_rate"),
        screen_(static_cast<std::size_t>(s.family.screen)),
        states_(score_states(s)),
        screen_states_(screen_states(s)) {}
  std::string name() const override { return weighted_ ? "info_gain_weighted" : rate_ ? "info_gain_rate" : "info_gain"; }
  bool adaptive() const override { return true; }
  bool wants_reference() const override { return true; }
  void set_reference(Eigen::MatrixXd reference) override {
    reference_ = std::move(reference);
    screen_reference_.resize(reference_.rows(), (reference_.cols() + kScreenReferenceStride - 1) / kScreenReferenceStride);
    for (Eigen::Index c = 0; c < screen_reference_.cols(); ++c) screen_reference_.col(c) = reference_.col(c * kScreenReferenceStride);
  }
  std::vector<double> next(int) override { return draws_.next(); }
  // A candidate's score: the states it would newly bound, and between equals the share of the
  // reference's variance it would remove (less than one state: the order of InformationGain).
  // With family.screen, every candidate is scored on screen_states_ of its states against every
  // kScreenReferenceStride-th reference state first, and the best family.screen of them on
  // states_ against all; a candidate screened out keeps its screening score.
  Choice choose(const std::vector<Candidate>& candidates, const learn::Learner& model) override {
    std::vector<std::size_t> all(candidates.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    if (screen_ == 0 || screen_ >= candidates.size()) return score(candidates, all, states_, reference_, model);
    Choice screening = score(candidates, all, screen_states_, screen_reference_, model);
    const auto kept = finalists(screening.scores, screen_);
    const Choice last = score(candidates, kept, states_, reference_, model);
    for (std::size_t i = 0; i < kept.size(); ++i) screening.scores[kept[i]] = last.scores[i];
    screening.index = kept[last.index];
    return screening;
  }

 private:
  // The choice among candidates[which[...]] from `states` states each (index and scores: into which).
  Choice score(const std::vector<Candidate>& candidates, const std::vector<std::size_t>& which, std::size_t states,
               const Eigen::MatrixXd& reference, const learn::Learner& model) const {
    std::vector<learn::Samples> batches;
    for (std::size_t k : which) batches.push_back(movement_samples(candidates[k].movement, states, candidates[k].samples));
    std::vector<learn::InformationGain> gain = model.information_gain(batches, reference);
    if (weighted_)
      for (auto& g : gain) g.variance_reduction = g.weighted_reduction;  // what it orders and scores by
    if (rate_)  // per sample of practice (a candidate without samples teaches nothing)
      for (std::size_t i = 0; i < gain.size(); ++i) {
        const double samples = static_cast<double>(std::max<std::size_t>(1, candidates[which[i]].samples));
        gain[i].newly_bounded /= samples, gain[i].variance_reduction /= samples;
      }
    double most = 0;
    for (const auto& g : gain) most = std::max(most, g.variance_reduction);
    Choice choice;
    for (std::size_t k = 0; k < gain.size(); ++k) {
      choice.scores.push_back(gain[k].newly_bounded + (most > 0 ? 0.5 * gain[k].variance_reduction / most : 0.0));
      if (gain[choice.index] < gain[k]) choice.index = k;  // the first of equals, by the gains themselves
    }
    return choice;
  }

  Draws draws_;
  bool weighted_, rate_;
  std::size_t screen_;
  // Each candidate's movement enters as states_ evenly spaced states (family.score_states), each
  // standing for its share of the movement's samples (a movement is smooth: its neighbouring
  // states teach the same); screening, as screen_states_.
  std::size_t states_, screen_states_;
  Eigen::MatrixXd reference_, screen_reference_;
};

}  // namespace

std::unique_ptr<Curriculum> make_info_gain(const Spec& s, std::size_t dims) { return std::make_unique<InfoGain>(s, dims); }

}  // namespace alm::experiment::curricula
