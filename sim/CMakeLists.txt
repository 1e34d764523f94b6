# alm::sim — plants: the particle on a surface, MJCF robots on MuJoCo, the two-joint arm on ODE
# and in closed form.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(muparser REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_library(alm_sim
  src/plant.cpp
  src/surface.cpp
  src/particle.cpp
  src/two_link_arm.cpp
  src/mujoco_plant.cpp
  src/ode_arm.cpp
  src/ik.cpp)
add_library(alm::sim ALIAS alm_sim)
alm_export(alm_sim sim)
target_link_libraries(alm_sim PUBLIC Eigen3::Eigen PRIVATE mujoco::mujoco muparser::muparser PkgConfig::ODE $<BUILD_INTERFACE:alm_warnings>)
# Where the shipped models live, for tests and defaults.
target_compile_definitions(alm_sim PUBLIC $<BUILD_INTERFACE:ALM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models">)
