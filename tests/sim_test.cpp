// Plants against independent oracles: MuJoCo's arm2.xml, the ODE arm and the closed-form arm
// agree; the particle follows eq. 4.6 / 5.1; energy is conserved to the integrators' accuracy;
// bad input and diverging simulations are reported, not propagated.
#include <alm/io/atomic_file.hpp>
#include <alm/sim/mujoco_plant.hpp>
#include <alm/sim/ode_arm.hpp>
#include <alm/sim/particle.hpp>
#include <alm/sim/two_link_arm.hpp>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <thread>
#include <vector>

namespace {

using namespace alm::sim;
namespace fs = std::filesystem;

const std::string kArm2 = std::string(ALM_MODELS_DIR) + "/arm2.xml";

std::string sim_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

MujocoParams arm2(const std::optional<std::string>& integrator = std::nullopt) {
  MujocoParams p;
  p.model = kArm2;
  p.integrator = integrator;
  p.q0 = Eigen::VectorXd(ArmParams{}.q0);
  return p;
}

// A smooth torque sequence, held constant over each control step.
Eigen::VectorXd torque(double t) { return Eigen::Vector2d(3 * std::sin(3 * t) + 5, 1.5 * std::cos(5 * t)); }

Eigen::VectorXd run(Plant& p, double dt, double T, int substeps = 1) {
  p.reset();
  const long n = std::lround(T / dt);
  for (long k = 0; k < n; ++k)
    for (int j = 0; j < substeps; ++j) p.step(torque(k * dt), dt / substeps);
  return p.q();
}

TEST(Arm2, MujocoModelIsTheClosedFormArm) {
  MujocoPlant mj(arm2());
  const auto extracted = mj.two_link_params();
  ASSERT_TRUE(extracted.has_value()) << "arm2.xml is not recognised as a planar two-link arm";
  const ArmParams defaults;
  EXPECT_DOUBLE_EQ(extracted->l1, defaults.l1);
  EXPECT_DOUBLE_EQ(extracted->lc1, defaults.lc1);
  EXPECT_DOUBLE_EQ(extracted->lc2, defaults.lc2);
  EXPECT_DOUBLE_EQ(extracted->m1, defaults.m1);
  EXPECT_DOUBLE_EQ(extracted->m2, defaults.m2);
  EXPECT_NEAR(extracted->I1, defaults.I1, 1e-15);
  EXPECT_NEAR(extracted->I2, defaults.I2, 1e-15);
  EXPECT_DOUBLE_EQ(extracted->gravity, defaults.gravity);
  EXPECT_EQ(mj.dof(), 2);
  EXPECT_DOUBLE_EQ(mj.model_timestep(), 0.001);
}

// mj_inverse and the closed form agree to 1e-9 N m on random states.
TEST(Arm2, InverseDynamicsMatchesTheClosedForm) {
  MujocoPlant mj(arm2());
  const TwoLinkArm arm(*mj.two_link_params());
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-10, 10), acc(-50, 50);
  double worst = 0;
  for (int t = 0; t < 1000; ++t) {
    const Eigen::Vector2d q(angle(g), angle(g)), qd(rate(g), rate(g)), qdd(acc(g), acc(g));
    const Eigen::VectorXd a = mj.inverse_dynamics(q, qd, qdd);
    const Eigen::Vector2d b = arm.inverse_dynamics(q, qd, qdd);
    worst = std::max(worst, (a - b).cwiseAbs().maxCoeff());
    // forward and inverse dynamics are each other's inverse
    EXPECT_LT((arm.forward_dynamics(q, qd, b) - qdd).norm(), 1e-9);
  }
  std::printf("mj_inverse vs closed form: worst %.2e N m over 1000 states\n", worst);
  EXPECT_LE(worst, 1e-9);
  // gravity is configurable: without it a resting arm needs no torque
  MujocoParams flat = arm2();
  flat.gravity = 0.0;
  MujocoPlant mj0(flat);
  EXPECT_LT(mj0.inverse_dynamics(Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()).norm(), 1e-12);
}

