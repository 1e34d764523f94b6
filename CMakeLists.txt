cmake_minimum_required(VERSION 3.25)
project(alm VERSION 0.1.0 DESCRIPTION "Active learning in motor control" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ALM_BUILD_APP "Build the alm command line" ON)
option(ALM_BUILD_TESTS "Build the unit tests" ON)
option(ALM_BUILD_BENCH "Build the benchmarks" ON)
option(ALM_BUILD_PYTHON "Build the alm Python module (Debian's /usr/bin/python3)" ON)
option(ALM_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries also go into the Python module

# Warnings for ALM's own targets. Floating-point contraction is off so that results do not
# depend on whether the compiler fuses multiply-adds (promise: same config and seed, same bytes).
add_library(alm_warnings INTERFACE)
target_compile_options(alm_warnings INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off)
# GCC 12 warns of overlapping or oversized copies inside std::string's operator+(const char*,
# std::string&&) where there are none (GCC bugs 105329 and 105651, fixed in GCC 13)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(alm_warnings INTERFACE -Wno-restrict -Wno-stringop-overflow)
  # and, under the sanitizers (the asan preset), of uninitialised reads inside std::regex's states
  # (the std::function each holds) that cannot happen
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    target_compile_options(alm_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

include(GNUInstallDirs)
include(cmake/AlmExport.cmake)
# where cmake --install puts the Python module and the shared data (models, configurations, sweeps,
# the plotting scripts), relative to the prefix: an installed alm finds them beside itself
set(ALM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "where cmake --install puts the alm module, relative to the prefix")
set(ALM_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/alm")
install(DIRECTORY models configs sweeps DESTINATION ${ALM_DATA_INSTALL_DIR})
install(FILES python/alm_files.py python/alm_figures.py python/alm_plot.py python/alm_plot_sweep.py python/alm_report.py python/alm_calibration.py DESTINATION ${ALM_DATA_INSTALL_DIR}/python)
# zlib: model files stored gzip-compressed and read either way (io/include/alm/io/gzip.hpp)
find_package(ZLIB REQUIRED)
add_subdirectory(io)
add_subdirectory(lwpr)
add_subdirectory(ssgp)
add_subdirectory(sim)
add_subdirectory(control)
add_subdirectory(learn)
add_subdirectory(explore)
add_subdirectory(experiment)
add_subdirectory(viewer)

# find_package(alm): every library above as alm::<name> (alm::lwpr needs only Eigen, pugixml and zlib;
# the components above it find their own dependencies, see cmake/almConfig.cmake.in)
include(CMakePackageConfigHelpers)
install(EXPORT almTargets NAMESPACE alm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alm)
configure_package_config_file(cmake/almConfig.cmake.in ${PROJECT_BINARY_DIR}/almConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alm)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/almConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/almConfig.cmake ${PROJECT_BINARY_DIR}/almConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alm)

if(ALM_BUILD_APP)
  add_subdirectory(app)
endif()
if(ALM_BUILD_TESTS)
  enable_testing()  # before python/, which adds its own test
endif()
if(ALM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(ALM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ALM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ALM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
