#pragma once

#include <mujoco/mujoco.h>

namespace alm::viewer {

// MuJoCo's own renderer for MJCF plants: the viewer's copy of the model with its own data, set to
// the latest recorded state and drawn into the arm panel before ImGui draws over it.
class MujocoView {
 public:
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

  void render(const double* q, int nq_given, int x, int y, int w, int h) {
    for (int i = 0; i < m_->nq && i < nq_given; ++i) d_->qpos[i] = q[i];
    mj_forward(m_, d_);
    mjv_updateScene(m_, d_, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
    mjr_render(mjrRect{x, y, w, h}, &scn_, &con_);
  }

 private:
  const mjModel* m_;
  mjData* d_;
  mjvCamera cam_;
  mjvOption opt_;
  mjvScene scn_;
  mjrContext con_;
};

}  // namespace alm::viewer
