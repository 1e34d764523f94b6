#include "alm/control/pid.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace alm::control {

PidGains PidGains::uniform(int dof, double kp, double ki, double kd) {
  const double inf = std::numeric_limits<double>::infinity();
  return {Eigen::VectorXd::Constant(dof, kp), Eigen::VectorXd::Constant(dof, ki), Eigen::VectorXd::Constant(dof, kd),
          Eigen::VectorXd::Constant(dof, inf), Eigen::VectorXd::Constant(dof, inf)};
}

PidGains PidGains::pd(int dof, const std::vector<double>& kp, const std::vector<double>& kd) {
  auto per_joint = [dof](const std::vector<double>& g, const char* name) {
    if (g.size() == 1) return Eigen::VectorXd::Constant(dof, g[0]).eval();
    if (static_cast<int>(g.size()) != dof)
      throw std::invalid_argument(std::string("pd: ") + name + " needs one gain or one per joint (" + std::to_string(dof) + "), not " + std::to_string(g.size()));
    return Eigen::Map<const Eigen::VectorXd>(g.data(), dof).eval();
  };
  PidGains out = uniform(dof, 0.0, 0.0, 0.0);
  out.kp = per_joint(kp, "kp");
  out.kd = per_joint(kd, "kd");
  return out;
}

Pid::Pid(const PidGains& g) : g_(g) {
  const auto n = g.kp.size();
  if (n < 1) throw std::invalid_argument("pid: no joints");
  for (const auto* v : {&g.ki, &g.kd, &g.integral_limit, &g.output_limit}) {
    if (v->size() != n) throw std::invalid_argument("pid: kp, ki, kd and the limits must have one entry per joint (" + std::to_string(n) + ")");
  }
  for (const auto* v : {&g.kp, &g.ki, &g.kd}) {
    if (!(v->array() >= 0).all() || v->hasNaN()) throw std::invalid_argument("pid: gains must be >= 0 and finite");
  }
  if (!(g.integral_limit.array() > 0).all() || !(g.output_limit.array() > 0).all()) {
    throw std::invalid_argument("pid: limits must be positive");
  }
  integral_ = Eigen::VectorXd::Zero(n);
  has_output_limit_ = (g.output_limit.array() < std::numeric_limits<double>::infinity()).any();
}

void Pid::integrate(const Eigen::Ref<const Eigen::VectorXd>& e, const Eigen::Ref<const Eigen::VectorXd>& edot, double dt) {
  if (e.size() != g_.kp.size() || edot.size() != g_.kp.size()) throw std::invalid_argument("pid: error vectors have the wrong size");
  if (!(dt > 0)) throw std::invalid_argument("pid: dt must be positive");
  integral_ = (integral_ + dt * e).cwiseMax(-g_.integral_limit).cwiseMin(g_.integral_limit);
}

void Pid::update(const Eigen::Ref<const Eigen::VectorXd>& feedforward, const Eigen::Ref<const Eigen::VectorXd>& e,
                 const Eigen::Ref<const Eigen::VectorXd>& edot, double dt, Eigen::Ref<Eigen::VectorXd> u) {
  if (feedforward.size() != g_.kp.size() || u.size() != g_.kp.size()) throw std::invalid_argument("pid: the feedforward or the output has the wrong size");
  integrate(e, edot, dt);
  u = feedforward + g_.kp.cwiseProduct(e) + g_.ki.cwiseProduct(integral_) + g_.kd.cwiseProduct(edot);
  if (has_output_limit_) u = u.cwiseMax(-g_.output_limit).cwiseMin(g_.output_limit);
}

Eigen::VectorXd Pid::update(const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double dt) {
  integrate(e, edot, dt);
  Eigen::VectorXd u = g_.kp.cwiseProduct(e) + g_.ki.cwiseProduct(integral_) + g_.kd.cwiseProduct(edot);
  if (has_output_limit_) u = u.cwiseMax(-g_.output_limit).cwiseMin(g_.output_limit);
  return u;
}

Eigen::VectorXd Pid::update(const Eigen::VectorXd& feedforward, const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double dt) {
  Eigen::VectorXd u(g_.kp.size());
  update(feedforward, e, edot, dt, u);
  return u;
}

}  // namespace alm::control
