# alm::ssgp — incremental sparse-spectrum GP regression (I-SSGPR), usable on its own
# (find_package(alm) then link alm::ssgp).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

find_package(Threads REQUIRED)
add_library(alm_ssgp src/params.cpp src/model.cpp src/hyper.cpp src/file.cpp src/information.cpp src/refit.cpp)
add_library(alm::ssgp ALIAS alm_ssgp)
set_target_properties(alm_ssgp PROPERTIES POSITION_INDEPENDENT_CODE ON)
alm_export(alm_ssgp ssgp)
target_compile_features(alm_ssgp PUBLIC cxx_std_20)
target_link_libraries(alm_ssgp PUBLIC Eigen3::Eigen Threads::Threads PRIVATE ZLIB::ZLIB $<BUILD_INTERFACE:alm_io> $<BUILD_INTERFACE:alm_warnings>)
