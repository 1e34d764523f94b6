#include "stability.hpp"
#include "wording.hpp"

#include <alm/control/pid.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace alm::experiment {

namespace {

std::string num(double v) { return short_number(v, 3); }

std::string gains_text(const std::vector<double>& g) {
  std::string out;
  for (double v : g) add_item(out, num(v));
  return g.size() == 1 ? out : "[" + out + "]";
}

// lambda_max(M(q)^-1 Kd): the generalised eigenproblem Kd v = mu M v.
double fastest_mode(const sim::Plant& plant, const Eigen::VectorXd& kd, const Eigen::VectorXd& q) {
  const Eigen::MatrixXd M = plant.mass_matrix(q);
  const Eigen::MatrixXd K = kd.asDiagonal();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, 0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
  return eig.info() == Eigen::Success ? eig.eigenvalues().maxCoeff() : INFINITY;
}

Eigen::VectorXd per_joint(const sim::Plant& plant, const std::vector<double>& g) { return control::PidGains::pd(plant.dof(), g, g).kp; }

// The largest control step up to dt_max, as text: a multiple of the model's timestep where it has one.
std::string step_up_to(double dt_max, const sim::Plant& plant) {
  const double h = plant.integration_step();
  if (h <= 0) return num(dt_max) + " s";
  const long k = static_cast<long>(std::floor(dt_max / h * (1 - 1e-12)));
  return k >= 1 ? num(static_cast<double>(k) * h) + " s (a multiple of the model's timestep " + num(h) + " s)"
                : num(dt_max) + " s, below the model's timestep " + num(h) + " s (a shorter timestep in the model)";
}

// "set dt <= ... s, or KEY < ...": the two ways out of an unstable law (dt mu >= 2).
std::string remedy(const PdLaw& law, double dt, double mu, const sim::Plant& plant) {
  const std::string step = step_up_to(2.0 / mu, plant);
  std::vector<double> kd = law.kd;
  for (double& v : kd) v *= 2.0 / (dt * mu);
  return "set dt <= " + step + ", or " + law.kd_key + " < " + gains_text(kd) + (kd.size() > 1 ? " (each)" : "");
}

}  // namespace

std::vector<PdLaw> pd_laws(const Config& c) {
  std::vector<PdLaw> laws;
  const std::string& strategy = c.spec().strategy;
  if (c.spec().task == "arm") {
    if (strategy != "pid_always")
      laws.push_back({"the composite controller's low-gain PD", "arm.kp", "arm.kd", c.spec().arm.kp, c.spec().arm.kd});
    if (strategy == "pid_completion" || strategy == "pid_always" || strategy == "random")
      laws.push_back({"the high-gain PD of " + strategy, "explore.completion_kp", "explore.completion_kd", c.spec().explore.completion.kp,
                      c.spec().explore.completion.kd});
  } else if (strategy == "setpoint_cloud" && !c.spec().explore.cloud.reset) {
    laws.push_back({"the PD return to the setpoint", "explore.return_kp", "explore.return_kd", {c.spec().explore.cloud.return_kp}, {c.spec().explore.cloud.return_kd}});
  }
  return laws;
}

Fastest fastest(const sim::Plant& plant, const PdLaw& law, const std::vector<control::TrajectoryPoint>& movement) {
  const Eigen::VectorXd kd = per_joint(plant, law.kd);
  if (movement.empty()) return {fastest_mode(plant, kd, plant.q()), 0.0};
  Fastest f{0.0, 0.0};
  const std::size_t every = std::max<std::size_t>(1, movement.size() / 200);  // M(q) changes slowly along a movement
  for (std::size_t k = 0; k < movement.size(); k += every) {
    const double mu = fastest_mode(plant, kd, movement[k].q);
    if (mu > f.mu) f = {mu, movement[k].t};
  }
  return f;
}