// Planar recursive Newton-Euler (Featherstone's RNEA in the plane) for a chain of links in the
// x-z plane with hinges about -y: link i is l[i] long, of mass m[i], centre of mass r[i] along it
// and inertia I[i] about that centre; angles are relative, gravity g along -z. Gravity enters as
// an upward acceleration of the base. An oracle independent of MuJoCo for models/arm3.xml
// (whose joints' armature adds armature * qdd to each torque).
Eigen::VectorXd planar_rnea(const std::vector<double>& l, const std::vector<double>& m, const std::vector<double>& r, const std::vector<double>& I,
                            double g, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  const std::size_t n = l.size();
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a[0] * b[1] - a[1] * b[0]; };  // about -y
  std::vector<Eigen::Vector2d> p(n + 1), c(n), ac(n);  // joint positions, centres, centre accelerations
  std::vector<double> alpha(n);
  double phi = 0, omega = 0, al = 0;
  Eigen::Vector2d a_joint(0.0, g);  // the base accelerates upwards: gravity
  p[0].setZero();
  for (std::size_t i = 0; i < n; ++i) {
    phi += q[static_cast<Eigen::Index>(i)];
    omega += qd[static_cast<Eigen::Index>(i)];
    al += qdd[static_cast<Eigen::Index>(i)];
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi)), perp(-std::sin(phi), std::cos(phi));
    const Eigen::Vector2d du = al * perp - omega * omega * u;  // second derivative of u
    c[i] = p[i] + r[i] * u;
    p[i + 1] = p[i] + l[i] * u;
    ac[i] = a_joint + r[i] * du;
    a_joint += l[i] * du;
    alpha[i] = al;
  }
  Eigen::VectorXd tau(static_cast<Eigen::Index>(n));
  Eigen::Vector2d f_next = Eigen::Vector2d::Zero();  // force link i exerts on link i + 1
  double n_next = 0;
  for (std::size_t k = n; k-- > 0;) {
    const Eigen::Vector2d f = m[k] * ac[k] + f_next;  // Newton: force of link k - 1 on link k
    // Euler about the centre: n_k - n_{k+1} + (p_k - c_k) x f_k - (p_{k+1} - c_k) x f_{k+1} = I alpha
    const double nk = I[k] * alpha[k] + n_next - cross(p[k] - c[k], f) + cross(p[k + 1] - c[k], f_next);
    tau[static_cast<Eigen::Index>(k)] = nk;
    f_next = f;
    n_next = nk;
  }
  return tau;
}

TEST(Arm3, InverseDynamicsMatchesPlanarNewtonEuler) {
  MujocoParams p;
  p.model = std::string(ALM_MODELS_DIR) + "/arm3.xml";
  MujocoPlant mj(p);
  ASSERT_EQ(mj.dof(), 3);
  EXPECT_FALSE(mj.two_link_params().has_value());
  constexpr double kArmature = 0.02;  // kg m^2, every joint
  const std::vector<double> l{0.4, 0.35, 0.25}, m{1.5, 1.0, 0.5}, r{0.2, 0.175, 0.125};
  std::vector<double> I;
  for (std::size_t i = 0; i < 3; ++i) I.push_back(m[i] * l[i] * l[i] / 12);
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-10, 10), acc(-50, 50);
  double worst = 0;
  for (int t = 0; t < 1000; ++t) {
    const Eigen::Vector3d q(angle(g), angle(g), angle(g)), qd(rate(g), rate(g), rate(g)), qdd(acc(g), acc(g), acc(g));
    const Eigen::VectorXd oracle = planar_rnea(l, m, r, I, 9.81, q, qd, qdd) + kArmature * qdd;
    worst = std::max(worst, (mj.inverse_dynamics(q, qd, qdd) - oracle).cwiseAbs().maxCoeff());
  }
  std::printf("arm3: mj_inverse vs planar Newton-Euler: worst %.2e N m over 1000 states\n", worst);
  EXPECT_LE(worst, 1e-9);
  // the oracle is not vacuous: the two-link arm's closed form is the same computation
  const TwoLinkArm two(ArmParams{});
  const Eigen::Vector2d q2(0.3, -1.1), qd2(2.0, -3.0), qdd2(5.0, 7.0);
  const std::vector<double> l2{0.5, 0.5}, m2{1, 1}, r2{0.25, 0.25}, I2{1.0 / 48, 1.0 / 48};
  EXPECT_LT((planar_rnea(l2, m2, r2, I2, 9.81, q2, qd2, qdd2) - two.inverse_dynamics(q2, qd2, qdd2)).norm(), 1e-12);
  // and a wrong mass is seen
  const std::vector<double> heavier{1.5, 1.0, 0.6};
  const Eigen::Vector3d q(0.1, 0.2, 0.3), z = Eigen::Vector3d::Zero();
  EXPECT_GT((mj.inverse_dynamics(q, z, z) - planar_rnea(l, heavier, r, I, 9.81, q, z, z)).norm(), 0.05);
}

