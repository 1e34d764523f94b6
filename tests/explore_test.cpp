// The strategies of alm::explore against a scripted Context: a one- or two-joint "plant" that
// only records what was done to it, and a bound the test sets. Each test checks a strategy's
// decisions as the thesis states them, and a case where the strategy must do otherwise.
#include <alm/explore/explorer.hpp>
#include <alm/explore/trust.hpp>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace alm::explore;

// The trust rule every controller, the real-time loop and the live view share: finite and
// strictly below theta on every output, the interval's width (2 sigma) where confidence =
// "interval". (The real-time loop used to trust a bound equal to theta and one that was NaN; the
// live view painted as trusted a band whose interval passed theta.)
TEST(Trust, ABoundIsTrustedOnlyWhenFiniteAndStrictlyBelowTheta) {
  const TrustRule sigma{1.5, false}, interval{1.5, true};
  EXPECT_TRUE(sigma.passes(1.4999));
  EXPECT_FALSE(sigma.passes(1.5));  // the boundary is not trusted
  EXPECT_FALSE(sigma.passes(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(sigma.passes(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(sigma.passes(-std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(sigma.passes(0.0));
  EXPECT_TRUE(interval.passes(0.7499));  // 2 sigma = 1.4998
  EXPECT_FALSE(interval.passes(0.75));   // 2 sigma = theta
  EXPECT_FALSE(interval.passes(1.0));    // sigma < theta, but not its interval
  EXPECT_EQ(interval.factor(), 2.0);
  EXPECT_EQ(sigma.factor(), 1.0);
  // every output must pass
  EXPECT_TRUE(sigma.trusted(Eigen::Vector3d(0.1, 1.2, 1.4)));
  EXPECT_FALSE(sigma.trusted(Eigen::Vector3d(0.1, 1.5, 0.2)));
  EXPECT_FALSE(sigma.trusted(Eigen::Vector2d(0.1, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_FALSE(interval.trusted(Eigen::Vector2d(0.1, 0.8)));
}

struct Act {
  Eigen::VectorXd tau;
  Mode mode;
  int setpoint;
  bool asked;  // the step carried the model's prediction
  bool high_gain;
};

class Scripted final : public Context {
 public:
  Scripted(TaskKind kind, int dof) : kind_(kind), q_(Eigen::VectorXd::Zero(dof)), qd_(Eigen::VectorXd::Zero(dof)), rng_(7) {}

  double conf = 0.5;  // the bound every prediction reports
  double theta = 1.0;
  long tight_after = -1;  // from this many actions on, every bound is 0.1
  long learned_at = -1;   // task_learned() once this many actions were taken
  std::vector<Act> acts;
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> resets;
  int checks = 0;

  TaskKind task() const override { return kind_; }
  int dof() const override { return static_cast<int>(q_.size()); }
  double dt() const override { return 0.01; }
  Eigen::VectorXd q() const override { return q_; }
  Eigen::VectorXd qd() const override { return qd_; }
  Prediction predict(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&) const override {
    Prediction p;
    p.tau = Eigen::VectorXd::Constant(dof(), 0.25);
    const double c = tight_after >= 0 && static_cast<long>(acts.size()) >= tight_after ? 0.1 : conf;
    p.conf = Eigen::VectorXd::Constant(dof(), c);
    p.finite = std::isfinite(c);
    return p;
  }
  bool trusted(const Prediction& p) const override { return TrustRule{theta, false}.trusted(p.conf); }
  void act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd&, const Prediction* p, Gains gains) override {
    acts.push_back({tau, mode, setpoint_, p != nullptr, gains == Gains::high});
    q_.array() += 0.01;  // the plant moves a little with every action
  }
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override {
    q_ = q;
    qd_ = qd;
    resets.emplace_back(q, qd);
  }
  Rng& rng() override { return rng_; }
  void begin_setpoint() override { setpoint_ = ++setpoints_; }
  void end_setpoint() override { setpoint_ = -1; }
  bool task_learned() override {
    ++checks;
    return learned_at >= 0 && static_cast<long>(acts.size()) >= learned_at;
  }
  std::pair<Eigen::VectorXd, Eigen::VectorXd> task_range() const override {
    return {Eigen::VectorXd::Constant(dof(), -1.0), Eigen::VectorXd::Constant(dof(), 1.0)};
  }

  Step step() {
    Step s;
    s.q = q_;
    s.qd = qd_;
    s.qdd_desired = Eigen::VectorXd::Zero(dof());
    s.error = Eigen::VectorXd::Constant(dof(), 0.1);
    s.error_rate = Eigen::VectorXd::Constant(dof(), -0.2);
    s.p = predict(s.q, s.qd, s.qdd_desired);
    s.command = Eigen::VectorXd::Constant(dof(), 3.0);
    return s;
  }
  long count(Mode m) const {
    return std::count_if(acts.begin(), acts.end(), [m](const Act& a) { return a.mode == m; });
  }

 private:
  TaskKind kind_;
  Eigen::VectorXd q_, qd_;
  Rng rng_;
  int setpoint_ = -1, setpoints_ = 0;
};

TEST(Explore, EveryStrategyHasANameAndSaysWhichTasksItSuits) {
  const Params p;
  for (const auto& n : strategy_names()) EXPECT_EQ(make_explorer(n, p)->name(), n);
  EXPECT_THROW(make_explorer("lazy", p), std::invalid_argument);
  EXPECT_EQ(switchable_strategies(TaskKind::reach), (std::vector<std::string>{"setpoint_cloud", "shifting_setpoint", "random", "none"}));
  // random flails before the first trial of a track task: it cannot be switched to later
  EXPECT_EQ(switchable_strategies(TaskKind::track), (std::vector<std::string>{"pid_completion", "pid_always", "none"}));
  Params bad;
  bad.cloud.spread = -1;
  try {
    make_explorer("setpoint_cloud", bad);
    FAIL() << "a negative spread was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cloud.spread"), std::string::npos) << e.what();
  }
}

TEST(Explore, SetpointCloudTrustsATightBoundAndExploresAroundTheLastTrustedState) {
  Params p;
  p.cloud.size = 20;
  auto e = make_explorer("setpoint_cloud", p);
  Scripted c(TaskKind::reach, 1);
  e->begin_trial(c);
  // trusted: the task's command, one controlled step
  const Step first = c.step();
  EXPECT_TRUE(e->step(c, first));
  ASSERT_EQ(c.acts.size(), 1u);
  EXPECT_EQ(c.acts[0].mode, Mode::controlled);
  EXPECT_DOUBLE_EQ(c.acts[0].tau[0], 3.0);
  // not trusted: a cloud of 20 actions, each from the setpoint (the state acted from last),
  // spread around the model's torque there, and the plant is put back at the end
  c.conf = 2.0;
  EXPECT_FALSE(e->step(c, c.step()));
  ASSERT_EQ(c.acts.size(), 21u);
  EXPECT_EQ(c.count(Mode::exploring), 20);
  ASSERT_EQ(c.resets.size(), 21u);
  for (const auto& r : c.resets) EXPECT_DOUBLE_EQ(r.first[0], first.q[0]);
  double mean = 0;
  for (std::size_t k = 1; k < c.acts.size(); ++k) {
    EXPECT_EQ(c.acts[k].setpoint, 1);
    EXPECT_FALSE(c.acts[k].asked);
    mean += c.acts[k].tau[0] / 20.0;
  }
  EXPECT_NEAR(mean, 0.25, 3 * p.cloud.spread / std::sqrt(20.0));
  // three fruitless clouds, then one step on the model as it is
  EXPECT_FALSE(e->step(c, c.step()));
  EXPECT_FALSE(e->step(c, c.step()));
  EXPECT_TRUE(e->step(c, c.step()));
  EXPECT_EQ(c.count(Mode::exploring), 60);
  EXPECT_EQ(c.count(Mode::controlled), 2);
  for (const auto& a : c.acts) EXPECT_FALSE(a.high_gain);  // random actions, not stiff control
}

TEST(Explore, AVariableCloudStopsOnceTheBoundAtTheSetpointPasses) {
  Params p;
  p.cloud.until_confident = true;
  p.cloud.max = 50;
  p.cloud.reset = false;  // driven back by PD: return_steps more actions after each
  p.cloud.return_steps = 4;
  auto e = make_explorer("setpoint_cloud", p);
  Scripted c(TaskKind::reach, 1);
  e->begin_trial(c);
  c.conf = std::numeric_limits<double>::infinity();  // nothing known: every action is followed by a return
  e->step(c, c.step());
  EXPECT_EQ(c.acts.size(), 50u * 5u);
  EXPECT_TRUE(c.resets.empty());
  // the bound at the setpoint passes after 7 actions: the cloud stops at the next check
  Scripted d(TaskKind::reach, 1);
  d.conf = std::numeric_limits<double>::infinity();
  d.tight_after = 7;
  e->begin_trial(d);
  e->step(d, d.step());
  EXPECT_EQ(d.acts.size(), 10u);  // (1 action + 4 returning) twice
}

TEST(Explore, PidCompletionHandsOverToTheHighGainsAtTheFirstUntrustedStep) {
  Params p;
  p.completion = {{100.0}, {10.0}};
  auto e = make_explorer("pid_completion", p);
  Scripted c(TaskKind::track, 2);
  e->begin_trial(c);
  EXPECT_TRUE(e->step(c, c.step()));
  c.conf = 2.0;
  EXPECT_FALSE(e->step(c, c.step()));
  c.conf = 0.1;  // the bound is tight again: the completion goes on to the end of the trial
  EXPECT_FALSE(e->step(c, c.step()));
  ASSERT_EQ(c.acts.size(), 3u);
  EXPECT_EQ(c.acts[0].mode, Mode::controlled);
  EXPECT_DOUBLE_EQ(c.acts[0].tau[1], 3.0);
  for (int k : {1, 2}) {
    EXPECT_EQ(c.acts[k].mode, Mode::exploring);
    EXPECT_DOUBLE_EQ(c.acts[k].tau[0], 100.0 * 0.1 + 10.0 * -0.2);  // kp e + kd de/dt
    EXPECT_EQ(c.acts[k].setpoint, 1);
    EXPECT_TRUE(c.acts[k].high_gain);
  }
  EXPECT_FALSE(c.acts[0].high_gain);
  e->end_trial(c, "continue");
  e->begin_trial(c);  // a new trial trusts the model again
  EXPECT_TRUE(e->step(c, c.step()));
  EXPECT_EQ(c.acts.back().setpoint, -1);
}

TEST(Explore, PidCompletionsVariantsAddTheModelAndHandBack) {
  Params p;
  p.completion = {{100.0}, {10.0}, /*feedforward=*/true, /*resume=*/true};
  auto e = make_explorer("pid_completion", p);
  Scripted c(TaskKind::track, 1);
  e->begin_trial(c);
  c.conf = 2.0;
  EXPECT_FALSE(e->step(c, c.step()));
  EXPECT_DOUBLE_EQ(c.acts.back().tau[0], 0.25 + 100.0 * 0.1 + 10.0 * -0.2);  // model + kp e + kd de/dt
  EXPECT_EQ(c.acts.back().setpoint, 1);
  c.conf = 0.1;  // trusted again: the composite controller takes over (the thesis's would go on)
  EXPECT_TRUE(e->step(c, c.step()));
  EXPECT_EQ(c.acts.back().mode, Mode::controlled);
  EXPECT_EQ(c.acts.back().setpoint, -1);
  c.conf = 2.0;  // and a new setpoint where it is not
  EXPECT_FALSE(e->step(c, c.step()));
  EXPECT_EQ(c.acts.back().setpoint, 2);
  // without feedforward the model's torque is not added, even where the model has one
  Params thesis;
  auto t = make_explorer("pid_completion", thesis);
  Scripted d(TaskKind::track, 1);
  d.conf = 2.0;
  t->begin_trial(d);
  t->step(d, d.step());
  EXPECT_DOUBLE_EQ(d.acts.back().tau[0], 100.0 * 0.1 + 10.0 * -0.2);
}

TEST(Explore, PidAlwaysNeverTrustsTheModel) {
  auto e = make_explorer("pid_always", Params{});
  Scripted c(TaskKind::track, 2);
  c.conf = 1e-9;
  e->begin_trial(c);
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(e->step(c, c.step()));
  EXPECT_EQ(c.count(Mode::exploring), 5);
  for (const auto& a : c.acts) EXPECT_TRUE(a.high_gain);
  EXPECT_DOUBLE_EQ(c.acts.back().tau[0], 100.0 * 0.1 + 10.0 * -0.2);
}

TEST(Explore, NoneAlwaysTrustsAndGivesUp) {
  auto e = make_explorer("none", Params{});
  Scripted c(TaskKind::reach, 1);
  c.conf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(e->step(c, c.step()));
  EXPECT_EQ(c.count(Mode::controlled), 5);
  EXPECT_TRUE(e->gives_up());
  EXPECT_FALSE(make_explorer("setpoint_cloud", Params{})->gives_up());
}

TEST(Explore, RandomInterleavesOnReachTasksAndRetrainsWhereItFailed) {
  Params p;
  p.random.every = 3;
  p.random.retrain_points = 10;
  auto e = make_explorer("random", p);
  Scripted c(TaskKind::reach, 1);
  EXPECT_FALSE(e->gathers(TaskKind::reach));
  EXPECT_FALSE(e->gather(c).has_value());
  e->begin_trial(c);
  std::string pattern;
  for (int k = 0; k < 8; ++k) pattern += e->step(c, c.step()) ? 'c' : 'x';
  EXPECT_EQ(pattern, "cccxcccx");  // the bound is never looked at
  e->end_trial(c, "goal");
  EXPECT_EQ(c.acts.size(), 8u);
  e->end_trial(c, "stuck");
  EXPECT_EQ(c.acts.size(), 18u);
  EXPECT_EQ(c.resets.size(), 10u);
}

TEST(Explore, RandomFlailsOnTrackTasksUntilTheTaskIsLearned) {
  Params p;
  p.random.flail_budget = 1000;
  p.random.eval_every = 100;
  p.random.flail_steps = 50;
  auto e = make_explorer("random", p);
  Scripted c(TaskKind::track, 2);
  c.learned_at = 350;
  const auto g = e->gather(c);
  ASSERT_TRUE(g.has_value());
  EXPECT_TRUE(g->learned);
  EXPECT_EQ(g->samples, 400);  // checked every 100 samples: the first check after 350
  EXPECT_EQ(c.checks, 4);
  Scripted never(TaskKind::track, 2);
  const auto budget = e->gather(never);
  EXPECT_FALSE(budget->learned);
  EXPECT_EQ(budget->samples, 1000);
  EXPECT_EQ(never.checks, 10);
  for (const auto& a : never.acts) {
    EXPECT_EQ(a.mode, Mode::exploring);
    EXPECT_TRUE(a.high_gain);
  }
}

// A resettable two-joint linear plant, qdd = Minv (tau - G q - D qd), stepped by explicit Euler:
// its one-step map is exactly linear, x_{i+1} = A x_i + B tau, so a forward model can learn it.
class Linear final : public Context {
 public:
  Linear() : q_(Eigen::Vector2d(0.3, -0.2)), qd_(Eigen::Vector2d::Zero()), rng_(11) {
    Minv << 1.0, -0.3, -0.3, 0.5;
    G << 4.0, 1.0, 1.0, 3.0;
    D << 0.5, 0.0, 0.0, 0.2;
  }
  Eigen::Matrix2d Minv, G, D;
  double theta = 1.0;
  long exploring = 0, controlled = 0, resets = 0;
  std::vector<int> setpoint_of_action;

  TaskKind task() const override { return TaskKind::reach; }
  int dof() const override { return 2; }
  double dt() const override { return 0.01; }
  Eigen::VectorXd q() const override { return q_; }
  Eigen::VectorXd qd() const override { return qd_; }
  Prediction predict(const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&) const override {
    return {Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, std::numeric_limits<double>::infinity()), false};
  }
  bool trusted(const Prediction& p) const override { return TrustRule{theta, false}.trusted(p.conf); }
  void act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd&, const Prediction*, Gains) override {
    const Eigen::Vector2d a = acceleration(tau);
    q_ += dt() * qd_;
    qd_ += dt() * a;
    (mode == Mode::exploring ? exploring : controlled) += 1;
    setpoint_of_action.push_back(setpoint_);
  }
  Eigen::Vector2d acceleration(const Eigen::VectorXd& tau) const { return Minv * (tau - G * q_ - D * qd_); }
  // The torque that gives the acceleration qdd here (the true inverse model).
  Eigen::Vector2d torque_for(const Eigen::Vector2d& qdd) const { return Minv.inverse() * qdd + G * q_ + D * qd_; }
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override {
    q_ = q;
    qd_ = qd;
    ++resets;
  }
  Rng& rng() override { return rng_; }
  void begin_setpoint() override { setpoint_ = ++setpoints; }
  void end_setpoint() override { setpoint_ = -1; }
  bool task_learned() override { return false; }
  std::pair<Eigen::VectorXd, Eigen::VectorXd> task_range() const override { return {q_, q_}; }
  int setpoints = 0;

  // The task: a PD plan towards (1, 1), asking for its acceleration.
  Step step() const {
    Step s;
    s.q = q_;
    s.qd = qd_;
    s.qdd_desired = 4.0 * (Eigen::Vector2d(1.0, 1.0) - q_) - 4.0 * qd_;
    s.p = predict(s.q, s.qd, s.qdd_desired);
    s.command = s.p.tau;
    return s;
  }

 private:
  Eigen::Vector2d q_, qd_;
  Rng rng_;
  int setpoint_ = -1;
};

TEST(Explore, ShiftingSetpointLearnsAForwardModelAndFollowsThePlanWithIt) {
  Params p;
  auto e = make_explorer("shifting_setpoint", p);
  EXPECT_FALSE(e->supports(TaskKind::track));
  EXPECT_FALSE(e->gives_up());
  Linear c;
  e->begin_trial(c);
  // the first stage knows nothing: step 1's random actions, step 4's LQ cloud, each a one-step
  // action from (near) the state with the plant reset before it, then one controlled step
  const Step first = c.step();
  EXPECT_TRUE(e->step(c, first));
  EXPECT_GE(c.exploring, p.shift.random_actions + p.shift.lq_actions);
  EXPECT_EQ(c.controlled, 1);
  EXPECT_GE(c.resets, c.exploring);
  for (std::size_t k = 0; k + 1 < c.setpoint_of_action.size(); ++k) EXPECT_EQ(c.setpoint_of_action[k], 1);
  EXPECT_EQ(c.setpoint_of_action.back(), -1);
  // then it follows the plan: the torque it applies is the one the true inverse model gives
  // for the plan's acceleration, within a small fraction of the random actions' spread
  std::vector<double> err;
  for (int k = 0; k < 300; ++k) {
    const Step s = c.step();
    const Eigen::Vector2d want = c.torque_for(s.qdd_desired);
    const Eigen::Vector2d qd0 = c.qd();
    ASSERT_TRUE(e->step(c, s));
    const Eigen::Vector2d applied_qdd = (c.qd() - qd0) / c.dt();
    err.push_back((c.Minv.inverse() * applied_qdd + c.G * s.q + c.D * s.qd - want).norm());
  }
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 0.1 * p.shift.spread);
  EXPECT_LT(err[err.size() * 9 / 10], 0.3 * p.shift.spread);
  EXPECT_GT((c.q() - Eigen::Vector2d(0.3, -0.2)).norm(), 0.5);  // it went somewhere: towards (1, 1)
  EXPECT_LT((c.q() - Eigen::Vector2d(1.0, 1.0)).norm(), 0.3);
  // the forward model is local (a kernel width of 0.5): new territory brings clouds, but not at
  // every step, and a second trial over the same path finds the model confident nearly everywhere
  const int first_trial_setpoints = c.setpoints;
  const long first_trial_exploring = c.exploring;
  EXPECT_LT(first_trial_setpoints, 300 / 5);
  e->end_trial(c, "step_limit");
  c.set_state(Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d::Zero());
  e->begin_trial(c);
  for (int k = 0; k < 300; ++k) ASSERT_TRUE(e->step(c, c.step()));
  EXPECT_LE(c.setpoints - first_trial_setpoints, first_trial_setpoints / 4);
  EXPECT_LE(c.exploring - first_trial_exploring, first_trial_exploring / 4);
}

TEST(Explore, ShiftingSetpointBoundsAStageWhereTheModelIsNeverConfident) {
  Params p;
  auto e = make_explorer("shifting_setpoint", p);
  Linear c;
  c.theta = 0.0;  // nothing passes
  e->begin_trial(c);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(e->step(c, c.step()));
  // per stage: step 1, step 4, then max_rounds clouds of step 6, and the stage acts anyway
  const long per_stage = p.shift.random_actions + p.shift.lq_actions * (1 + p.shift.max_rounds);
  EXPECT_EQ(c.exploring, 3 * per_stage);
  EXPECT_EQ(c.controlled, 3);
  EXPECT_EQ(c.setpoints, 3);
  Params bad;
  bad.shift.width_q = 0;
  try {
    make_explorer("shifting_setpoint", bad);
    FAIL() << "a zero kernel width was accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("shift.width_q"), std::string::npos) << err.what();
  }
}

}  // namespace
