#include "alm/sim/ode_arm.hpp"

#include <ode/ode.h>

#include <cmath>
#include <mutex>

namespace alm::sim {

struct OdeArm::World {
  dWorldID world = nullptr;
  dBodyID link1 = nullptr, link2 = nullptr;
  dJointID shoulder = nullptr, elbow = nullptr;
  ~World() {
    if (world) dWorldDestroy(world);  // also destroys its bodies and joints
  }
};

namespace {

void init_ode() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });  // dWorldStep crashes without it
}

// Pose of a link whose frame is rotated by angle a about -y, centre of mass at com (x, z).
void place(dBodyID b, double a, double x, double z, double omega, double vx, double vz) {
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, -1, 0, a);
  dBodySetRotation(b, R);
  dBodySetPosition(b, x, 0, z);
  dBodySetAngularVel(b, 0, -omega, 0);
  dBodySetLinearVel(b, vx, 0, vz);
}

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

OdeArm::OdeArm(const ArmParams& p) : model_(p), w_(std::make_unique<World>()) {
  init_ode();
  const ArmParams& a = model_.params();
  w_->world = dWorldCreate();
  dWorldSetGravity(w_->world, 0, 0, -a.gravity);
  auto link = [&](double m, double I, double x) {
    dBodyID b = dBodyCreate(w_->world);
    dMass mass;
    dMassSetZero(&mass);
    dMassSetParameters(&mass, m, 0, 0, 0, I, I, I, 0, 0, 0);  // centre of mass at the body origin
    dBodySetMass(b, &mass);
    dBodySetPosition(b, x, 0, 0);
    return b;
  };
  // Built at q = 0 (both links along +x): ODE takes the pose at attachment as the zero angle.
  w_->link1 = link(a.m1, a.I1, a.lc1);
  w_->link2 = link(a.m2, a.I2, a.l1 + a.lc2);
  w_->shoulder = dJointCreateHinge(w_->world, nullptr);
  dJointAttach(w_->shoulder, w_->link1, nullptr);
  dJointSetHingeAnchor(w_->shoulder, 0, 0, 0);
  dJointSetHingeAxis(w_->shoulder, 0, -1, 0);
  w_->elbow = dJointCreateHinge(w_->world, nullptr);
  dJointAttach(w_->elbow, w_->link2, w_->link1);  // the angle of link 2 relative to link 1
  dJointSetHingeAnchor(w_->elbow, a.l1, 0, 0);
  dJointSetHingeAxis(w_->elbow, 0, -1, 0);
  init_common();
}

OdeArm::~OdeArm() = default;

Eigen::Vector2d OdeArm::joint_rates() const { return Eigen::Vector2d(dJointGetHingeAngleRate(w_->shoulder), dJointGetHingeAngleRate(w_->elbow)); }

void OdeArm::do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const ArmParams& a = model_.params();
  const double q1 = q[0], q12 = q[0] + q[1], w1 = qd[0], w12 = qd[0] + qd[1];
  place(w_->link1, q1, a.lc1 * std::cos(q1), a.lc1 * std::sin(q1), w1, -w1 * a.lc1 * std::sin(q1), w1 * a.lc1 * std::cos(q1));
  const double ex = a.l1 * std::cos(q1), ez = a.l1 * std::sin(q1);
  place(w_->link2, q12, ex + a.lc2 * std::cos(q12), ez + a.lc2 * std::sin(q12), w12, -w1 * ez - w12 * a.lc2 * std::sin(q12),
        w1 * ex + w12 * a.lc2 * std::cos(q12));
  q_ = q;
}

void OdeArm::do_step(const Eigen::VectorXd& tau, double dt) {
  // ODE aborts the whole process (an internal assertion) once a body's state stops being finite,
  // so a step that would jump the joint velocities by more than kMaxVelocityJump is refused as a
  // divergence before ODE sees it; the closed form of the same arm tells what the step would do.
  const Eigen::Vector2d qdd = model_.forward_dynamics(q_, joint_rates(), tau);
  const Eigen::Vector2d v_next = joint_rates() + dt * qdd;
  if (!qdd.allFinite() || (dt * qdd).cwiseAbs().maxCoeff() > kMaxVelocityJump || v_next.cwiseAbs().maxCoeff() > kMaxVelocity) {
    problem_ = "the step would make the joint velocities explode (ODE cannot recover from that)";
    return;
  }
  problem_.clear();
  dJointAddHingeTorque(w_->shoulder, tau[0]);
  dJointAddHingeTorque(w_->elbow, tau[1]);
  dWorldStep(w_->world, dt);
  const Eigen::Vector2d measured(dJointGetHingeAngle(w_->shoulder), dJointGetHingeAngle(w_->elbow));
  for (int i = 0; i < 2; ++i) q_[i] += wrap(measured[i] - q_[i]);  // unwrap: joints turn freely
}

Eigen::VectorXd OdeArm::compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
  return model_.inverse_dynamics(q, qd, qdd);
}

}  // namespace alm::sim