// The same torque sequence for 1 s. MuJoCo's integrators are the closed form's
// integrated the same way (RK4; semi-implicit Euler), so they agree to rounding. Against the
// exact solution of the same zero-order-hold input, the error falls as dt^4 for RK4 and as dt
// for MuJoCo's Euler and ODE's first-order step, which is what the tolerances below say.
TEST(Arm2, EnginesAgreeWithinTheirIntegratorsOrder) {
  const ArmParams A;
  const double T = 1.0;
  for (const double dt : {1e-3, 5e-4}) {
    MujocoParams rk4_params = arm2("rk4"), euler_params = arm2("euler");
    rk4_params.timestep = euler_params.timestep = dt;  // MuJoCo integrates at its own step
    MujocoPlant mj_rk4(rk4_params), mj_euler(euler_params);
    AnalyticArm rk4(A, Integrator::rk4), euler(A, Integrator::semi_implicit_euler);
    EXPECT_LT((run(mj_rk4, dt, T) - run(rk4, dt, T)).norm(), 1e-10) << "dt " << dt;
    EXPECT_LT((run(mj_euler, dt, T) - run(euler, dt, T)).norm(), 1e-10) << "dt " << dt;
  }
  auto error = [&](Plant& p, double dt) {
    AnalyticArm exact(A, Integrator::rk4);
    return (run(p, dt, T) - run(exact, dt, T, 50)).norm();
  };
  OdeArm ode(A);
  AnalyticArm rk4(A, Integrator::rk4), euler(A, Integrator::semi_implicit_euler);
  const double ode1 = error(ode, 1e-3), ode2 = error(ode, 5e-4);
  const double rk1 = error(rk4, 1e-3), rk2 = error(rk4, 5e-4);
  const double eu1 = error(euler, 1e-3), eu2 = error(euler, 5e-4);
  EXPECT_LT(ode1, 0.02);  // rad after 1 s at 1 ms: first order, C ~ 5 rad/s
  EXPECT_NEAR(ode1 / ode2, 2.0, 0.4) << ode1 << " " << ode2;
  EXPECT_LT(rk1, 1e-8);
  EXPECT_NEAR(rk1 / rk2, 16.0, 6.0) << rk1 << " " << rk2;
  EXPECT_NEAR(eu1 / eu2, 2.0, 0.4) << eu1 << " " << eu2;
}

// Unforced and undamped, the arm keeps its energy to its integrator's accuracy.
TEST(Arm2, UnforcedArmConservesEnergy) {
  ArmParams A;
  A.q0 = Eigen::Vector2d(0.3, 0.5);
  const TwoLinkArm model(A);
  const double E0 = model.energy(A.q0, A.qd0);
  auto drift = [&](Plant& p, double dt) {
    p.reset();
    double worst = 0;
    for (long k = 0; k < std::lround(5.0 / dt); ++k) {
      p.step(Eigen::Vector2d::Zero(), dt);
      worst = std::max(worst, std::abs(model.energy(p.q(), p.qd()) - E0));
    }
    return worst / std::abs(E0);
  };
  AnalyticArm rk4(A);
  MujocoParams mp = arm2("rk4");
  mp.q0 = Eigen::VectorXd(A.q0);
  MujocoPlant mj(mp);
  OdeArm ode(A);
  EXPECT_LT(drift(rk4, 1e-3), 1e-6);
  EXPECT_LT(drift(mj, 1e-3), 1e-6);
  const double ode1 = drift(ode, 1e-3), ode2 = drift(ode, 5e-4);
  EXPECT_LT(ode1, 0.1);         // first order: a few percent over 5 s at 1 ms...
  EXPECT_LT(ode2, 0.7 * ode1);  // ...and less with a smaller step
}

