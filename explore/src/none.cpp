// none: pure exploitation. The task's model-based command at every step, whatever the bound
// says; on a reach task the trial ends when the plant stalls or overshoots the goal.
#include "strategies.hpp"

namespace alm::explore {

namespace {

class None final : public Explorer {
 public:
  std::string name() const override { return "none"; }
  bool supports(TaskKind) const override { return true; }
  bool step(Context& c, const Step& s) override {
    c.act(s.command, Mode::controlled, s.qdd_desired, &s.p, Gains::low);
    return true;
  }
  bool gives_up() const override { return true; }
};

}  // namespace

std::unique_ptr<Explorer> make_none() { return std::make_unique<None>(); }

}  // namespace alm::explore
