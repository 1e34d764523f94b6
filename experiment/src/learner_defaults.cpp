#include "learner_defaults.hpp"

#include "params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

namespace alm::experiment {

namespace {

// A vector in the syntax of the learners' Params::set: shortest round-trip numbers, commas.
std::string listed(const Eigen::VectorXd& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v[i]);
    if (i) out += ',';
    out.append(b, r.ptr);
  }
  return out;
}

std::string number(double v) { return listed(Eigen::VectorXd::Constant(1, v)); }

std::vector<Eigen::VectorXd> states_of(const std::vector<control::TrajectoryPoint>& movement) {
  std::vector<Eigen::VectorXd> x;
  x.reserve(movement.size());
  for (const auto& p : movement) {
    Eigen::VectorXd s(3 * p.q.size());
    s << p.q, p.qd, p.qdd;
    x.push_back(std::move(s));
  }
  return x;
}

// How many centres the rule "a new centre wherever none lies within rho" places over `z` in
// order; it stops counting past `enough`.
int centres(const std::vector<Eigen::VectorXd>& z, double rho, int enough) {
  std::vector<const Eigen::VectorXd*> c;
  const double r2 = rho * rho;
  for (const auto& x : z) {
    bool covered = false;
    for (const auto* y : c)
      if ((x - *y).squaredNorm() < r2) {
        covered = true;
        break;
      }
    if (covered) continue;
    c.push_back(&x);
    if (static_cast<int>(c.size()) > enough) break;
  }
  return static_cast<int>(c.size());
}

}  // namespace

Eigen::VectorXd input_scales(const std::vector<control::TrajectoryPoint>& movement) {
  if (movement.empty()) return {};
  const auto x = states_of(movement);
  Eigen::VectorXd lo = x.front(), hi = x.front();
  for (const auto& s : x) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  Eigen::VectorXd s = hi - lo;
  const Eigen::Index n = s.size() / 3;
  for (int kind = 0; kind < 3; ++kind) {  // angles, velocities, accelerations
    auto part = s.segment(kind * n, n);
    const double top = part.maxCoeff();
    if (!(top > 0) || !std::isfinite(top))
      part.setOnes();
    else
      part = part.cwiseMax(0.1 * top);
  }
  return s;
}

double covering_radius(const std::vector<Eigen::VectorXd>& states, const Eigen::VectorXd& scale, int fields) {
  // At most 2,000 states, evenly spaced in time: the radii sought span many control steps.
  const std::size_t every = std::max<std::size_t>(1, (states.size() + 1999) / 2000);
  std::vector<Eigen::VectorXd> z;
  for (std::size_t k = 0; k < states.size(); k += every) z.push_back(states[k].cwiseQuotient(scale));
  if (z.empty()) return 1.0;
  double diameter = 0;  // the largest distance from the first state bounds the radius of one centre
  for (const auto& x : z) diameter = std::max(diameter, (x - z.front()).norm());
  double lo = 1e-9 * std::max(diameter, 1e-300), hi = 2 * std::max(diameter, 1e-300);
  if (centres(z, lo, fields) < fields) return lo;  // fewer distinct states than fields wanted
  for (int k = 0; k < 60; ++k) {                   // bisection in log rho: count(lo) >= fields > count(hi)
    const double mid = std::sqrt(lo * hi);
    (centres(z, mid, fields) >= fields ? lo : hi) = mid;
  }
  return lo;
}

void derive_learner_defaults(Config& c, const std::vector<control::TrajectoryPoint>& movement) {
  if (movement.empty()) return;
  const int dof = static_cast<int>(movement.front().q.size());
  const Eigen::VectorXd s = input_scales(movement);
  const bool track = c.spec().task == "arm";
  const std::string from = track ? "derived from the movement: " : "derived from the plan to the goal: ";
  const std::string& learner = c.spec().learner;
  if (learner == "lwpr" && track) {
    c.derive_learner("lwpr", "norm_in", listed(s), from + "each input's range over it (q, qd, qdd), at least a tenth of its kind's largest");
    const lwpr::Params p = learner_params(c, dof);  // norm_in, w_gen and kernel as they now are
    const double q_gen = p.kernel == lwpr::Kernel::gaussian ? -2.0 * std::log(p.w_gen) : 4.0 * (1.0 - std::sqrt(p.w_gen));
    const double rho = covering_radius(states_of(movement), p.norm_in, kFieldsPerMovement);
    c.derive_learner("lwpr", "init_D", number(q_gen / (rho * rho)),
                     from + std::to_string(kFieldsPerMovement) + " fields along it by LWPR's rule for new fields (w_gen " + number(p.w_gen) + ")");
    c.derive_learner("lwpr", "update_D", "0", "derived from the task: fixed metrics along one movement");
  } else if (learner == "ssgp") {
    const auto x = states_of(movement);
    Eigen::VectorXd lo = x.front(), hi = x.front();
    for (const auto& v : x) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    // the states near the task; the accelerations stay open: exploring is varying them
    Eigen::VectorXd box(2 * lo.size());
    box << lo - 0.5 * s, hi + 0.5 * s;
    box.segment(2 * dof, dof).setConstant(-INFINITY);
    box.segment(5 * dof, dof).setConstant(INFINITY);
    c.derive_learner("ssgp", "fit_region", listed(box), from + "its box of (q, qd), widened by half of each one's range either side; qdd open");
  }
}

}  // namespace alm::experiment