TEST(Arm2, ObservedAccelerationIsTheVelocityChange) {
  MujocoPlant mj(arm2("rk4"));
  const Eigen::VectorXd qd0 = mj.qd();
  mj.step(Eigen::Vector2d(1.0, -0.5), 1e-3);
  EXPECT_LT((mj.observed_acceleration() - (mj.qd() - qd0) / 1e-3).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(mj.time(), 1e-3);
  mj.reset();
  EXPECT_EQ(mj.time(), 0.0);
  EXPECT_LT((mj.q() - ArmParams{}.q0).norm(), 1e-15);
}

// A control step is a whole number of the model's integration steps with the torque held: the
// same state, bit for bit, as those steps one by one; the observed acceleration is the velocity
// change over the whole control step. A control step that is not a multiple is refused.
TEST(Mujoco, AControlStepIsWholeIntegrationStepsWithTheTorqueHeld) {
  MujocoPlant coarse(arm2("rk4")), fine(arm2("rk4"));
  ASSERT_EQ(coarse.integration_step(), 0.001);
  const Eigen::Vector2d tau(2.0, -0.7);
  for (int k = 0; k < 5; ++k) coarse.step(tau, 0.003);  // 0.003 / 0.001 is 2.9999999999999996
  Eigen::VectorXd qd_before;
  for (int k = 0; k < 15; ++k) {
    if (k == 12) qd_before = fine.qd();
    fine.step(tau, 0.001);
  }
  EXPECT_EQ(coarse.q(), fine.q());
  EXPECT_EQ(coarse.qd(), fine.qd());
  EXPECT_NEAR(coarse.time(), 0.015, 1e-15);
  EXPECT_LT((coarse.observed_acceleration() - (fine.qd() - qd_before) / 0.003).norm(), 1e-9);
  const Eigen::VectorXd q = coarse.q();
  for (const double dt : {0.0015, 0.0005}) {
    const std::string msg = sim_error([&] { coarse.step(tau, dt); });
    EXPECT_NE(msg.find("not a whole multiple of the plant's integration step 0.001 s"), std::string::npos) << msg;
  }
  EXPECT_EQ(coarse.q(), q);  // refused: nothing changed
  EXPECT_EQ(substeps(0.01, 0.001), 10);
  EXPECT_EQ(substeps(0.0105, 0.001), 0);
  EXPECT_EQ(substeps(0.001, 0.002), 0);
  EXPECT_EQ(Particle().integration_step(), 0.0);  // the particle takes any step
}

// M(q) from MuJoCo (mj_fullM, armature included) against the closed form of the two-link arm,
// and against the inverse dynamics' response to unit accelerations on the three-joint arm whose
// joints carry armature; the particle's is its mass.
TEST(Plants, MassMatrixIsTheResponseOfTheInverseDynamicsToAcceleration) {
  MujocoPlant mj(arm2());
  const TwoLinkArm arm(*mj.two_link_params());
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  MujocoParams p3;
  p3.model = std::string(ALM_MODELS_DIR) + "/arm3.xml";
  const MujocoPlant arm3(p3);
  for (int t = 0; t < 50; ++t) {
    const Eigen::Vector2d q(angle(g), angle(g));
    EXPECT_LT((mj.mass_matrix(q) - arm.mass_matrix(q)).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Vector3d q3(angle(g), angle(g), angle(g));
    const Eigen::MatrixXd M = arm3.mass_matrix(q3);
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    for (int j = 0; j < 3; ++j) {
      const Eigen::VectorXd column = arm3.inverse_dynamics(q3, zero, Eigen::Vector3d::Unit(j)) - arm3.inverse_dynamics(q3, zero, zero);
      EXPECT_LT((M.col(j) - column).cwiseAbs().maxCoeff(), 1e-12);
    }
    EXPECT_GE(M(2, 2), 0.02);  // the wrist's armature is in it
  }
  ParticleParams pp;
  pp.mass = 2.5;
  EXPECT_DOUBLE_EQ(Particle(pp).mass_matrix(Eigen::VectorXd::Constant(1, 0.3))(0, 0), 2.5);
  EXPECT_NE(sim_error([&] { mj.mass_matrix(Eigen::Vector3d::Zero()); }).find("entries"), std::string::npos);
}

TEST(Arm2, TorqueLimitsSaturate) {
  ArmParams A;
  A.torque_limit = Eigen::Vector2d(2.0, 1.0);
  AnalyticArm arm(A);
  arm.step(Eigen::Vector2d(10, -10), 1e-3);
  EXPECT_EQ(arm.applied_torque(), Eigen::VectorXd(Eigen::Vector2d(2.0, -1.0)));
}

// The particle's inverse dynamics is eq. 5.1, its step eq. 4.6 with Euler.
TEST(Particle, FollowsEq46AndEq51) {
  ParticleParams p;
  p.mass = 2.0;
  p.drag = 0.3;
  Particle particle(p);
  std::mt19937_64 g(2);
  std::uniform_real_distribution<double> x(-6, 6), v(-3, 3), a(-5, 5);
  for (int t = 0; t < 200; ++t) {
    const double xi = x(g), vi = v(g), ai = a(g);
    const double slope = (8 - 8 * xi) * std::exp(-(1 - xi) * (1 - xi)) + std::cos(xi);
    const double u =
        particle.inverse_dynamics(Eigen::VectorXd::Constant(1, xi), Eigen::VectorXd::Constant(1, vi), Eigen::VectorXd::Constant(1, ai))[0];
    EXPECT_NEAR(u, 2.0 * ai + slope + 0.3 * vi, 1e-12);
    // stepping with that thrust produces that acceleration, as a robot would observe it
    particle.set_state(Eigen::VectorXd::Constant(1, xi), Eigen::VectorXd::Constant(1, vi));
    particle.step(Eigen::VectorXd::Constant(1, u), 0.01);
    EXPECT_NEAR(particle.observed_acceleration()[0], ai, 1e-9);
    EXPECT_NEAR(particle.q()[0], xi + 0.01 * vi, 1e-12);  // explicit Euler
  }
  EXPECT_EQ(Particle().q()[0], -6.0);  // the thesis's start
}

TEST(Particle, FormulaSurfacesAndTheirNumericSlopeAgreeWithTheAnalyticOne) {
  const Surface analytic;                        // default f and f'
  const Surface numeric(Surface::kDefault, "");  // f' by muParser's difference
  for (double x = -7; x <= 7; x += 0.137) {
    const double h = 4 * std::exp(-(1 - x) * (1 - x)) + std::sin(x);
    EXPECT_NEAR(analytic.height(x), h, 1e-12);
    EXPECT_NEAR(numeric.slope(x), analytic.slope(x), 1e-6) << "x = " << x;
  }
  const Surface bowl("0.5*x^2", "");
  EXPECT_NEAR(bowl.slope(1.7), 1.7, 1e-6);
  ParticleParams p;
  p.surface = "0.5*x^2";
  p.slope = "";
  Particle other(p);
  EXPECT_NEAR(other.inverse_dynamics(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1))[0], 2.0, 1e-6);
}

// A model whose geoms can never touch has MuJoCo's contact pass switched off (nothing to find, at
// every step and every inverse-dynamics call); a model that can touch keeps it, and touches.
TEST(Mujoco, ContactsAreSkippedOnlyWhereNothingCanTouch) {
  const fs::path dir = fs::temp_directory_path() / ("alm_sim_contacts." + std::to_string(::getpid()));
  fs::create_directories(dir);
  // a pendulum swinging its ball through a floor: the floor's contype decides whether it stops it
  auto pendulum = [&](const std::string& name, const std::string& floor_bits) {
    const std::string path = (dir / name).string();
    alm::io::write_atomically(path, "<mujoco><option timestep='0.001'/><worldbody>"
                                    "<geom type='plane' size='1 1 0.1' pos='0 0 -0.45' " + floor_bits + "/>"
                                    "<body pos='0 0 0'><joint name='j' type='hinge' axis='0 1 0'/>"
                                    "<geom type='sphere' size='0.1' pos='0.5 0 0' mass='1'/></body></worldbody>"
                                    "<actuator><motor joint='j'/></actuator></mujoco>");
    MujocoParams p;
    p.model = path;
    p.q0 = Eigen::VectorXd::Zero(1);
    return std::make_unique<MujocoPlant>(p);
  };
  auto solid = pendulum("solid.xml", ""), ghost = pendulum("ghost.xml", "contype='0' conaffinity='0'");
  EXPECT_EQ(solid->model()->opt.disableflags & mjDSBL_CONTACT, 0);
  EXPECT_NE(ghost->model()->opt.disableflags & mjDSBL_CONTACT, 0);
  // the ball falls from the horizontal (the angle about +y grows); the floor 0.45 m down meets it
  // at asin(0.35 / 0.5) = 0.78 rad, the bottom of the swing is at pi/2
  double solid_max = 0, ghost_max = 0;
  for (int k = 0; k < 1000; ++k) {
    solid->step(Eigen::VectorXd::Zero(1), 1e-3);
    ghost->step(Eigen::VectorXd::Zero(1), 1e-3);
    solid_max = std::max(solid_max, solid->q()[0]);
    ghost_max = std::max(ghost_max, ghost->q()[0]);
  }
  EXPECT_LT(solid_max, 0.85);
  EXPECT_GT(ghost_max, 2.0);  // through the floor and up the other side
  // the shipped arm of visual-only capsules makes no contact
  MujocoParams arm;
  arm.model = std::string(ALM_MODELS_DIR) + "/arm7.xml";
  EXPECT_NE(MujocoPlant(arm).model()->opt.disableflags & mjDSBL_CONTACT, 0);
  fs::remove_all(dir);
}

TEST(BadInput, ClearErrorsNameTheProblem) {
  MujocoParams missing;
  missing.model = "/nonexistent/robot.xml";
  EXPECT_NE(sim_error([&] { MujocoPlant p(missing); }).find("does not exist"), std::string::npos);

  const fs::path dir = fs::temp_directory_path() / ("alm_sim_test." + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string broken = (dir / "broken.xml").string(), passive = (dir / "passive.xml").string();
  alm::io::write_atomically(broken, "<mujoco><worldbody><body><joint type='hinge'/></body></worldbody>");
  alm::io::write_atomically(passive,
                            "<mujoco><worldbody><body><joint type='hinge' axis='0 1 0'/>"
                            "<inertial pos='0 0 0' mass='1' diaginertia='1 1 1'/></body></worldbody></mujoco>");
  MujocoParams p;
  p.model = broken;
  EXPECT_NE(sim_error([&] { MujocoPlant x(p); }).find("cannot load"), std::string::npos);
  p.model = passive;
  EXPECT_NE(sim_error([&] { MujocoPlant x(p); }).find("no actuators"), std::string::npos);
  fs::remove_all(dir);

  MujocoParams bad_int = arm2("verlet");
  EXPECT_NE(sim_error([&] { MujocoPlant x(bad_int); }).find("integrator"), std::string::npos);

  ParticleParams pp;
  pp.surface = "4*exp(-(1-x)^2";
  EXPECT_NE(sim_error([&] { Particle x(pp); }).find("does not parse"), std::string::npos);
  pp.surface = "sin(y)";
  EXPECT_NE(sim_error([&] { Particle x(pp); }).find("sin(y)"), std::string::npos);
  pp = {};
  pp.mass = 0;
  EXPECT_NE(sim_error([&] { Particle x(pp); }).find("mass"), std::string::npos);
  pp = {};
  pp.drag = -1;
  EXPECT_NE(sim_error([&] { Particle x(pp); }).find("drag"), std::string::npos);
  ArmParams ap;
  ap.m2 = -1;
  EXPECT_NE(sim_error([&] { AnalyticArm x(ap); }).find("m2"), std::string::npos);

  Particle particle;
  EXPECT_NE(sim_error([&] { particle.step(Eigen::VectorXd::Constant(1, 1.0), 0.0); }).find("time step"), std::string::npos);
  EXPECT_NE(sim_error([&] { particle.step(Eigen::VectorXd::Constant(1, 1.0), -0.01); }).find("time step"), std::string::npos);
  EXPECT_NE(sim_error([&] { particle.step(Eigen::VectorXd::Constant(1, NAN), 0.01); }).find("not finite"), std::string::npos);
  EXPECT_NE(sim_error([&] { particle.step(Eigen::VectorXd::Zero(2), 0.01); }).find("entries"), std::string::npos);
  EXPECT_EQ(particle.q()[0], -6.0);  // refused steps changed nothing
  EXPECT_EQ(particle.time(), 0.0);
  MujocoPlant mj(arm2());
  EXPECT_THROW(mj.step(Eigen::Vector2d(NAN, 0), 1e-3), Error);
  EXPECT_THROW(mj.inverse_dynamics(Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Eigen::VectorXd::Zero(3)), Error);
}

TEST(Divergence, IsDetectedAndTheStateRestored) {
  // MuJoCo: a torque of 1e300 N m makes qacc non-finite; MuJoCo warns, ALM reports.
  MujocoPlant mj(arm2());
  const Eigen::VectorXd q0 = mj.q();
  const std::string msg = sim_error([&] { mj.step(Eigen::Vector2d(1e300, -1e300), 1e-3); });
  EXPECT_NE(msg.find("diverged"), std::string::npos) << msg;
  EXPECT_TRUE(mj.q().allFinite());
  EXPECT_EQ(mj.q(), q0);
  // The particle on a surface with a pole: the slope is infinite at x = 1.
  ParticleParams pp;
  pp.surface = "1/(x-1)";
  pp.slope = "-1/(x-1)^2";
  pp.x0 = 1.0;
  Particle particle(pp);
  EXPECT_NE(sim_error([&] { particle.step(Eigen::VectorXd::Zero(1), 0.01); }).find("diverged"), std::string::npos);
  EXPECT_EQ(particle.q()[0], 1.0);
  // ODE: an absurd torque.
  OdeArm ode;
  EXPECT_NE(sim_error([&] { ode.step(Eigen::Vector2d(1e308, 1e308), 1e-3); }).find("diverged"), std::string::npos);
  EXPECT_TRUE(ode.q().allFinite());
}

// const means thread-safe for plants as for the learner. Four threads ask for the
// inverse dynamics of MuJoCo's arm and of a formula surface at once; every answer equals the
// one computed alone (MuJoCo's scratch data and muParser's variable used to be shared unguarded).
TEST(Threads, ConstCallsMayRunAtOnce) {
  MujocoParams mp;
  mp.model = std::string(ALM_MODELS_DIR) + "/arm3.xml";
  const MujocoPlant arm(mp);
  ParticleParams pp;
  pp.surface = "4*exp(-(1-x)^2)+sin(x)";
  pp.slope = "";  // muParser's numeric derivative: the variable is written twice per call
  const Particle particle(pp);
  std::vector<Eigen::Vector3d> q(400), qd(400), qdd(400);
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (std::size_t k = 0; k < q.size(); ++k) q[k] = {u(g), u(g), u(g)}, qd[k] = {u(g), u(g), u(g)}, qdd[k] = {u(g), u(g), u(g)};
  std::vector<Eigen::VectorXd> alone_arm, alone_particle;
  auto one = [](double v) { return Eigen::VectorXd::Constant(1, v); };
  for (std::size_t k = 0; k < q.size(); ++k) {
    alone_arm.push_back(arm.inverse_dynamics(q[k], qd[k], qdd[k]));
    alone_particle.push_back(particle.inverse_dynamics(one(q[k][0]), one(qd[k][0]), one(qdd[k][0])));
  }
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 20; ++round)
        for (std::size_t k = 0; k < q.size(); ++k) {
          wrong[t] += arm.inverse_dynamics(q[k], qd[k], qdd[k]) != alone_arm[k];
          wrong[t] += particle.inverse_dynamics(one(q[k][0]), one(qd[k][0]), one(qdd[k][0])) != alone_particle[k];
        }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
}

}  // namespace
