// setpoint_cloud: the thesis's active controller for a reach task (section 4.2.1).
//
// At every step the task plans the movement to the goal and asks the model for its torque.
//   3-4. Where the bound passes theta, the controller applies the model's torque and learns
//        what happened; the state it acted from becomes the setpoint.
//   5.   Where it does not, a random data cloud is gathered around the setpoint (the last state
//        the controller trusted): actions N(tau_setpoint, spread^2) from the setpoint, the plant
//        put back there after each (reset) or driven back by PD and learning on the way; a fixed
//        number of actions, or until the bound at the setpoint passes theta (until_confident).
//        Then the controller continues from the setpoint.
// After three clouds in a row without the bound passing theta the controller takes one step on
// the model as it is (ALM's addition: without it, a region the bound never trusts would hold the
// controller for ever), then explores again if need be.
#include "strategies.hpp"

namespace alm::explore {

namespace {

class SetpointCloud final : public Explorer {
 public:
  explicit SetpointCloud(const CloudParams& p) : p_(p) {}
  std::string name() const override { return "setpoint_cloud"; }
  bool supports(TaskKind k) const override { return k == TaskKind::reach; }

  void begin_trial(Context&) override {
    setpoint_.reset();
    repeats_ = 0;
  }

  bool step(Context& c, const Step& s) override {
    constexpr long kExploreRepeats = 3;
    if (c.trusted(s.p) || repeats_ >= kExploreRepeats) {
      c.act(s.command, Mode::controlled, s.qdd_desired, &s.p, Gains::low);
      // the state acted from becomes the setpoint (after a forced step too, or exploration
      // would return to the same old state for ever)
      setpoint_ = Setpoint{s.q, s.qd, s.p.tau};
      repeats_ = 0;
      return true;
    }
    cloud(c, setpoint_ ? *setpoint_ : Setpoint{s.q, s.qd, s.p.tau}, s.qdd_desired);
    ++repeats_;
    return false;
  }

 private:
  struct Setpoint {
    Eigen::VectorXd q, qd, tau;
  };

  // Thesis step 5: a random data cloud around the setpoint; qdd_query is where the task asked.
  void cloud(Context& c, const Setpoint& sp, const Eigen::VectorXd& qdd_query) const {
    const long n = p_.until_confident ? p_.max : p_.size;
    const Eigen::VectorXd none;
    c.begin_setpoint();
    for (long j = 0; j < n; ++j) {
      if (p_.reset) c.set_state(sp.q, sp.qd);
      Eigen::VectorXd u = sp.tau;
      for (int i = 0; i < u.size(); ++i) u[i] += c.rng().normal(0.0, p_.spread);
      c.act(u, Mode::exploring, none, nullptr, Gains::low);
      if (!p_.reset) {
        control::Pid back = pd(c, p_.return_kp, p_.return_kd);  // the setpoint's torque plus PD
        for (long r = 0; r < p_.return_steps; ++r)
          c.act(back.update(sp.tau, sp.q - c.q(), sp.qd - c.qd(), c.dt()), Mode::exploring, none, nullptr, Gains::low);
      }
      if (p_.until_confident && c.trusted(c.predict(sp.q, sp.qd, qdd_query))) break;
    }
    if (p_.reset) c.set_state(sp.q, sp.qd);
    c.end_setpoint();
  }

  CloudParams p_;
  std::optional<Setpoint> setpoint_;
  long repeats_ = 0;
};

}  // namespace

std::unique_ptr<Explorer> make_setpoint_cloud(const CloudParams& p) { return std::make_unique<SetpointCloud>(p); }

}  // namespace alm::explore
