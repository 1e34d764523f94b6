// cover: the family covered evenly, trial after trial: the Halton sequence over its ranges with a
// Cranley-Patterson rotation by the run's seed (each seed its own even cover).
#include "curricula.hpp"

#include <cmath>

namespace alm::experiment::curricula {

namespace {

class Cover final : public Curriculum {
 public:
  Cover(const Spec& s, std::size_t dims) {
    Draws shift(practice_seed(s), dims);
    shift_ = shift.next();
  }
  std::string name() const override { return "cover"; }
  std::vector<double> next(int trial) override {
    std::vector<double> u = halton(static_cast<std::uint64_t>(trial), shift_.size());
    for (std::size_t d = 0; d < u.size(); ++d) {
      const double x = u[d] + shift_[d];
      u[d] = x - std::floor(x);
    }
    return u;
  }

 private:
  std::vector<double> shift_;
};

}  // namespace

std::unique_ptr<Curriculum> make_cover(const Spec& s, std::size_t dims) { return std::make_unique<Cover>(s, dims); }

}  // namespace alm::experiment::curricula
