# alm::explore — exploration strategies behind the Explorer interface, one file each.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(alm_explore
  src/explorer.cpp
  src/setpoint_cloud.cpp
  src/shifting_setpoint.cpp
  src/pid_completion.cpp
  src/pid_always.cpp
  src/random_baseline.cpp
  src/none.cpp)
add_library(alm::explore ALIAS alm_explore)
alm_export(alm_explore explore)
target_link_libraries(alm_explore PUBLIC Eigen3::Eigen PRIVATE alm::control $<BUILD_INTERFACE:alm_warnings>)
