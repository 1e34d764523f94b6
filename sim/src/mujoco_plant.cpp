#include "alm/sim/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>

namespace alm::sim {

namespace {

// MuJoCo reports warnings through one process-wide hook that prints to standard output; ALM
// keeps standard output for results, so the hook records the last message instead. The plant
// reads MuJoCo's per-data warning counters to detect problems.
thread_local std::string g_last_warning;
void record_warning(const char* msg) { g_last_warning = msg; }

void install_warning_hook() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = record_warning; });
}

const char* kWarningNames[mjNWARNING] = {"near-singular inertia matrix",
                                         "contact list full",
                                         "constraint list full",
                                         "visual geom list full",
                                         "bad qpos",
                                         "bad qvel",
                                         "bad qacc",
                                         "bad ctrl"};

// Whether the model can ever make a contact: an explicit <pair>, or two geoms whose contype and
// conaffinity bits meet (MuJoCo's filter; an <exclude> only removes pairs).
bool can_touch(const mjModel* m) {
  if (m->npair > 0) return true;
  for (int a = 0; a < m->ngeom; ++a)
    for (int b = a + 1; b < m->ngeom; ++b)
      if ((m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a])) return true;
  return false;
}

}  // namespace

MujocoPlant::MujocoPlant(const MujocoParams& p) : path_(p.model) {
  install_warning_hook();
  if (p.model.empty()) throw Error("mujoco: no model file given");
  if (!std::filesystem::exists(p.model)) throw Error(p.model + ": model file does not exist");
  char error[1024] = "";
  m_ = mj_loadXML(p.model.c_str(), nullptr, error, sizeof error);
  if (!m_) throw Error(p.model + ": cannot load the model: " + (error[0] ? error : "unknown error"));
  try {
    if (m_->nu == 0) throw Error(p.model + ": the model has no actuators (ALM drives one motor per joint)");
    for (int j = 0; j < m_->njnt; ++j) {
      if (m_->jnt_type[j] != mjJNT_HINGE && m_->jnt_type[j] != mjJNT_SLIDE) {
        throw Error(p.model + ": joint " + std::to_string(j) + " is not a hinge or slide joint");
      }
    }
    std::vector<int> motor_of(static_cast<std::size_t>(m_->njnt), -1);
    dof_ = m_->nu;
    gear_.resize(dof_);
    limit_.resize(dof_);
    for (int a = 0; a < m_->nu; ++a) {
      const bool motor = m_->actuator_trntype[a] == mjTRN_JOINT && m_->actuator_dyntype[a] == mjDYN_NONE &&
                         m_->actuator_gaintype[a] == mjGAIN_FIXED && m_->actuator_biastype[a] == mjBIAS_NONE;
      if (!motor) throw Error(p.model + ": actuator " + std::to_string(a) + " is not a motor acting on a joint");
      const int j = m_->actuator_trnid[2 * a];
      if (motor_of[static_cast<std::size_t>(j)] >= 0) throw Error(p.model + ": joint " + std::to_string(j) + " has two motors");
      motor_of[static_cast<std::size_t>(j)] = a;
      qpos_adr_.push_back(m_->jnt_qposadr[j]);
      dof_adr_.push_back(m_->jnt_dofadr[j]);
      gear_[a] = m_->actuator_gear[6 * a] * m_->actuator_gainprm[mjNGAIN * a];
      if (gear_[a] == 0.0) throw Error(p.model + ": actuator " + std::to_string(a) + " has zero gain");
      double lim = INFINITY;
      if (m_->actuator_ctrllimited[a]) {
        lim = std::abs(gear_[a]) * std::min(std::abs(m_->actuator_ctrlrange[2 * a]), std::abs(m_->actuator_ctrlrange[2 * a + 1]));
      }
      if (m_->actuator_forcelimited[a]) {
        lim = std::min(lim, std::abs(m_->actuator_gear[6 * a]) *
                                std::min(std::abs(m_->actuator_forcerange[2 * a]), std::abs(m_->actuator_forcerange[2 * a + 1])));
      }
      if (!(lim > 0)) throw Error(p.model + ": actuator " + std::to_string(a) + " has an empty control or force range");
      limit_[a] = lim;
    }
    for (int j = 0; j < m_->njnt; ++j) {
      if (motor_of[static_cast<std::size_t>(j)] < 0) {
        throw Error(p.model + ": joint " + std::to_string(j) + " has no motor (ALM needs one motor per joint)");
      }
    }
    if (p.timestep) {
      if (!(*p.timestep > 0) || !std::isfinite(*p.timestep)) throw Error("mujoco: 'timestep' must be positive");
      m_->opt.timestep = *p.timestep;
    }
    if (p.integrator) {
      if (*p.integrator == "euler")
        m_->opt.integrator = mjINT_EULER;
      else if (*p.integrator == "rk4")
        m_->opt.integrator = mjINT_RK4;
      else
        throw Error("mujoco: 'integrator' must be euler or rk4 (got '" + *p.integrator + "')");
    }
    if (p.gravity) {
      if (!std::isfinite(*p.gravity)) throw Error("mujoco: 'gravity' must be finite");
      m_->opt.gravity[0] = m_->opt.gravity[1] = 0;
      m_->opt.gravity[2] = -*p.gravity;
    }
    if (p.torque_limit) {
      if (!(*p.torque_limit > 0)) throw Error("mujoco: 'torque_limit' must be positive");
      limit_ = limit_.cwiseMin(*p.torque_limit);
    }
    // A model that can never touch anything (an arm of visual-only geoms) makes no contact:
    // MuJoCo's collision pass would still sort every geom's bounds at each step and each
    // inverse-dynamics call, for nothing. Skipping it changes no number.
    if (!can_touch(m_)) m_->opt.disableflags |= mjDSBL_CONTACT;
    q0_.resize(dof_);
    for (int a = 0; a < dof_; ++a) q0_[a] = m_->qpos0[qpos_adr_[static_cast<std::size_t>(a)]];
    qd0_ = Eigen::VectorXd::Zero(dof_);
    if (p.q0) {
      check_vector("mujoco: q0", *p.q0, dof_);
      q0_ = *p.q0;
    }
    if (p.qd0) {
      check_vector("mujoco: qd0", *p.qd0, dof_);
      qd0_ = *p.qd0;
    }
    d_ = mj_makeData(m_);
    scratch_ = mj_makeData(m_);
    if (!d_ || !scratch_) throw Error(p.model + ": cannot allocate MuJoCo data");
  } catch (...) {
    if (scratch_) mj_deleteData(scratch_);
    if (d_) mj_deleteData(d_);
    mj_deleteModel(m_);
    throw;
  }
  init_common();
}