void derive_gains(Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, std::vector<std::string>& warnings) {
  if (movement.empty()) return;
  const int n = plant.dof();
  Eigen::VectorXd m = Eigen::VectorXd::Zero(n);
  const std::size_t every = std::max<std::size_t>(1, movement.size() / 200);
  for (std::size_t k = 0; k < movement.size(); k += every) m = m.cwiseMax(plant.mass_matrix(movement[k].q).diagonal());
  struct Law {
    const char *what, *kp_key, *kd_key;
    double omega, zeta;
    bool high;
  };
  constexpr double kMaxStep = 0.5;  // dt lambda_max(M^-1 Kd): a quarter of the limit
  constexpr double kLowOmega = 5.0;
  const double dt = c.spec().dt;
  const std::string dt_key = Config::is_set(c.origin("dt")) ? c.origin("dt") + ": key 'dt'" : "key 'dt' (" + c.origin("dt") + ")";
  const auto laws = pd_laws(c);
  for (const Law& l : {Law{"the high-gain PD", "explore.completion_kp", "explore.completion_kd", 20.0, 1.0, true},
                       Law{"the composite controller's low-gain PD", "arm.kp", "arm.kd", kLowOmega, 0.5, false}}) {
    double omega = l.omega;
    PdLaw law{"", l.kp_key, l.kd_key, {}, {}};
    for (int j = 0; j < n; ++j) law.kd.push_back(2 * l.zeta * m[j] * omega);
    const double beta = dt * fastest(plant, law, movement).mu;
    if (beta > kMaxStep) omega *= kMaxStep / beta;  // kd is proportional to omega
    // A law the step leaves less than half its bandwidth tracks loosely; high gains softer than
    // the low ones are no high gains at all. Only where the gains are derived: set gains are
    // checked as they are (check_feedback).
    const bool derived = !Config::is_set(c.origin(l.kp_key)) && !Config::is_set(c.origin(l.kd_key));
    const bool in_force = std::any_of(laws.begin(), laws.end(), [&](const PdLaw& p) { return p.kp_key == l.kp_key; });
    if (derived && in_force && omega < 0.5 * l.omega) {
      const std::string says = dt_key + ": at dt = " + num(dt) + " s " + l.what + ", with gains derived from the model (" + l.kp_key + ", " + l.kd_key +
                               "), is stable only with a bandwidth of " + num(omega) + " rad/s instead of " + num(l.omega);
      const std::string fix = "; dt <= " + step_up_to(dt * kMaxStep / beta, plant) + " gives it the full bandwidth, or set " + l.kp_key + " and " + l.kd_key;
      if (l.high && omega < kLowOmega)
        throw ConfigError(says + ", below the low gains' " + num(kLowOmega) + " rad/s: these high gains could not track the movement" + fix);
      warnings.push_back(says + ": it tracks the movement more loosely" + fix);
    }
    NumberList kp, kd;
    for (int j = 0; j < n; ++j) {
      kp.push_back(m[j] * omega * omega);
      kd.push_back(2 * l.zeta * m[j] * omega);
    }
    const std::string why = "derived from the model: per joint m = the largest M_jj along the movement, kp = m omega^2, kd = 2 zeta m omega, omega " +
                            num(omega) + " rad/s" + (omega < l.omega ? " (lowered from " + num(l.omega) + " so that dt lambda_max(M^-1 Kd) <= " + num(kMaxStep) + ")" : "") +
                            ", zeta " + num(l.zeta);
    c.derive(l.kp_key, kp, why);
    c.derive(l.kd_key, kd, why);
  }
}

