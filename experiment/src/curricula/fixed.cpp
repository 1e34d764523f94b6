// fixed: the configured movement every trial (the thesis's protocol).
#include "curricula.hpp"

namespace alm::experiment::curricula {

namespace {

class Fixed final : public Curriculum {
 public:
  std::string name() const override { return "fixed"; }
  std::vector<double> next(int) override { return {}; }
};

}  // namespace

std::unique_ptr<Curriculum> make_fixed() { return std::make_unique<Fixed>(); }

}  // namespace alm::experiment::curricula
