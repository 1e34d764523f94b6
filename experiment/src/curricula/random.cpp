// random: a fresh member every trial, uniformly over the family's ranges.
#include "curricula.hpp"

namespace alm::experiment::curricula {

namespace {

class Random final : public Curriculum {
 public:
  Random(const Spec& s, std::size_t dims) : draws_(practice_seed(s), dims) {}
  std::string name() const override { return "random"; }
  std::vector<double> next(int) override { return draws_.next(); }

 private:
  Draws draws_;
};

}  // namespace

std::unique_ptr<Curriculum> make_random(const Spec& s, std::size_t dims) { return std::make_unique<Random>(s, dims); }

}  // namespace alm::experiment::curricula
