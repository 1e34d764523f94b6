# alm::lwpr — the LWPR learner, usable on its own (find_package(alm) then link alm::lwpr).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)

add_library(alm_lwpr
  src/params.cpp
  src/field.cpp
  src/calibration.cpp
  src/model.cpp
  src/model_file.cpp
  src/xml_file.cpp)
add_library(alm::lwpr ALIAS alm_lwpr)
set_target_properties(alm_lwpr PROPERTIES EXPORT_NAME lwpr POSITION_INDEPENDENT_CODE ON)
target_include_directories(alm_lwpr PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(alm_lwpr PUBLIC cxx_std_20)
target_link_libraries(alm_lwpr PUBLIC Eigen3::Eigen PRIVATE pugixml::pugixml $<BUILD_INTERFACE:alm_io> $<BUILD_INTERFACE:alm_warnings>)

include(CMakePackageConfigHelpers)
install(TARGETS alm_lwpr EXPORT almTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT almTargets NAMESPACE alm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alm)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/almConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/almConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/almConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/almConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/almConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/alm)