MujocoPlant::~MujocoPlant() {
  mj_deleteData(scratch_);
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

double MujocoPlant::model_timestep() const { return m_->opt.timestep; }

void MujocoPlant::read_state(Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  for (int a = 0; a < dof_; ++a) {
    q[a] = d_->qpos[qpos_adr_[static_cast<std::size_t>(a)]];
    qd[a] = d_->qvel[dof_adr_[static_cast<std::size_t>(a)]];
  }
}

void MujocoPlant::do_set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  // Not mj_resetData: it clears MuJoCo's whole arena, which costs far more than a step.
  for (int i = 0; i < m_->nq; ++i) d_->qpos[i] = m_->qpos0[i];
  for (int i = 0; i < m_->nv; ++i) d_->qvel[i] = d_->qacc_warmstart[i] = 0;
  for (int i = 0; i < m_->nu; ++i) d_->ctrl[i] = 0;
  for (int a = 0; a < dof_; ++a) {
    d_->qpos[qpos_adr_[static_cast<std::size_t>(a)]] = q[a];
    d_->qvel[dof_adr_[static_cast<std::size_t>(a)]] = qd[a];
  }
  mj_forward(m_, d_);
}

void MujocoPlant::do_step(const Eigen::VectorXd& tau, double dt) {
  int before[mjNWARNING];
  for (int i = 0; i < mjNWARNING; ++i) before[i] = d_->warning[i].number;
  for (int a = 0; a < dof_; ++a) d_->ctrl[a] = tau[a] / gear_[a];
  problem_.clear();
  const long n = substeps(dt, m_->opt.timestep);  // Plant::step checked that dt is a whole multiple
  for (long k = 0; k < n && problem_.empty(); ++k) {
    mj_step(m_, d_);
    for (int i = 0; i < mjNWARNING; ++i) {  // MuJoCo resets its data after a bad state: stop there
      if (d_->warning[i].number > before[i]) {
        problem_ = std::string("MuJoCo warning: ") + kWarningNames[i];
        if (!g_last_warning.empty()) problem_ += " (" + g_last_warning + ")";
        break;
      }
    }
  }
}

Eigen::MatrixXd MujocoPlant::compute_mass_matrix(const Eigen::VectorXd& q) const {
  const std::lock_guard lock(scratch_mutex_);
  for (int a = 0; a < dof_; ++a) scratch_->qpos[qpos_adr_[static_cast<std::size_t>(a)]] = q[a];
  mj_kinematics(m_, scratch_);
  mj_comPos(m_, scratch_);
  mj_crb(m_, scratch_);  // qM: the composite-rigid-body inertia, armature added
  std::vector<mjtNum> full(static_cast<std::size_t>(m_->nv) * static_cast<std::size_t>(m_->nv));
  mj_fullM(m_, full.data(), scratch_->qM);
  Eigen::MatrixXd M(dof_, dof_);
  for (int r = 0; r < dof_; ++r)
    for (int c = 0; c < dof_; ++c)
      M(r, c) = full[static_cast<std::size_t>(dof_adr_[static_cast<std::size_t>(r)] * m_->nv + dof_adr_[static_cast<std::size_t>(c)])];
  return M;
}

