// Trajectories meet their boundary conditions; PID respects its limits; with the true inverse
// dynamics as the model, computed-torque control takes the particle from x = -6 to x = 6 and
// tracks a minimum-jerk arm movement.
#include <alm/control/bang_bang.hpp>
#include <alm/control/computed_torque.hpp>
#include <alm/control/min_jerk.hpp>
#include <alm/control/pid.hpp>
#include <alm/sim/mujoco_plant.hpp>
#include <alm/sim/particle.hpp>
#include <alm/sim/two_link_arm.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace {

using namespace alm::control;
namespace sim = alm::sim;

TEST(BangBang, MeetsItsBoundaryConditions) {
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> x(-10, 10), v(-3, 3), T(0.1, 20);
  for (int t = 0; t < 2000; ++t) {
    const double x0 = x(g), v0 = v(g), xg = x(g), vg = v(g), dur = T(g);
    const auto b = BangBang::plan(x0, v0, xg, vg, dur);
    const double scale = 1 + std::abs(xg) + std::abs(x0) + std::abs(v0) * dur;
    EXPECT_NEAR(b.position(0), x0, 1e-12);
    EXPECT_NEAR(b.velocity(0), v0, 1e-12);
    EXPECT_NEAR(b.position(dur), xg, 1e-9 * scale) << "case " << t;
    EXPECT_NEAR(b.velocity(dur), vg, 1e-9 * (1 + std::abs(vg) + std::abs(v0))) << "case " << t;
    EXPECT_GE(b.s, 0.0);
    EXPECT_LE(b.s, dur);
    // one switch: +a then -a, and the velocity is the integral of the acceleration
    const double h = 1e-6 * dur, tm = 0.37 * dur;
    EXPECT_NEAR((b.position(tm + h) - b.position(tm - h)) / (2 * h), b.velocity(tm), 1e-5 * scale);
    EXPECT_EQ(b.acceleration(0.0), b.s > 0 ? b.a : -b.a);
  }
}

TEST(BangBang, RestToRestSwitchesHalfWayWithTheSmallestAcceleration) {
  const auto b = BangBang::plan(-6, 0, 6, 0, 4);
  EXPECT_DOUBLE_EQ(b.s, 2.0);
  EXPECT_DOUBLE_EQ(b.a, 4 * 12.0 / 16);  // 4 dx / T^2, the least peak acceleration over [0, T]
  EXPECT_THROW(BangBang::plan(0, 0, 1, 0, 0), std::invalid_argument);
  EXPECT_THROW(BangBang::plan(0, NAN, 1, 0, 1), std::invalid_argument);
  // The plan is the bang-bang that meets both boundary conditions: from (0, 1), a for s, then
  // -a, ends at (5, -1) at T = 3. A bang-bang that reaches vg with another switch time s needs
  // a = dv / (2 s - T) and then misses xg: every other switch time on a 0.05 s grid misses it
  // by more than a millimetre.
  const auto c = BangBang::plan(0, 1, 5, -1, 3);
  EXPECT_NEAR(c.position(3), 5.0, 1e-9);
  EXPECT_NEAR(c.velocity(3), -1.0, 1e-9);
  int others = 0;
  for (double s = 0.05; s < 3; s += 0.05) {
    if (std::abs(2 * s - 3) < 1e-9 || std::abs(s - c.s) < 0.01) continue;
    BangBang other = c;
    other.s = s;
    other.a = -2.0 / (2 * s - 3);  // reaches vg at T
    EXPECT_NEAR(other.velocity(3), -1.0, 1e-9) << s;
    EXPECT_GT(std::abs(other.position(3) - 5.0), 1e-3) << "switch at " << s << " also meets xg";
    ++others;
  }
  EXPECT_GT(others, 50);
}

TEST(MinJerk, MeetsItsBoundaryConditionsWithABellShapedVelocity) {
  const std::vector<Eigen::VectorXd> w = {Eigen::Vector2d(-M_PI / 2, 0), Eigen::Vector2d(0, M_PI / 2), Eigen::Vector2d(-1, 0.3)};
  const double dt = 1e-3;
  const auto traj = min_jerk(w, {2.0, 1.5}, dt);
  ASSERT_EQ(traj.size(), 3501u);
  EXPECT_LT((traj.front().q - w[0]).norm(), 1e-15);
  EXPECT_LT((traj[2000].q - w[1]).norm(), 1e-12);
  EXPECT_LT((traj.back().q - w[2]).norm(), 1e-12);
  for (std::size_t k : {std::size_t{0}, std::size_t{2000}, traj.size() - 1}) {
    EXPECT_LT(traj[k].qd.norm(), 1e-12);
    EXPECT_LT(traj[k].qdd.norm(), 1e-9);
  }
  // peak velocity at mid-segment: 1.875 dq / T
  EXPECT_NEAR(traj[1000].qd[0], 1.875 * (M_PI / 2) / 2.0, 1e-9);
  for (std::size_t k = 1; k + 1 < traj.size(); ++k) {
    if (k == 2000) continue;
    const Eigen::VectorXd fd_v = (traj[k + 1].q - traj[k - 1].q) / (2 * dt);
    const Eigen::VectorXd fd_a = (traj[k + 1].qd - traj[k - 1].qd) / (2 * dt);
    ASSERT_LT((fd_v - traj[k].qd).norm(), 1e-5) << k;
    ASSERT_LT((fd_a - traj[k].qdd).norm(), 1e-3) << k;
  }
  EXPECT_THROW(min_jerk({w[0]}, {}, dt), std::invalid_argument);
  EXPECT_THROW(min_jerk(w, {1.0}, dt), std::invalid_argument);
  EXPECT_THROW(min_jerk(w, {1.0, -1.0}, dt), std::invalid_argument);
  EXPECT_THROW(min_jerk({w[0], Eigen::Vector3d::Zero()}, {1.0}, dt), std::invalid_argument);
}

