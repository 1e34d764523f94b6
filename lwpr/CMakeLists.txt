# alm::lwpr — the LWPR learner, usable on its own (find_package(alm) then link alm::lwpr).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)

add_library(alm_lwpr
  src/params.cpp
  src/field.cpp
  src/calibration.cpp
  src/model.cpp
  src/model_copy.cpp
  src/screen.cpp
  src/model_file.cpp
  src/xml_file.cpp)
add_library(alm::lwpr ALIAS alm_lwpr)
set_target_properties(alm_lwpr PROPERTIES POSITION_INDEPENDENT_CODE ON)
alm_export(alm_lwpr lwpr)
target_compile_features(alm_lwpr PUBLIC cxx_std_20)
target_link_libraries(alm_lwpr PUBLIC Eigen3::Eigen PRIVATE pugixml::pugixml ZLIB::ZLIB $<BUILD_INTERFACE:alm_io> $<BUILD_INTERFACE:alm_warnings>)

