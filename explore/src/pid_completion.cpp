// pid_completion: the thesis's second incarnation of the algorithm, for a track task (section
// 4.2.2). While the bound passes theta the composite controller (model torque + low-gain PD)
// acts; at the first step of a trial where it does not, the state reached is the setpoint and a
// high-gain PD finishes the movement from there,
//   tau = kp e + kd de/dt,   e = q_desired - q,
// learning from every step.
#include "strategies.hpp"

namespace alm::explore {

namespace {

class PidCompletion final : public Explorer {
 public:
  explicit PidCompletion(const CompletionParams& p) : p_(p) {}
  std::string name() const override { return "pid_completion"; }
  bool supports(TaskKind k) const override { return k == TaskKind::track; }

  void begin_trial(Context& c) override {
    completing_ = false;
    pid_.emplace(pd(c, p_.kp, p_.kd));
  }

  bool step(Context& c, const Step& s) override {
    const bool trusted = c.trusted(s.p);
    if (!completing_ && !trusted) {
      completing_ = true;  // the setpoint is the last trusted state; PID finishes from here
      c.begin_setpoint();
    } else if (completing_ && trusted && p_.resume) {
      completing_ = false;  // ALM's variant: the model is trusted here again
      c.end_setpoint();
    }
    if (completing_) {
      const Eigen::VectorXd u = pid_->update(s.error, s.error_rate, c.dt());
      if (p_.feedforward && s.p.finite)
        c.act(s.p.tau + u, Mode::exploring, s.qdd_desired, &s.p, Gains::high);
      else
        c.act(u, Mode::exploring, s.qdd_desired, &s.p, Gains::high);
      return false;
    }
    c.act(s.command, Mode::controlled, s.qdd_desired, &s.p, Gains::low);
    return true;
  }

  void end_trial(Context& c, const std::string&) override { c.end_setpoint(); }

 private:
  CompletionParams p_;
  std::optional<control::Pid> pid_;
  bool completing_ = false;
};

}  // namespace

std::unique_ptr<Explorer> make_pid_completion(const CompletionParams& p) { return std::make_unique<PidCompletion>(p); }

}  // namespace alm::explore
