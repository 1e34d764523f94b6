# alm::io — small header-only file helpers shared by the modules (build-time only).
add_library(alm_io INTERFACE)
target_include_directories(alm_io INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
