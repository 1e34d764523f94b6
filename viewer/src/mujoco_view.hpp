#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace alm::viewer {

// MuJoCo's own renderer for MJCF plants: the viewer's copy of the model with its own data, set to
// the latest recorded state and drawn into the arm panel before ImGui draws over it, with the
// desired path of the arm's tip and the tip's path in the current trial drawn into the scene.
class MujocoView {
 public:
  using Point = std::array<double, 3>;
  struct TrailPoint {
    Point p;
    float rgba[4];
  };

  explicit MujocoView(const mjModel* m) : m_(m), d_(mj_makeData(m)) {
    mjv_defaultCamera(&cam_);
    mjv_defaultOption(&opt_);
    mjv_defaultScene(&scn_);
    mjr_defaultContext(&con_);
    mjv_makeScene(m_, &scn_, 2000);
    // software rendering (Mesa llvmpipe under Xvfb) is slow: no shadows, reflections or skybox
    scn_.flags[mjRND_SHADOW] = 0;
    scn_.flags[mjRND_REFLECTION] = 0;
    scn_.flags[mjRND_SKYBOX] = 0;
    mjr_makeContext(m_, &con_, mjFONTSCALE_100);
    cam_.type = mjCAMERA_FREE;
    cam_.lookat[0] = 0.0, cam_.lookat[1] = 0.0, cam_.lookat[2] = 0.0;
    cam_.distance = 2.6;
    cam_.azimuth = 90;  // looking along +y at the x-z plane of the arm
    cam_.elevation = 0;
  }
  ~MujocoView() {
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    mj_deleteData(d_);
  }
  MujocoView(const MujocoView&) = delete;
  MujocoView& operator=(const MujocoView&) = delete;

  /// Where the tip is at posture q: the model's last site if it has sites, else the far end (from
  /// its body's origin) of the last body's last geom, its centre if it has no axis.
  Point tip(const double* q, int nq_given) {
    set(q, nq_given);
    mj_kinematics(m_, d_);
    return tip_now();
  }

  /// The desired postures of the movement: their tip path is drawn, and the camera frames every
  /// body and the tip along it (along +y for an arm in the x-z plane, else obliquely).
  void set_movement(const std::vector<std::vector<double>>& postures) {
    desired_.clear();
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    auto grow = [&](const double* p) {
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    };
    for (const auto& q : postures) {
      desired_.push_back(tip(q.data(), static_cast<int>(q.size())));
      grow(desired_.back().data());
      for (int b = 1; b < m_->nbody; ++b) grow(d_->xpos + 3 * b);
    }
    if (postures.empty()) return;
    const double fovy = m_->vis.global.fovy * 3.14159265358979 / 180.0;
    for (int k = 0; k < 3; ++k) cam_.lookat[k] = 0.5 * (lo[k] + hi[k]);
    if (hi[1] - lo[1] < 1e-3) {  // an arm in the x-z plane: seen square on, along +y
      const double span = std::max({hi[0] - lo[0], hi[2] - lo[2], 0.1});
      cam_.distance = 0.5 * 1.3 * span / std::tan(0.5 * fovy);
    } else {  // a spatial arm: from the front left and above, framing the whole movement
      cam_.azimuth = 150;
      cam_.elevation = -20;
      const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.1});
      cam_.distance = 0.5 * 1.2 * span / std::tan(0.5 * fovy) + 0.25 * span;
    }
  }

  /// Draws posture q (the latest state) with the desired tip path (grey) and `trail`.
  void render(const double* q, int nq_given, const std::vector<TrailPoint>& trail, int x, int y, int w, int h) {
    set(q, nq_given);
    mj_forward(m_, d_);
    mjv_updateScene(m_, d_, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
    const float grey[4] = {0.35f, 0.35f, 0.35f, 1.0f};
    const double width = 0.004 * cam_.distance;
    // the desired path a little in front of the trail (towards the camera), so both show
    const double az = cam_.azimuth * 3.14159265358979 / 180.0, el = cam_.elevation * 3.14159265358979 / 180.0;
    const Point front{-3 * width * std::cos(el) * std::cos(az), -3 * width * std::cos(el) * std::sin(az), -3 * width * std::sin(el)};
    auto shifted = [&](const Point& p) { return Point{p[0] + front[0], p[1] + front[1], p[2] + front[2]}; };
    for (std::size_t i = 1; i < desired_.size(); ++i) add_segment(shifted(desired_[i - 1]), shifted(desired_[i]), width, grey);
    for (const auto& t : trail) add_sphere(t.p, 2 * width, t.rgba);
    mjr_render(mjrRect{x, y, w, h}, &scn_, &con_);
  }

 private:
  void set(const double* q, int nq_given) {
    for (int i = 0; i < m_->nq && i < nq_given; ++i) d_->qpos[i] = q[i];
  }

  Point tip_now() const {
    if (m_->nsite > 0) {
      const double* p = d_->site_xpos + 3 * (m_->nsite - 1);
      return {p[0], p[1], p[2]};
    }
    int g = -1;
    for (int i = 0; i < m_->ngeom; ++i)
      if (m_->geom_bodyid[i] == m_->nbody - 1) g = i;
    if (g < 0) {
      const double* p = d_->xpos + 3 * (m_->nbody - 1);
      return {p[0], p[1], p[2]};
    }
    const double* c = d_->geom_xpos + 3 * g;
    const double* r = d_->geom_xmat + 9 * g;
    const int type = m_->geom_type[g];
    const double half = (type == mjGEOM_CAPSULE || type == mjGEOM_CYLINDER) ? m_->geom_size[3 * g + 1] : 0.0;
    const double* origin = d_->xpos + 3 * m_->geom_bodyid[g];
    Point a{}, b{};
    for (int k = 0; k < 3; ++k) a[k] = c[k] + half * r[3 * k + 2], b[k] = c[k] - half * r[3 * k + 2];
    auto dist2 = [&](const Point& p) { return std::pow(p[0] - origin[0], 2) + std::pow(p[1] - origin[1], 2) + std::pow(p[2] - origin[2], 2); };
    return dist2(a) >= dist2(b) ? a : b;
  }

  mjvGeom* new_geom() { return scn_.ngeom < scn_.maxgeom ? scn_.geoms + scn_.ngeom++ : nullptr; }

  void add_segment(const Point& a, const Point& b, double width, const float rgba[4]) {
    if (mjvGeom* g = new_geom()) {
      mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, rgba);
      mjv_makeConnector(g, mjGEOM_CAPSULE, width, a[0], a[1], a[2], b[0], b[1], b[2]);
      g->category = mjCAT_DECOR;
    }
  }

  void add_sphere(const Point& p, double radius, const float rgba[4]) {
    if (mjvGeom* g = new_geom()) {
      const mjtNum size[3] = {radius, radius, radius};
      mjv_initGeom(g, mjGEOM_SPHERE, size, p.data(), nullptr, rgba);
      g->category = mjCAT_DECOR;
    }
  }

  std::vector<Point> desired_;
  const mjModel* m_;
  mjData* d_;
  mjvCamera cam_;
  mjvOption opt_;
  mjvScene scn_;
  mjrContext con_;
};

}  // namespace alm::viewer
