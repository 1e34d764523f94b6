# alm::control — trajectories (bang-bang, minimum jerk, Cartesian paths), PID, computed-torque control.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(alm_control src/bang_bang.cpp src/min_jerk.cpp src/pid.cpp src/computed_torque.cpp src/cartesian.cpp)
add_library(alm::control ALIAS alm_control)
alm_export(alm_control control)
target_link_libraries(alm_control PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:alm_warnings>)
