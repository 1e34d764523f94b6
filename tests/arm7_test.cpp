// The 7-DOF arm (models/arm7.xml, the Franka Emika Panda's published parameters) against
// independent oracles: a spatial recursive Newton-Euler computation from the numbers in the
// MJCF file itself (read here with pugixml, not through MuJoCo's compiler), the forward/inverse
// identity with friction and limits on, and the inverse kinematics that turn the tip's
// Cartesian paths into joint movements.
#include <alm/control/cartesian.hpp>
#include <alm/io/atomic_file.hpp>
#include <alm/sim/ik.hpp>
#include <alm/sim/mujoco_plant.hpp>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <pugixml.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using namespace alm::sim;

const std::string kArm7 = std::string(ALM_MODELS_DIR) + "/arm7.xml";
const Eigen::VectorXd kReady = (Eigen::VectorXd(7) << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4).finished();

std::vector<double> numbers(const char* text) {
  std::vector<double> v;
  std::istringstream in(text ? text : "");
  for (double x; in >> x;) v.push_back(x);
  return v;
}

// One link of the chain as the MJCF file states it.
MujocoParams params() {
  MujocoParams p;
  p.model = kArm7;
  return p;
}

struct Link {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();      // in the parent's frame
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();  // the parent's frame to this one
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in this frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, in this frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    // the joint's, in this frame
  double mass = 0;
};

std::vector<Link> read_chain(const std::string& path) {
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_file(path.c_str()));
  std::vector<Link> chain;
  for (pugi::xml_node b = doc.child("mujoco").child("worldbody").child("body"); b; b = b.child("body")) {
    Link l;
    if (auto p = numbers(b.attribute("pos").value()); p.size() == 3) l.pos = Eigen::Vector3d(p[0], p[1], p[2]);
    if (auto q = numbers(b.attribute("quat").value()); q.size() == 4)
      l.rot = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    const pugi::xml_node in = b.child("inertial");
    l.mass = in.attribute("mass").as_double();
    const auto c = numbers(in.attribute("pos").value());
    l.com = Eigen::Vector3d(c[0], c[1], c[2]);
    const auto f = numbers(in.attribute("fullinertia").value());  // Ixx Iyy Izz Ixy Ixz Iyz
    l.inertia << f[0], f[3], f[4], f[3], f[1], f[5], f[4], f[5], f[2];
    chain.push_back(l);
  }
  return chain;
}

// Newton-Euler in the world frame (Luh, Walker & Paul 1980): velocities and accelerations out
// along the chain, forces and moments back; gravity as an upward acceleration of the base.
Eigen::VectorXd rnea(const std::vector<Link>& chain, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, double g) {
  const std::size_t n = chain.size();
  std::vector<Eigen::Matrix3d> R(n);
  std::vector<Eigen::Vector3d> p(n), z(n), w(n), dw(n), a(n), rc(n), F(n), N(n);
  Eigen::Matrix3d Rp = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pp = Eigen::Vector3d::Zero(), wp = Eigen::Vector3d::Zero(), dwp = Eigen::Vector3d::Zero(), ap(0, 0, g);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const Link& l = chain[i];
    p[i] = pp + Rp * l.pos;
    const Eigen::Matrix3d Rj = Eigen::AngleAxisd(q[k], l.axis).toRotationMatrix();
    R[i] = Rp * l.rot * Rj;
    z[i] = R[i] * l.axis;
    const Eigen::Vector3d r = p[i] - pp;
    a[i] = ap + dwp.cross(r) + wp.cross(wp.cross(r));
    w[i] = wp + z[i] * qd[k];
    dw[i] = dwp + z[i] * qdd[k] + wp.cross(z[i] * qd[k]);
    rc[i] = R[i] * l.com;
    const Eigen::Vector3d ac = a[i] + dw[i].cross(rc[i]) + w[i].cross(w[i].cross(rc[i]));
    const Eigen::Matrix3d Iw = R[i] * l.inertia * R[i].transpose();
    F[i] = l.mass * ac;
    N[i] = Iw * dw[i] + w[i].cross(Iw * w[i]);
    Rp = R[i], pp = p[i], wp = w[i], dwp = dw[i], ap = a[i];
  }
  Eigen::VectorXd tau(static_cast<Eigen::Index>(n));
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
  for (std::size_t i = n; i-- > 0;) {
    const Eigen::Vector3d child = i + 1 < n ? Eigen::Vector3d(p[i + 1] - p[i]) : Eigen::Vector3d::Zero();
    m = N[i] + rc[i].cross(F[i]) + m + child.cross(f);
    f = F[i] + f;
    tau[static_cast<Eigen::Index>(i)] = z[i].dot(m);
  }
  return tau;
}

