// random: the thesis's random baselines (chapter 5), exploration that never looks at the bound.
//
// Reach task (section 5.1): one random action N(0, spread^2) after every `every` steps on the
// model; when the plant stalls or overshoots the goal, `retrain_points` random actions from
// where it went wrong, and a new trial.
// Track task (section 5.2): random flailing before the task, a high-gain PD towards random
// postures drawn uniformly from the movement's range widened by 0.5 rad, a new posture every
// flail_steps samples, the task checked every eval_every samples, until the model has learned
// it or flail_budget samples are spent; then one trial of tracking on the model.
#include "strategies.hpp"

namespace alm::explore {

namespace {

class RandomBaseline final : public Explorer {
 public:
  explicit RandomBaseline(const RandomParams& p) : p_(p) {}
  std::string name() const override { return "random"; }
  bool supports(TaskKind) const override { return true; }

  bool gathers(TaskKind k) const override { return k == TaskKind::track; }

  std::optional<Gathered> gather(Context& c) override {
    if (!gathers(c.task())) return std::nullopt;
    auto [lo, hi] = c.task_range();
    lo.array() -= 0.5;
    hi.array() += 0.5;
    Gathered g;
    control::Pid pid = pd(c, p_.gains.kp, p_.gains.kd);
    Eigen::VectorXd target(c.dof());
    while (g.samples < p_.flail_budget) {
      if (g.samples % p_.flail_steps == 0)
        for (int i = 0; i < c.dof(); ++i) target[i] = c.rng().uniform(lo[i], hi[i]);
      const Eigen::VectorXd u = pid.update(target - c.q(), -c.qd(), c.dt());
      c.act(u, Mode::exploring, Eigen::VectorXd(), nullptr, Gains::high);
      ++g.samples;
      if (g.samples % p_.eval_every == 0 && c.task_learned()) {
        g.learned = true;
        break;
      }
    }
    return g;
  }

  void begin_trial(Context&) override { since_random_ = 0; }

  bool step(Context& c, const Step& s) override {
    if (c.task() == TaskKind::reach && since_random_ == p_.every) {
      c.act(thrust(c), Mode::exploring, Eigen::VectorXd(), nullptr, Gains::low);
      since_random_ = 0;
      return false;
    }
    c.act(s.command, Mode::controlled, s.qdd_desired, &s.p, Gains::low);
    ++since_random_;
    return true;
  }

  bool gives_up() const override { return true; }

  void end_trial(Context& c, const std::string& end) override {
    if (c.task() != TaskKind::reach || (end != "stuck" && end != "overshoot")) return;
    // retrain with random points where it went wrong, then a new trial
    const Eigen::VectorXd q = c.q(), qd = c.qd();
    c.begin_setpoint();
    for (long k = 0; k < p_.retrain_points; ++k) {
      c.set_state(q, qd);
      c.act(thrust(c), Mode::exploring, Eigen::VectorXd(), nullptr, Gains::low);
    }
    c.end_setpoint();
  }

 private:
  Eigen::VectorXd thrust(Context& c) const {
    Eigen::VectorXd u(c.dof());
    for (int i = 0; i < c.dof(); ++i) u[i] = c.rng().normal(0.0, p_.spread);
    return u;
  }

  RandomParams p_;
  long since_random_ = 0;
};

}  // namespace

std::unique_ptr<Explorer> make_random(const RandomParams& p) { return std::make_unique<RandomBaseline>(p); }

}  // namespace alm::explore