void check_feedback(const Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, std::vector<std::string>& warnings,
                    std::vector<std::string>& notes) {
  const double dt = c.spec().dt;
  auto origin = [&](const std::string& key) { return Config::is_set(c.origin(key)) ? c.origin(key) + ": key '" + key + "'" : "key '" + key + "' (" + c.origin(key) + ")"; };
  for (const auto& law : pd_laws(c)) {
    for (const auto* key : {&law.kp_key, &law.kd_key}) {
      const std::size_t size = (key == &law.kp_key ? law.kp : law.kd).size();
      if (size != 1 && static_cast<int>(size) != plant.dof())
        throw ConfigError(origin(*key) + ": needs one gain for every joint or one per joint (" + std::to_string(plant.dof()) + "), not " + std::to_string(size));
    }
    const Fastest f = fastest(plant, law, movement);
    const double beta = dt * f.mu;
    const std::string where = movement.empty() ? "at the start" : "at t = " + num(f.t) + " s of the movement";
    notes.push_back(law.what + " (" + law.kp_key + " = " + gains_text(law.kp) + ", " + law.kd_key + " = " + gains_text(law.kd) +
                    "): dt lambda_max(M^-1 Kd) = " + num(beta) + " " + where + " (stable below 2)");
    if (beta >= 2) {
      const std::string key = Config::is_set(c.origin("dt")) ? "dt" : law.kd_key;
      throw ConfigError(origin(key) + ": " + law.what + " (" + law.kd_key + " = " + gains_text(law.kd) + ") is unstable at the control step dt = " + num(dt) +
                        " s: its fastest mode, dt lambda_max(M^-1 Kd) = " + num(beta) + " " + where +
                        ", passes 2, beyond which a PD law held over a control step diverges; " + remedy(law, dt, f.mu, plant));
    }
    const Eigen::VectorXd kp = per_joint(plant, law.kp), kd = per_joint(plant, law.kd);
    for (int j = 0; j < plant.dof(); ++j)
      if (kp[j] > 0 && kp[j] * dt >= 2 * kd[j]) {
        warnings.push_back(law.what + " on joint " + std::to_string(j + 1) + " (kp " + num(kp[j]) + ", kd " + num(kd[j]) + ") has too little damping for dt = " +
                           num(dt) + " s: kp dt >= 2 kd, so its error grows slowly; " + law.kd_key + " > " + num(kp[j] * dt / 2) + " there makes it stable");
        break;
      }
  }
}

std::string divergence_causes(const Config& c, const sim::Plant& plant, const Eigen::VectorXd& q, explore::Gains gains) {
  const double dt = c.spec().dt, h = plant.integration_step();
  std::string out = "the control step dt = " + num(dt) + " s";
  if (h > 0) out += " (" + std::to_string(sim::substeps(dt, h)) + " of the model's timestep " + num(h) + " s)";
  const auto laws = pd_laws(c);
  const PdLaw* law = nullptr;  // the law in force: the high gains, or the low ones
  for (const auto& l : laws)
    if ((gains == explore::Gains::high) == (l.kp_key == "explore.completion_kp")) law = &l;
  if (law) {
    const double mu = fastest_mode(plant, per_joint(plant, law->kd), q), beta = dt * mu;
    out += "; " + law->what + " (" + law->kd_key + " = " + gains_text(law->kd) + "): dt lambda_max(M^-1 Kd) = " + num(beta) + " at this posture, ";
    out += beta >= 2 ? "unstable (2 or more): " + remedy(*law, dt, mu, plant) : "stable (below 2)";
    const Eigen::VectorXd kp = per_joint(plant, law->kp), kd = per_joint(plant, law->kd);
    for (int j = 0; j < plant.dof(); ++j)
      if (kp[j] > 0 && kp[j] * dt >= 2 * kd[j]) {
        out += ", but on joint " + std::to_string(j + 1) + " kp dt >= 2 kd (kp " + num(kp[j]) + ", kd " + num(kd[j]) + "): too little damping, " + law->kd_key +
               " > " + num(kp[j] * dt / 2) + " there is stable";
        break;
      }
  }
  const Eigen::VectorXd limit = plant.torque_limit();
  std::string unlimited;
  for (int j = 0; j < limit.size(); ++j)
    if (!std::isfinite(limit[j])) add_item(unlimited, std::to_string(j + 1));
  if (!unlimited.empty())
    out += "; no torque limit on joint " + unlimited + " (plant.max_force is inf and the model gives no ctrlrange): nothing bounded the torques";
  else
    out += "; torques limited to " + num(limit.maxCoeff()) + " N m at most";
  if (gains == explore::Gains::low && c.spec().task == "arm") out += "; the learned model's torque, added to the low gains, may be far off where it has no data";
  return "likely causes it checked: " + out;
}

}  // namespace alm::experiment