struct Model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  explicit Model(const std::string& path) {
    char err[512] = "";
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    EXPECT_NE(m, nullptr) << err;
    d = mj_makeData(m);
  }
  ~Model() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  Eigen::VectorXd inverse(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
    for (int i = 0; i < m->nv; ++i) d->qpos[i] = q[i], d->qvel[i] = qd[i], d->qacc[i] = qdd[i];
    mj_inverse(m, d);
    return Eigen::Map<const Eigen::VectorXd>(d->qfrc_inverse, m->nv);
  }
};

struct State {
  Eigen::VectorXd q, qd, qdd;
};

std::vector<State> random_states(const Eigen::MatrixX2d& range, int count, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, 1), rate(-2, 2), acc(-10, 10);
  std::vector<State> out;
  for (int k = 0; k < count; ++k) {
    State s{Eigen::VectorXd(7), Eigen::VectorXd(7), Eigen::VectorXd(7)};
    for (int j = 0; j < 7; ++j) {
      // inside the range, away from its ends (the limit constraints stay inactive)
      const double lo = range(j, 0), hi = range(j, 1), margin = 0.05 * (hi - lo);
      s.q[j] = lo + margin + (hi - lo - 2 * margin) * u(g);
      s.qd[j] = rate(g);
      s.qdd[j] = acc(g);
    }
    out.push_back(s);
  }
  return out;
}

TEST(Arm7, InverseDynamicsMatchesNewtonEulerFromTheFile) {
  MujocoPlant plant(params());
  ASSERT_EQ(plant.dof(), 7);
  const std::vector<Link> chain = read_chain(kArm7);
  ASSERT_EQ(chain.size(), 7u);
  Model rigid(kArm7);
  rigid.m->opt.disableflags |= mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT;
  Model plain(kArm7);  // and without armature and damping: the rigid-body textbook case
  plain.m->opt.disableflags |= mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT;
  for (int i = 0; i < plain.m->nv; ++i) plain.m->dof_armature[i] = plain.m->dof_damping[i] = 0;
  // the file's joint terms: armature and damping, 0.1 and 0.5 on joints 1-4, 0.05 and 0.2 on 5-7
  const Eigen::VectorXd armature = (Eigen::VectorXd(7) << 0.1, 0.1, 0.1, 0.1, 0.05, 0.05, 0.05).finished();
  const Eigen::VectorXd damping = (Eigen::VectorXd(7) << 0.5, 0.5, 0.5, 0.5, 0.2, 0.2, 0.2).finished();
  double worst = 0, worst_joint_terms = 0, largest = 0;
  for (const State& s : random_states(plant.joint_ranges(), 1000, 7)) {
    const Eigen::VectorXd oracle = rnea(chain, s.q, s.qd, s.qdd, 9.81);
    worst = std::max(worst, (plain.inverse(s.q, s.qd, s.qdd) - oracle).cwiseAbs().maxCoeff());
    const Eigen::VectorXd with = oracle + armature.cwiseProduct(s.qdd) + damping.cwiseProduct(s.qd);
    worst_joint_terms = std::max(worst_joint_terms, (rigid.inverse(s.q, s.qd, s.qdd) - with).cwiseAbs().maxCoeff());
    largest = std::max(largest, oracle.cwiseAbs().maxCoeff());
  }
  // the same oracle on MuJoCo's compiled inertias (principal moments and axes)
  std::vector<Link> compiled = chain;
  for (int b = 1; b <= 7; ++b) {
    const mjtNum* iq = plain.m->body_iquat + 4 * b;
    const Eigen::Matrix3d R = Eigen::Quaterniond(iq[0], iq[1], iq[2], iq[3]).toRotationMatrix();
    const mjtNum* d = plain.m->body_inertia + 3 * b;
    compiled[static_cast<std::size_t>(b - 1)].inertia = R * Eigen::Vector3d(d[0], d[1], d[2]).asDiagonal() * R.transpose();
  }
  double worst_compiled = 0;
  for (const State& s : random_states(plant.joint_ranges(), 1000, 7))
    worst_compiled = std::max(worst_compiled, (plain.inverse(s.q, s.qd, s.qdd) - rnea(compiled, s.q, s.qd, s.qdd, 9.81)).cwiseAbs().maxCoeff());
  std::printf("arm7: on MuJoCo's compiled inertias: worst %.2e N m\n", worst_compiled);
  std::printf("arm7: mj_inverse vs Newton-Euler from the file: worst %.2e N m (rigid), %.2e N m (armature, damping); largest |tau| %.1f N m\n", worst,
              worst_joint_terms, largest);
  // MuJoCo's compiler turns fullinertia into principal moments and axes numerically; that step
  // alone moves the torques by ~3e-7 N m (~4e-9 of the largest): on the compiled inertias the
  // oracle agrees to rounding
  EXPECT_LE(worst_compiled, 1e-9);
  EXPECT_LE(worst, 1e-6);
  EXPECT_LE(worst_joint_terms, 1e-6);
  EXPECT_GT(largest, 10.0);  // the states exercise the dynamics
  // the oracle sees a wrong number: 10 % more mass on link 4
  std::vector<Link> heavier = chain;
  heavier[3].mass *= 1.1;
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(7);
  EXPECT_GT((plain.inverse(kReady, z, z) - rnea(heavier, kReady, z, z, 9.81)).cwiseAbs().maxCoeff(), 0.1);
}

