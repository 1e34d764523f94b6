#include "alm/experiment/parts.hpp"

#include <alm/sim/mujoco_plant.hpp>
#include <alm/sim/ode_arm.hpp>
#include <alm/sim/particle.hpp>
#include <alm/sim/two_link_arm.hpp>

#include <cmath>
#include <filesystem>

namespace alm::experiment {

namespace {

// A model file named relative to the configuration file is found beside it.
std::string resolve(const Config& c, const std::string& file) {
  namespace fs = std::filesystem;
  if (file.empty() || fs::path(file).is_absolute() || c.path().empty()) return file;
  return (fs::path(c.path()).parent_path() / file).lexically_normal().string();
}

}  // namespace

std::unique_ptr<sim::Plant> make_plant(const Config& c) {
  const std::string engine = c.spec().plant.engine;
  const std::string task = c.spec().task;
  auto wrong = [&](const std::string& why) { throw ConfigError(c.key_at("plant.engine") + ": " + why); };
  if (engine == "particle") {
    if (task != "particle") wrong("the particle is the plant of task = \"particle\"");
    sim::ParticleParams p;
    p.mass = c.spec().plant.mass;
    p.drag = c.spec().plant.drag;
    p.surface = c.spec().plant.surface;
    p.slope = c.spec().plant.slope;
    p.x0 = c.spec().plant.x0;
    p.v0 = c.spec().plant.v0;
    p.torque_limit = c.spec().plant.max_force;
    try {
      return std::make_unique<sim::Particle>(p);
    } catch (const sim::Error& e) {
      // the slope's own key when the slope is what failed
      const std::string key = std::string(e.what()).find("slope") != std::string::npos ? "plant.slope" : "plant.surface";
      throw ConfigError(c.key_at(key) + ": " + e.what());
    }
  }
  if (task != "arm") wrong("'" + engine + "' is a plant of task = \"arm\"");
  // The arm has as many joints as the waypoints have angles, or for a Cartesian movement as
  // plant.q0 (Config checked they agree).
  const auto& q0 = c.spec().plant.q0;
  const bool cartesian = c.spec().arm.movement != "waypoints";
  const std::string joints_key = cartesian ? "plant.q0" : "arm.waypoints";
  const auto joints = static_cast<int>(cartesian ? q0.size() : c.spec().arm.waypoints.front().size());
  const std::string integ = c.spec().plant.integrator;
  if (engine == "mujoco") {
    sim::MujocoParams mp;
    mp.model = resolve(c, c.spec().plant.model);
    if (integ != "model") {
      if (integ != "euler" && integ != "rk4")
        throw ConfigError(c.key_at("plant.integrator") + ": MuJoCo offers model, euler or rk4");
      mp.integrator = integ;
    }
    if (c.origin("plant.gravity") != "default") mp.gravity = c.spec().plant.gravity;
    if (std::isfinite(c.spec().plant.max_force)) mp.torque_limit = c.spec().plant.max_force;
    auto motors_differ = [&](int motors) {
      return ConfigError(c.key_at("plant.model") + ": " + mp.model + " has " + std::to_string(motors) + " motors; " + joints_key +
                         " (" + c.origin(joints_key) + ") has " + std::to_string(joints) + " angles (one per joint)");
    };
    if (!q0.empty()) mp.q0 = Eigen::Map<const Eigen::VectorXd>(q0.data(), static_cast<Eigen::Index>(q0.size()));
    std::unique_ptr<sim::MujocoPlant> p;
    try {
      p = std::make_unique<sim::MujocoPlant>(mp);
    } catch (const sim::Error& e) {
      if (mp.q0) {  // a model whose motors do not match the waypoints is the likelier cause: say so
        mp.q0.reset();
        std::unique_ptr<sim::MujocoPlant> bare;
        try {
          bare = std::make_unique<sim::MujocoPlant>(mp);
        } catch (const sim::Error&) {
        }
        if (bare && bare->dof() != joints) throw motors_differ(bare->dof());
      }
      throw ConfigError(c.key_at("plant.model") + ": " + e.what());
    }
    if (p->dof() != joints) throw motors_differ(p->dof());
    return p;
  }
  // the closed-form and ODE arms are the thesis's two-link arm
  if (joints != 2) {
    wrong("'" + engine + "' is the two-link arm; arm.waypoints (" + c.origin("arm.waypoints") + ") have " + std::to_string(joints) +
          " angles (an arm with other joints: engine = \"mujoco\" with its MJCF model)");
  }
  sim::ArmParams arm;
  arm.gravity = c.spec().plant.gravity;
  arm.torque_limit = Eigen::Vector2d::Constant(c.spec().plant.max_force);
  if (!q0.empty()) arm.q0 = Eigen::Vector2d(q0[0], q0[1]);
  if (engine == "ode") return std::make_unique<sim::OdeArm>(arm);
  sim::Integrator i = sim::Integrator::rk4;
  if (integ == "euler")
    i = sim::Integrator::euler;
  else if (integ == "semi_implicit_euler")
    i = sim::Integrator::semi_implicit_euler;
  return std::make_unique<sim::AnalyticArm>(arm, i);
}

}  // namespace alm::experiment
