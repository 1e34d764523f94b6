#include "stability.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace alm::experiment {

namespace {

// "a, b, c": appends one item to a list written out.
void add(std::string& list, const std::string& item) {
  if (!list.empty()) list += ", ";
  list += item;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// lambda_min of the symmetric part of M(q): the lightest direction a PD law drives.
double smallest_inertia(const sim::Plant& plant, const Eigen::VectorXd& q) {
  const Eigen::MatrixXd M = plant.mass_matrix(q);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
  return eig.eigenvalues().minCoeff();
}

// kd dt / m: the sampled PD law is stable along a direction of inertia m only below 2.
double velocity_gain(const PdLaw& law, double dt, double m) { return m > 0 ? law.kd * dt / m : INFINITY; }

// "set dt <= ... s, or kd_key < ...": the two ways out of an unstable law.
std::string remedy(const PdLaw& law, double dt, double m, const sim::Plant& plant) {
  const double h = plant.integration_step();
  std::string dt_max = num(2 * m / law.kd) + " s";
  if (h > 0) {
    const long k = static_cast<long>(std::floor(2 * m / law.kd / h * (1 - 1e-12)));
    dt_max = k >= 1 ? num(static_cast<double>(k) * h) + " s (a multiple of the model's timestep " + num(h) + " s)"
                    : num(2 * m / law.kd) + " s, below the model's timestep " + num(h) + " s (a shorter timestep in the model)";
  }
  return "set dt <= " + dt_max + ", or " + law.kd_key + " < " + num(2 * m / dt);
}

}  // namespace

std::vector<PdLaw> pd_laws(const Config& c) {
  std::vector<PdLaw> laws;
  const std::string& strategy = c.text("strategy");
  if (c.text("task") == "arm") {
    if (strategy != "pid_always")
      laws.push_back({"the composite controller's low-gain PD", "arm.kp", "arm.kd", c.number("arm.kp"), c.number("arm.kd")});
    if (strategy == "pid_completion" || strategy == "pid_always" || strategy == "random")
      laws.push_back({"the high-gain PD of " + strategy, "explore.completion_kp", "explore.completion_kd", c.number("explore.completion_kp"),
                      c.number("explore.completion_kd")});
  } else if (strategy == "setpoint_cloud" && c.text("explore.return") == "pid") {
    laws.push_back({"the PD return to the setpoint", "explore.return_kp", "explore.return_kd", c.number("explore.return_kp"), c.number("explore.return_kd")});
  }
  return laws;
}

Lightest lightest(const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement) {
  if (movement.empty()) return {smallest_inertia(plant, plant.q()), 0.0};
  Lightest l{INFINITY, 0.0};
  const std::size_t every = std::max<std::size_t>(1, movement.size() / 200);  // M(q) changes slowly along a movement
  for (std::size_t k = 0; k < movement.size(); k += every) {
    const double m = smallest_inertia(plant, movement[k].q);
    if (m < l.inertia) l = {m, movement[k].t};
  }
  return l;
}

void check_feedback(const Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, std::vector<std::string>& warnings,
                    std::vector<std::string>& notes) {
  const double dt = c.number("dt");
  const auto laws = pd_laws(c);
  if (laws.empty()) return;
  const Lightest l = lightest(plant, movement);
  const std::string where = movement.empty() ? "at the start" : "at t = " + num(l.t) + " s of the movement";
  for (const auto& law : laws) {
    const double beta = velocity_gain(law, dt, l.inertia);
    notes.push_back(law.what + " (" + law.kp_key + " = " + num(law.kp) + ", " + law.kd_key + " = " + num(law.kd) + "): kd dt / m = " + num(beta) +
                    " (stable below 2; lightest inertia m = " + num(l.inertia) + " kg m^2 " + where + ")" +
                    (law.kd > 0 ? ", kp dt / 2 kd = " + num(law.kp * dt / (2 * law.kd)) + " (below 1)" : ""));
    if (beta >= 2) {
      const std::string key = Config::is_set(c.origin("dt")) ? "dt" : law.kd_key;
      throw ConfigError(c.origin(key) + ": key '" + key + "': " + law.what + " (" + law.kd_key + " = " + num(law.kd) +
                        ") is unstable at the control step dt = " + num(dt) + " s: kd dt / m = " + num(beta) + " where the plant is lightest (inertia " +
                        num(l.inertia) + " kg m^2 " + where + "), and a PD law held over a control step diverges from 2 on; " +
                        remedy(law, dt, l.inertia, plant));
    }
    if (law.kp > 0 && law.kp * dt >= 2 * law.kd)
      warnings.push_back(law.what + " (" + law.kp_key + " = " + num(law.kp) + ", " + law.kd_key + " = " + num(law.kd) +
                         ") has too little damping for dt = " + num(dt) + " s: kp dt >= 2 kd, so its error grows slowly; " + law.kd_key + " > " +
                         num(law.kp * dt / 2) + " makes it stable");
  }
}

std::string divergence_causes(const Config& c, const sim::Plant& plant, const Eigen::VectorXd& q, explore::Gains gains) {
  const double dt = c.number("dt"), h = plant.integration_step();
  std::string out = "the control step dt = " + num(dt) + " s";
  if (h > 0) out += " (" + std::to_string(sim::substeps(dt, h)) + " of the model's timestep " + num(h) + " s)";
  const auto laws = pd_laws(c);
  const PdLaw* law = nullptr;  // the law in force: the high gains, or the low ones
  for (const auto& l : laws)
    if ((gains == explore::Gains::high) == (l.kp_key == "explore.completion_kp")) law = &l;
  if (law) {
    const double m = smallest_inertia(plant, q), beta = velocity_gain(*law, dt, m);
    out += "; " + law->what + " (" + law->kd_key + " = " + num(law->kd) + "): kd dt / m = " + num(beta) + " at this posture (inertia " + num(m) + " kg m^2), ";
    out += beta >= 2 ? "unstable (2 or more): " + remedy(*law, dt, m, plant) : "stable (below 2)";
  }
  const Eigen::VectorXd limit = plant.torque_limit();
  std::string unlimited;
  for (int j = 0; j < limit.size(); ++j)
    if (!std::isfinite(limit[j])) add(unlimited, std::to_string(j + 1));
  if (!unlimited.empty())
    out += "; no torque limit on joint " + unlimited + " (plant.max_force is inf and the model gives no ctrlrange): nothing bounded the torques";
  else
    out += "; torques limited to " + num(limit.maxCoeff()) + " N m at most";
  if (gains == explore::Gains::low && c.text("task") == "arm") out += "; the learned model's torque, added to the low gains, may be far off where it has no data";
  return "likely causes it checked: " + out;
}

}  // namespace alm::experiment
