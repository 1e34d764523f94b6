// pid_always: the strongest simple baseline for a track task. The high-gain PD of
// pid_completion tracks the whole movement on every trial, never trusting the model,
//   tau = kp e + kd de/dt,   e = q_desired - q,
// and the model learns from every step. It gathers data on the movement as fast as
// pid_completion can, at the price of stiff control everywhere: active exploration is worth
// having only if it learns as fast with less high-gain control.
#include "strategies.hpp"

namespace alm::explore {

namespace {

class PidAlways final : public Explorer {
 public:
  explicit PidAlways(const CompletionParams& p) : p_(p) {}
  std::string name() const override { return "pid_always"; }
  bool supports(TaskKind k) const override { return k == TaskKind::track; }

  void begin_trial(Context& c) override {
    pid_.emplace(pd(c, p_.kp, p_.kd));
    c.begin_setpoint();
  }

  bool step(Context& c, const Step& s) override {
    c.act(pid_->update(s.error, s.error_rate, c.dt()), Mode::exploring, s.qdd_desired, &s.p, Gains::high);
    return false;
  }

  void end_trial(Context& c, const std::string&) override { c.end_setpoint(); }

 private:
  CompletionParams p_;
  std::optional<control::Pid> pid_;
};

}  // namespace

std::unique_ptr<Explorer> make_pid_always(const CompletionParams& p) { return std::make_unique<PidAlways>(p); }

}  // namespace alm::explore