TEST(Pid, RespectsOutputAndIntegralLimits) {
  PidGains g = PidGains::uniform(2, 10, 5, 1);
  g.integral_limit = Eigen::Vector2d(0.1, 100);
  g.output_limit = Eigen::Vector2d(100, 3);
  Pid pid(g);
  Eigen::VectorXd u;
  for (int k = 0; k < 1000; ++k) u = pid.update(Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(pid.integral()[0], 0.1);    // clamped
  EXPECT_NEAR(pid.integral()[1], 10.0, 1e-9);  // 1000 steps of 0.01
  EXPECT_DOUBLE_EQ(u[0], 10 + 5 * 0.1);
  EXPECT_DOUBLE_EQ(u[1], 3.0);  // saturated
  pid.reset();
  EXPECT_EQ(pid.update(Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), 0.01).norm(), 0.0);
  PidGains bad = g;
  bad.kp[0] = -1;
  EXPECT_THROW(Pid{bad}, std::invalid_argument);
  bad = g;
  bad.kd.resize(3);
  EXPECT_THROW(Pid{bad}, std::invalid_argument);
}

// The composite controller's form, u = u_ff + Kp e + Kd edot: the feedforward is added first (the
// sum the experiment's steps were recorded with), the output limit applies to the whole, and
// without limits a NaN feedforward is passed on, not clamped into a finite torque.
TEST(Pid, AddsAFeedforwardFirstAndLimitsTheWhole) {
  Pid pid(PidGains::uniform(2, 10, 0, 1));
  const Eigen::Vector2d ff(0.1, 1e16), e(0.3, 0.1), ed(-0.2, 1.0);  // joint 1: 1e16 + 1 + 1
  const Eigen::VectorXd u = pid.update(ff, e, ed, 0.01);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(u[i], (ff[i] + 10 * e[i]) + 1 * ed[i]);  // bit for bit, in this order
  EXPECT_NE(u[1], ff[1] + (10 * e[1] + 1 * ed[1]));                              // the other order differs here
  EXPECT_TRUE(std::isnan(pid.update(Eigen::Vector2d(NAN, 0), e, ed, 0.01)[0]));
  PidGains g = PidGains::uniform(2, 10, 0, 1);
  g.output_limit = Eigen::Vector2d(5, 5);
  Pid limited(g);
  EXPECT_DOUBLE_EQ(limited.update(Eigen::Vector2d(4, -4), e, ed, 0.01)[0], 5.0);
  EXPECT_DOUBLE_EQ(limited.update(Eigen::Vector2d(4, -4), e, ed, 0.01)[1], -4 + 1 + 1.0);
  EXPECT_THROW(limited.update(Eigen::Vector3d(0, 0, 0), e, ed, 0.01), std::invalid_argument);
}

// The thesis's particle task with the true model: x = -6 to (6, 0), bang-bang
// re-planned at every step over the remaining time (at least 0.5 s), open-loop computed torque.
TEST(ComputedTorque, TrueModelBringsTheParticleToTheGoal) {
  sim::Particle particle;
  ComputedTorque ct([&](const auto& q, const auto& qd, const auto& qdd) { return particle.inverse_dynamics(q, qd, qdd); }, CompositeMode::open_loop);
  const double dt = 0.01, T = 10.0;
  for (int k = 0; k < 1200; ++k) {
    const double t = k * dt;
    const auto plan = BangBang::plan(particle.q()[0], particle.qd()[0], 6.0, 0.0, std::max(T - t, 0.5));
    const Eigen::VectorXd qdd_d = Eigen::VectorXd::Constant(1, plan.acceleration(0.0));
    particle.step(ct.control(particle.q(), particle.qd(), {}, {}, qdd_d, dt), dt);
  }
  const double x_err = std::abs(particle.q()[0] - 6.0), v_err = std::abs(particle.qd()[0]);
  std::printf("particle: |x - 6| = %.2e m, |xdot| = %.2e m/s after 12 s\n", x_err, v_err);
  EXPECT_LT(x_err, 1e-3);
  EXPECT_LT(v_err, 1e-3);
}