TEST(Arm7, ForwardAndInverseDynamicsAgreeWithFrictionAndLimits) {
  Model mj(kArm7);
  MujocoPlant plant(params());
  double worst = 0, friction = 0;
  for (const State& s : random_states(plant.joint_ranges(), 200, 11)) {
    const Eigen::VectorXd tau = mj.inverse(s.q, s.qd, s.qdd);
    for (int i = 0; i < 7; ++i) mj.d->qfrc_applied[i] = tau[i], mj.d->ctrl[i] = 0;
    mj_forward(mj.m, mj.d);
    worst = std::max(worst, (Eigen::Map<const Eigen::VectorXd>(mj.d->qacc, 7) - s.qdd).cwiseAbs().maxCoeff());
    for (int i = 0; i < 7; ++i) mj.d->qfrc_applied[i] = 0;
    // the dry friction is in the inverse dynamics: off, the torque changes
    Model rigid(kArm7);
    rigid.m->opt.disableflags |= mjDSBL_FRICTIONLOSS;
    friction = std::max(friction, (rigid.inverse(s.q, s.qd, s.qdd) - tau).cwiseAbs().maxCoeff());
  }
  std::printf("arm7: forward(inverse(qdd)) - qdd: worst %.2e rad/s^2 over 200 states; friction changes tau by up to %.3f N m\n", worst, friction);
  EXPECT_LE(worst, 1e-6);
  EXPECT_GT(friction, 0.05);
  // the plant's own inverse dynamics is mj_inverse of the same model
  const State s = random_states(plant.joint_ranges(), 1, 3).front();
  EXPECT_LE((plant.inverse_dynamics(s.q, s.qd, s.qdd) - mj.inverse(s.q, s.qd, s.qdd)).cwiseAbs().maxCoeff(), 1e-9);
  // torque limits from the datasheet: 87 N m on joints 1-4, 12 on 5-7
  EXPECT_EQ(plant.torque_limit(), (Eigen::VectorXd(7) << 87, 87, 87, 87, 12, 12, 12).finished());
}

TEST(Arm7, InverseKinematicsPutsTheTipOnTheFigureEight) {
  MujocoPlant plant(params());
  const int site = plant.site("");
  EXPECT_EQ(site, plant.site("flange"));
  const Eigen::Vector3d home = plant.site_position(site, kReady);
  const double dt = 0.001;
  const auto path = alm::control::figure_eight(home, 0.1, 0.06, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), 2, 2.0, dt);
  const auto q = follow_path(plant, site, path, kReady, kReady);
  ASSERT_EQ(q.size(), path.size());
  double tip = 0;
  for (std::size_t k = 0; k < q.size(); ++k) tip = std::max(tip, (plant.site_position(site, q[k]) - path[k]).norm());
  // smooth enough to differentiate twice at 1 kHz: the accelerations of a 4 s movement stay small
  const auto movement = alm::control::from_samples(q, dt);
  // roughness: qdd against the mean of its neighbours, about dt^2 q''''/2 for a smooth movement
  // (~1e-3 here) and eps / dt^2 for postures solved to eps (1e-6 for eps = 1e-12)
  double peak_qdd = 0, peak_jump = 0;
  for (std::size_t k = 0; k < movement.size(); ++k) {
    peak_qdd = std::max(peak_qdd, movement[k].qdd.cwiseAbs().maxCoeff());
    if (k > 0 && k + 1 < movement.size())
      peak_jump = std::max(peak_jump, (movement[k].qdd - 0.5 * (movement[k - 1].qdd + movement[k + 1].qdd)).cwiseAbs().maxCoeff());
  }
  // the second loop repeats the first (the posture is a function of the tip's position)
  const std::size_t half = (q.size() - 1) / 2;
  double repeat = 0;
  for (std::size_t k = 0; k <= half; k += 50)
    if ((path[k] - path[k + half]).norm() < 1e-9) repeat = std::max(repeat, (q[k] - q[k + half]).cwiseAbs().maxCoeff());
  std::printf("arm7 figure-eight: tip within %.1e m of the path, peak |qdd| %.2f rad/s^2, roughness of qdd %.2e, loops differ by %.1e rad\n", tip,
              peak_qdd, peak_jump, repeat);
  EXPECT_LE(tip, 1e-9);
  EXPECT_LE(peak_qdd, 20.0);
  EXPECT_LE(peak_jump, 0.01);
  EXPECT_LE(repeat, 1e-6);
  EXPECT_LE((movement.front().q - kReady).cwiseAbs().maxCoeff(), 1e-9);  // starts at the ready posture, at rest
  EXPECT_LE(movement.back().qd.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Arm7, UnreachableTargetsAndJointRangesAreErrors) {
  MujocoPlant plant(params());
  const int site = plant.site("");
  const Eigen::Vector3d home = plant.site_position(site, kReady);
  const auto far = alm::control::reaches(home, {Eigen::Vector3d(1.5, 0, 0.5)}, 1.0, 0.01);
  try {
    follow_path(plant, site, far, kReady, kReady);
    ADD_FAILURE() << "a target 1.5 m away was reached";
  } catch (const IkError& e) {
    EXPECT_GT(e.distance, 1e-4) << e.what();  // the first sample beyond the arm's reach
    EXPECT_LT(e.sample, far.size() / 2);
    EXPECT_NE(std::string(e.what()).find("the tip cannot reach ("), std::string::npos) << e.what();
  }
  EXPECT_THROW(plant.site("wrist_camera"), Error);
  EXPECT_THROW(follow_path(plant, site, far, Eigen::VectorXd::Zero(6), kReady), Error);
}

