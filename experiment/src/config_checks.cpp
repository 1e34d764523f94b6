#include "alm/experiment/config.hpp"

#include "keys.hpp"

#include <alm/io/excerpt.hpp>
#include <alm/lwpr.hpp>
#include <alm/sim/surface.hpp>
#include <alm/ssgp.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

namespace alm::experiment {

namespace {

std::string shown(std::string_view text) { return io::excerpt(text); }

// A particle's slope formula must be the derivative of its surface: checked against muParser's
// numeric derivative over the stretch the particle travels (start and goal, 2 m either side).
void check_slope(const std::string& surface, const std::string& slope, double a, double b, const std::string& surface_origin,
                 const std::string& where) {
  std::optional<sim::Surface> exact, numeric;
  try {
    numeric.emplace(surface, "");
  } catch (const std::exception& e) {
    throw ConfigError(surface_origin + ": key 'plant.surface': " + e.what());
  }
  if (slope.empty()) return;  // derived numerically
  try {
    exact.emplace(surface, slope);
  } catch (const std::exception& e) {
    throw ConfigError(where + ": key 'plant.slope': " + e.what());
  }
  const double lo = std::min(a, b) - 2, hi = std::max(a, b) + 2;
  for (int k = 0; k <= 400; ++k) {
    const double x = lo + (hi - lo) * k / 400.0;
    const double d = exact->slope(x), n = numeric->slope(x);
    if (!std::isfinite(d) || !std::isfinite(n)) continue;
    if (std::abs(d - n) > 1e-4 * (1 + std::abs(n))) {
      std::ostringstream m;
      m.precision(6);
      m << where << ": key 'plant.slope' ('" << shown(slope) << "') is not the derivative of plant.surface ('" << shown(surface) << "'): at x = " << x
        << " it gives " << d << ", the surface's numeric derivative " << n << " (leave plant.slope empty to derive it)";
      throw ConfigError(m.str());
    }
  }
}

}  // namespace

void Config::validate_all() const {
  // The learner's parameters must make a valid model for the task's dimensions.
  // The arm has as many joints as its waypoints have angles (the plant is checked against
  // them when it is built); the particle has one.
  const Spec& sp = spec_;
  const std::string& task = sp.task;
  if (task == "particle") {
    const auto& slope = sp.plant.slope;
    if (origin("plant.surface") != "default" || origin("plant.slope") != "default")
      check_slope(sp.plant.surface, slope, sp.plant.x0, sp.goal.x, origin("plant.surface"), origin("plant.slope"));
  }
  const auto& wp = sp.arm.waypoints;
  const auto& du = sp.arm.durations;
  const std::string& movement = sp.arm.movement;
  const auto& q0 = sp.plant.q0;
  auto key_error = [&](const std::string& key, const std::string& what) { return ConfigError(key_at(key) + " " + what); };
  auto check_points = [&](const std::string& key, const NumberTable& t) {
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k].size() != 3)
        throw key_error(key, "needs (x, y, z) per target: target " + std::to_string(k + 1) + " has " + std::to_string(t[k].size()));
  };
  auto check_waypoints = [&](const std::string& key, const NumberTable& w) {
    if (w.size() < 2) throw key_error(key, "needs at least two waypoints");
    if (w[0].empty()) throw key_error(key, "has a waypoint without angles");
    for (std::size_t k = 0; k < w.size(); ++k)
      for (double a : w[k])
        if (!std::isfinite(a)) throw key_error(key, "has an angle that is not finite in waypoint " + std::to_string(k + 1));
    for (std::size_t k = 1; k < w.size(); ++k) {
      if (w[k].size() != w[0].size()) {
        throw ConfigError(key_at(key) + ": waypoint " + std::to_string(k + 1) + " has " + std::to_string(w[k].size()) +
                          " angles, the first " + std::to_string(w[0].size()) + " (one per joint)");
      }
    }
  };
  if (task == "arm" && movement != "waypoints") {
    // a Cartesian movement: the joints are plant.q0's, where the inverse kinematics starts
    if (sp.plant.engine != "mujoco")
      throw key_error("arm.movement", "= " + movement + " needs plant.engine = mujoco (the tip's Jacobians come from MuJoCo)");
    if (q0.empty()) throw key_error("plant.q0", "is needed for arm.movement = " + movement + ": the posture the movement starts from");
    for (const auto& [key, c] : {std::pair<const char*, const NumberList&>{"arm.center", sp.arm.center}, {"heldout.center", sp.heldout.center}}) {
      if (!c.empty() && c.size() != 3) throw key_error(key, "needs (x, y, z), got " + std::to_string(c.size()) + " numbers");
    }
    for (const auto& [key, sz] : {std::pair<const char*, const NumberList&>{"arm.size", sp.arm.size}, {"heldout.size", sp.heldout.size}}) {
      if (sz.empty() && std::string(key) == "heldout.size") continue;
      if (sz.size() != 2 || !(sz[0] > 0) || !(sz[1] > 0) || !std::isfinite(sz[0]) || !std::isfinite(sz[1]))
        throw key_error(key, "needs two positive sizes (half-width, half-height), m");
    }
    if (movement == "reach" && sp.arm.targets.empty())
      throw key_error("arm.targets", "needs at least one target for arm.movement = reach");
    check_points("arm.targets", sp.arm.targets);
    check_points("heldout.targets", sp.heldout.targets);
    if (!sp.heldout.waypoints.empty()) throw key_error("heldout.waypoints", "is for arm.movement = waypoints");
  } else if (task == "arm") {
    for (const auto& [key, v] : {std::pair<const char*, const NumberList&>{"heldout.center", sp.heldout.center}, {"heldout.size", sp.heldout.size}})
      if (!v.empty()) throw key_error(key, "is for a Cartesian arm.movement (figure8, reach)");
    if (!sp.heldout.targets.empty()) throw key_error("heldout.targets", "is for arm.movement = reach");
    const auto& hw = sp.heldout.waypoints;
    if (!hw.empty()) {
      check_waypoints("heldout.waypoints", hw);
      if (hw.size() != wp.size() || hw[0].size() != wp[0].size())
        throw key_error("heldout.waypoints", "needs as many waypoints and angles as arm.waypoints (" + std::to_string(wp.size()) + " of " +
                                                 std::to_string(wp.empty() ? 0 : wp[0].size()) + "), for arm.durations");
    }
  }
  if (task == "arm" && movement == "waypoints") {
    check_waypoints("arm.waypoints", wp);
    if (du.size() != wp.size() - 1) {
      throw ConfigError(key_at("arm.durations") + " needs one duration per segment (" + std::to_string(wp.size() - 1) +
                        " for " + std::to_string(wp.size()) + " waypoints, got " + std::to_string(du.size()) + ")");
    }
    for (double d : du)
      if (!(d > 0) || !std::isfinite(d)) throw ConfigError(key_at("arm.durations") + " must be positive and finite");
    if (!q0.empty() && q0.size() != wp[0].size()) {
      throw ConfigError(key_at("plant.q0") + " has " + std::to_string(q0.size()) + " angles; arm.waypoints (" +
                        origin("arm.waypoints") + ") have " + std::to_string(wp[0].size()) + " (one per joint)");
    }
  }
  // a family varies the arm's movement of its own kind; a curriculum other than fixed needs one
  const FamilySpec& fam = sp.family;
  auto kind_key = [&](const char* key, bool set, const char* kind) {
    if (set && (task != "arm" || movement != kind))
      throw key_error(key, std::string("varies an arm movement of kind ") + kind + " (task = \"arm\", arm.movement = \"" + kind + "\")");
  };
  auto nonzero = [](const NumberList& v) { return std::any_of(v.begin(), v.end(), [](double x) { return x != 0; }); };
  kind_key("family.waypoint_range", fam.waypoint_range > 0, "waypoints");
  kind_key("family.center_range", nonzero(fam.center_range), "figure8");
  kind_key("family.size_range", nonzero(fam.size_range), "figure8");
  kind_key("family.period_range", fam.period_range > 0, "figure8");
  kind_key("family.target_box", !fam.target_box.empty(), "reach");
  for (const auto& [key, set] : {std::pair{"family.start_range", fam.start_range > 0}, std::pair{"family.goal_range", fam.goal_range > 0}})
    if (set && task != "particle") throw key_error(key, "varies the particle's start or goal (task = \"particle\")");
  if (fam.varies() && fam.threshold == 0 && origin("family.threshold") != "default")
    throw key_error("family.threshold", "must be > 0: a family is learned when its median nMSE is at most this (leave it out for the task's)");
  if (sp.curriculum != "fixed" && !fam.varies())
    throw key_error("curriculum", "= " + sp.curriculum + " chooses among the movements of a family: set a range of [family] (family.waypoint_range, ...)");
  if (movement == "figure8" && fam.period_range > 0 && !(fam.period_range < sp.arm.period))
    throw key_error("family.period_range", "must stay below arm.period (" + std::to_string(sp.arm.period) + " s): a period must remain positive");
  if (movement == "figure8" && nonzero(fam.size_range) && !fam.size_range.empty() && sp.arm.size.size() == 2 &&
      !(fam.size_range[0] < sp.arm.size[0] && fam.size_range[1] < sp.arm.size[1]))
    throw key_error("family.size_range", "must stay below arm.size: a size must remain positive");

  const int dof = task != "arm" ? 1 : movement == "waypoints" ? static_cast<int>(wp[0].size()) : static_cast<int>(q0.size());
  const int n_in = 3 * dof, n_out = dof;
  lwpr::Params p(n_in, n_out);
  p.conf_rate = kExperimentConfRate;
  const auto& lwpr_set = lwpr();
  const auto& lwpr_from = learner_origin_.count("lwpr") ? learner_origin_.at("lwpr") : std::map<std::string, std::string>{};
  for (const auto& [k, v] : lwpr_set) {
    try {
      p.set(k, v);
    } catch (const lwpr::Error& e) {
      throw ConfigError(lwpr_from.at(k) + ": key 'lwpr." + k + "': " + e.what());
    }
  }
  try {
    p.validate();
  } catch (const lwpr::Error& e) {
    std::string origin = "lwpr";
    for (const auto& [k, o] : lwpr_from)
      if (std::string(e.what()).find("'" + k + "'") != std::string::npos) origin = o;
    throw ConfigError(origin + ": " + e.what());
  }
  // SSGP's parameters (each set() validates the whole set).
  ssgp::Params q;
  q.n_in = n_in;
  q.n_out = n_out;
  if (learner_.count("ssgp"))
    for (const auto& [k, v] : learner_.at("ssgp")) {
      try {
        q.set(k, v);
      } catch (const ssgp::Error& e) {
        throw ConfigError(learner_origin_.at("ssgp").at(k) + ": key 'ssgp." + k + "': " + e.what());
      }
    }
}

}  // namespace alm::experiment