Eigen::VectorXd MujocoPlant::compute_inverse_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const {
  const std::lock_guard lock(scratch_mutex_);  // one scratch mjData: const callers take turns
  for (int a = 0; a < dof_; ++a) {             // every joint has a motor, so this sets the whole state
    const auto k = static_cast<std::size_t>(a);
    scratch_->qpos[qpos_adr_[k]] = q[a];
    scratch_->qvel[dof_adr_[k]] = qd[a];
    scratch_->qacc[dof_adr_[k]] = qdd[a];
  }
  mj_inverse(m_, scratch_);
  Eigen::VectorXd tau(dof_);
  for (int a = 0; a < dof_; ++a) tau[a] = scratch_->qfrc_inverse[dof_adr_[static_cast<std::size_t>(a)]];
  return tau;
}

int MujocoPlant::site(const std::string& name) const {
  if (m_->nsite == 0) throw Error(path_ + ": the model has no site to place the movement at (add a <site> at the arm's tip)");
  if (name.empty()) return m_->nsite - 1;
  const int id = mj_name2id(m_, mjOBJ_SITE, name.c_str());
  if (id < 0) throw Error(path_ + ": the model has no site named '" + name + "'");
  return id;
}

Eigen::Vector3d MujocoPlant::site_position(int site, const Eigen::VectorXd& q, Eigen::MatrixXd* jacobian) const {
  if (site < 0 || site >= m_->nsite) throw Error(path_ + ": no site " + std::to_string(site));
  check_vector("mujoco: site_position's q", q, dof_);
  const std::lock_guard lock(scratch_mutex_);
  for (int a = 0; a < dof_; ++a) scratch_->qpos[qpos_adr_[static_cast<std::size_t>(a)]] = q[a];
  mj_kinematics(m_, scratch_);
  const mjtNum* p = scratch_->site_xpos + 3 * site;
  if (jacobian) {
    mj_comPos(m_, scratch_);
    std::vector<mjtNum>& jacp = jacobian_buffer_;  // kept between calls: the IK asks for thousands
    jacp.resize(static_cast<std::size_t>(3 * m_->nv));
    mj_jacSite(m_, scratch_, jacp.data(), nullptr, site);
    jacobian->resize(3, dof_);
    for (int r = 0; r < 3; ++r)
      for (int a = 0; a < dof_; ++a) (*jacobian)(r, a) = jacp[static_cast<std::size_t>(r * m_->nv + dof_adr_[static_cast<std::size_t>(a)])];
  }
  return {p[0], p[1], p[2]};
}

Eigen::MatrixX2d MujocoPlant::joint_ranges() const {
  Eigen::MatrixX2d r(dof_, 2);
  for (int a = 0; a < dof_; ++a) {
    const int j = m_->actuator_trnid[2 * a];
    if (m_->jnt_limited[j])
      r.row(a) << m_->jnt_range[2 * j], m_->jnt_range[2 * j + 1];
    else
      r.row(a) << -INFINITY, INFINITY;
  }
  return r;
}

std::optional<ArmParams> MujocoPlant::two_link_params() const {
  // Two hinges about -y (or +y, with angles then measured the other way: not accepted), body 2
  // a child of body 1 offset along +x, centres of mass on +x, principal axes aligned, gravity -z.
  if (m_->nu != 2 || m_->njnt != 2 || m_->nbody != 3) return std::nullopt;
  for (int j = 0; j < 2; ++j) {
    const mjtNum* ax = m_->jnt_axis + 3 * j;
    if (m_->jnt_type[j] != mjJNT_HINGE || std::abs(ax[0]) > 1e-12 || std::abs(ax[2]) > 1e-12 || ax[1] > -0.999999) {
      return std::nullopt;
    }
  }
  if (m_->body_parentid[2] != 1 || m_->body_parentid[1] != 0) return std::nullopt;
  for (int b = 1; b <= 2; ++b) {
    const mjtNum* iq = m_->body_iquat + 4 * b;
    const mjtNum* bq = m_->body_quat + 4 * b;
    if (std::abs(iq[0] - 1) > 1e-12 || std::abs(bq[0] - 1) > 1e-12) return std::nullopt;
    const mjtNum* ip = m_->body_ipos + 3 * b;
    if (std::abs(ip[1]) > 1e-12 || std::abs(ip[2]) > 1e-12) return std::nullopt;
  }
  const mjtNum* p2 = m_->body_pos + 6;
  if (std::abs(p2[1]) > 1e-12 || std::abs(p2[2]) > 1e-12 || p2[0] <= 0) return std::nullopt;
  if (std::abs(m_->opt.gravity[0]) > 1e-12 || std::abs(m_->opt.gravity[1]) > 1e-12) return std::nullopt;
  ArmParams a;
  a.l1 = p2[0];
  a.lc1 = m_->body_ipos[3];
  a.lc2 = m_->body_ipos[6];
  a.l2 = std::max(2 * a.lc2, 1e-9);  // the dynamics do not depend on l2; a mid-link centre of mass
  a.m1 = m_->body_mass[1];
  a.m2 = m_->body_mass[2];
  a.I1 = m_->body_inertia[3 + 1];
  a.I2 = m_->body_inertia[6 + 1];
  a.gravity = -m_->opt.gravity[2];
  a.q0 = q0_;
  a.qd0 = qd0_;
  a.torque_limit = limit_;
  return a;
}

}  // namespace alm::sim