// A planar arm cannot move its tip along the plane's normal (J J^T has an eigenvalue of 0 at every
// posture): the other directions' null-space projector stays exact, so the posture term does not
// push the tip off the path. A three-link arm in the horizontal plane, its figure-eight well away
// from the rest posture and the workspace's edge (reach 0.75 m, the path within 0.38-0.6 m).
TEST(Ik, APlanarArmFollowsPathsAwayFromItsRestPosture) {
  const std::string model = (std::filesystem::temp_directory_path() / ("alm_ik_planar." + std::to_string(::getpid()) + ".xml")).string();
  alm::io::write_atomically(model,
                            "<mujoco><compiler angle='radian' inertiafromgeom='false'/><option timestep='0.001'/>"
                            "<default><joint type='hinge' axis='0 0 1'/><geom type='capsule' size='0.02'/></default><worldbody>"
                            "<body><joint name='a'/><inertial pos='0.15 0 0' mass='2' diaginertia='0.001 0.015 0.015'/><geom fromto='0 0 0 0.3 0 0'/>"
                            "<body pos='0.3 0 0'><joint name='b'/><inertial pos='0.125 0 0' mass='1.2' diaginertia='0.0006 0.006 0.006'/><geom fromto='0 0 0 0.25 0 0'/>"
                            "<body pos='0.25 0 0'><joint name='c'/><inertial pos='0.1 0 0' mass='0.6' diaginertia='0.0003 0.002 0.002'/><geom fromto='0 0 0 0.2 0 0'/>"
                            "<site name='tip' pos='0.2 0 0'/></body></body></body></worldbody>"
                            "<actuator><motor joint='a'/><motor joint='b'/><motor joint='c'/></actuator></mujoco>");
  MujocoParams p;
  p.model = model;
  MujocoPlant plant(p);
  std::filesystem::remove(model);
  const int site = plant.site("tip");
  const Eigen::VectorXd rest = (Eigen::VectorXd(3) << 0.3, 1.2, 1.0).finished();
  const Eigen::Vector3d home = plant.site_position(site, rest);
  double worst = 0;
  for (const Eigen::Vector3d& shift : {Eigen::Vector3d(0.02, 0.02, 0), Eigen::Vector3d(-0.03, 0.01, 0), Eigen::Vector3d(0.0, -0.03, 0)}) {
    const auto path = alm::control::figure_eight(home + shift, 0.09, 0.06, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1, 2.5, 0.001);
    const auto q = follow_path(plant, site, path, rest, rest);
    ASSERT_EQ(q.size(), path.size());
    for (std::size_t k = 0; k < q.size(); ++k) worst = std::max(worst, (plant.site_position(site, q[k]) - path[k]).norm());
  }
  std::printf("planar three-link arm: the tip within %.1e m of three shifted figure-eights\n", worst);
  EXPECT_LE(worst, 1e-9);
}

}  // namespace