// The MuJoCo arm tracks a minimum-jerk movement with the true model, in each of the three modes
// of thesis section 2.1.2.
TEST(ComputedTorque, TrueModelTracksAMinimumJerkArmMovement) {
  sim::MujocoParams mp;
  mp.model = std::string(ALM_MODELS_DIR) + "/arm2.xml";
  mp.q0 = Eigen::VectorXd(sim::ArmParams{}.q0);
  const double dt = 1e-3;
  const auto traj = min_jerk({Eigen::Vector2d(-M_PI / 2, 0), Eigen::Vector2d(0, M_PI / 2), Eigen::Vector2d(-M_PI / 2, 0)}, {1.5, 1.5}, dt);
  for (const auto mode : {CompositeMode::open_loop, CompositeMode::composite, CompositeMode::computed_torque}) {
    sim::MujocoPlant arm(mp);
    const sim::TwoLinkArm truth(*arm.two_link_params());
    std::optional<PidGains> gains;
    if (mode == CompositeMode::composite) gains = PidGains::uniform(2, 50, 0, 5);    // N m / rad, N m s / rad
    if (mode == CompositeMode::computed_torque) gains = PidGains::uniform(2, 100, 0, 20);  // 1/s^2, 1/s
    ComputedTorque ct([&](const auto& q, const auto& qd, const auto& qdd) -> Eigen::VectorXd { return truth.inverse_dynamics(q, qd, qdd); }, mode,
                      gains);
    double sq = 0, worst = 0;
    for (std::size_t k = 0; k + 1 < traj.size(); ++k) {
      const auto& p = traj[k];
      arm.step(ct.control(arm.q(), arm.qd(), p.q, p.qd, p.qdd, dt), dt);
      const double e = (arm.q() - traj[k + 1].q).norm();
      sq += e * e;
      worst = std::max(worst, e);
    }
    const double rmse = std::sqrt(sq / static_cast<double>(traj.size() - 1));
    std::printf("arm, mode %d: tracking RMSE %.2e rad, worst %.2e rad\n", static_cast<int>(mode), rmse, worst);
    // Open loop has no feedback: the zero-order hold of the torques makes it drift (first order
    // in dt); with feedback the error stays at the level of that hold.
    const bool open = mode == CompositeMode::open_loop;
    EXPECT_LT(rmse, open ? 2e-2 : 1e-3);
    EXPECT_LT(worst, open ? 3e-2 : 2e-3);
  }
}

// The composite law is written once (composite.hpp): the model is asked at the actual state and
// the desired acceleration, and its torque is summed with the low-gain PD; the allocation-free
// form and ComputedTorque's composite mode give the same torque, bit for bit.
TEST(Composite, AsksTheModelAtTheActualStateAndAddsTheFeedback) {
  const Eigen::Vector2d q(0.1, -0.2), qd(0.3, 0.4), q_d(0.15, -0.1), qd_d(0.2, 0.5), qdd_d(1.0, -2.0);
  Eigen::VectorXd asked_q, asked_qd, asked_qdd;
  const auto model = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& c) -> Eigen::VectorXd {
    asked_q = a, asked_qd = b, asked_qdd = c;
    return Eigen::Vector2d(3.0 * a[0] + c[0], b[1] - c[1]);
  };
  const PidGains g = PidGains::pd(2, {40.0, 20.0}, {4.0});
  ComputedTorque ct(model, CompositeMode::composite, g);
  const Eigen::VectorXd tau = ct.control(q, qd, q_d, qd_d, qdd_d, 1e-3);
  EXPECT_EQ(asked_q, Eigen::VectorXd(q));  // not q_d: the bound the trust rule reads is the one at q
  EXPECT_EQ(asked_qd, Eigen::VectorXd(qd));
  EXPECT_EQ(asked_qdd, Eigen::VectorXd(qdd_d));
  const Eigen::Vector2d e = q_d - q, ed = qd_d - qd, model_tau(3.0 * q[0] + qdd_d[0], qd[1] - qdd_d[1]);
  EXPECT_DOUBLE_EQ(tau[0], model_tau[0] + 40.0 * e[0] + 4.0 * ed[0]);
  EXPECT_DOUBLE_EQ(tau[1], model_tau[1] + 20.0 * e[1] + 4.0 * ed[1]);
  Composite c(g);
  Eigen::VectorXd into(2);
  c.control(model_tau, e, ed, 1e-3, into);
  EXPECT_EQ(into, tau);
  EXPECT_EQ(Composite(g).control(model_tau, e, ed, 1e-3), tau);
  // an output limit bounds the summed torque
  PidGains limited = g;
  limited.output_limit = Eigen::Vector2d(0.5, 0.5);
  Composite(limited).control(model_tau, e, ed, 1e-3, into);
  EXPECT_LE(into.cwiseAbs().maxCoeff(), 0.5);
}

}  // namespace
