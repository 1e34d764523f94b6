# libFuzzer targets for the readers of user input: ALM model files, reference
# XML model files, SSGP model files, experiment configurations. Built by the `fuzz` preset (clang, ASan + UBSan,
# assertions on, so that toml++'s own checks run); scripts/fuzz runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (cmake --preset fuzz)")
endif()
find_package(tomlplusplus REQUIRED)
set(ALM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

function(alm_fuzz name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE ${ALM_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${ALM_FUZZ_FLAGS})
endfunction()

alm_fuzz(fuzz_model_alm fuzz_model_alm.cpp)
target_link_libraries(fuzz_model_alm PRIVATE alm::lwpr)
alm_fuzz(fuzz_model_xml fuzz_model_xml.cpp)
target_link_libraries(fuzz_model_xml PRIVATE alm::lwpr)
alm_fuzz(fuzz_model_ssgp fuzz_model_ssgp.cpp)
target_link_libraries(fuzz_model_ssgp PRIVATE alm::ssgp)
# the novelty scale's file (read beside a model; the scale's reader alone, over a small LWPR model)
alm_fuzz(fuzz_novelty_scale fuzz_novelty_scale.cpp)
target_link_libraries(fuzz_novelty_scale PRIVATE alm::learn)
# family_choices.csv's reader (a run's record of an adaptive curriculum's choices, read by replays)
alm_fuzz(fuzz_family_choices fuzz_family_choices.cpp ${PROJECT_SOURCE_DIR}/experiment/src/family_choices.cpp)
target_include_directories(fuzz_family_choices PRIVATE ${PROJECT_SOURCE_DIR}/experiment/include)
target_link_libraries(fuzz_family_choices PRIVATE alm::control alm_io)
# the configuration reader alone (the rest of alm::experiment needs the simulators; of them it
# uses only the particle's surface, to check plant.slope against plant.surface)
find_package(muparser REQUIRED)
set(ALM_CONFIG_SOURCES config.cpp config_checks.cpp config_text.cpp keys.cpp key_names.cpp toml_text.cpp)  # the configuration's files of experiment/src
list(TRANSFORM ALM_CONFIG_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/experiment/src/)
alm_fuzz(fuzz_config fuzz_config.cpp ${ALM_CONFIG_SOURCES} ${PROJECT_SOURCE_DIR}/sim/src/surface.cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/experiment/include ${PROJECT_SOURCE_DIR}/experiment/src
                                               ${PROJECT_SOURCE_DIR}/sim/include)
target_link_libraries(fuzz_config PRIVATE alm::lwpr alm::learn alm::explore tomlplusplus::tomlplusplus alm_io muparser::muparser)
