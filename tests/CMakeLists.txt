find_package(GTest REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

add_library(alm_test_support INTERFACE)
target_include_directories(alm_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(alm_test_support INTERFACE
  ALM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ALM_BINARY="$<TARGET_FILE:alm>"
  ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The stream that once left NaN in a model (tests/lwpr_robustness_test.cpp), kept compressed.
file(ARCHIVE_EXTRACT INPUT ${CMAKE_CURRENT_SOURCE_DIR}/data/particle_seed3_stream.tar.gz
  DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/data)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/particle_seed3_stream.tar.gz)
target_compile_definitions(alm_test_support INTERFACE ALM_TEST_EXTRACTED="${CMAKE_CURRENT_BINARY_DIR}/data")

function(alm_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE alm::lwpr alm_io alm_test_support pugixml::pugixml nlohmann_json::nlohmann_json GTest::gtest_main alm_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

alm_test(lwpr_learning_test lwpr_learning_test.cpp)
target_link_libraries(lwpr_learning_test PRIVATE alm::learn)
alm_test(lwpr_confidence_test lwpr_confidence_test.cpp)
alm_test(lwpr_jacobian_test lwpr_jacobian_test.cpp)
alm_test(lwpr_file_test lwpr_file_test.cpp)
alm_test(lwpr_input_test lwpr_input_test.cpp)
alm_test(lwpr_predict_test lwpr_predict_test.cpp)
alm_test(lwpr_robustness_test lwpr_robustness_test.cpp)
alm_test(lwpr_calibration_test lwpr_calibration_test.cpp)
alm_test(lwpr_extrapolation_test lwpr_extrapolation_test.cpp)
alm_test(lwpr_linear_prior_test lwpr_linear_prior_test.cpp)
alm_test(lwpr_linear_residual_test lwpr_linear_residual_test.cpp)
alm_test(lwpr_screen_test lwpr_screen_test.cpp)
target_include_directories(lwpr_screen_test PRIVATE ${PROJECT_SOURCE_DIR}/lwpr/src)  # the test hooks of geometry.hpp
alm_test(io_test io_test.cpp)
alm_test(formats_test formats_test.cpp)
target_link_libraries(formats_test PRIVATE alm::learn)
alm_test(ssgp_test ssgp_test.cpp)
target_link_libraries(ssgp_test PRIVATE alm::ssgp)
alm_test(ssgp_refit_test ssgp_refit_test.cpp)
target_link_libraries(ssgp_refit_test PRIVATE alm::ssgp)
alm_test(ssgp_file_test ssgp_file_test.cpp)
target_link_libraries(ssgp_file_test PRIVATE alm::ssgp)
alm_test(ssgp_fit_test ssgp_fit_test.cpp)
target_link_libraries(ssgp_fit_test PRIVATE alm::ssgp)
alm_test(cli_test cli_test.cpp)
add_dependencies(cli_test alm)
alm_test(cli_runs_test cli_runs_test.cpp)
add_dependencies(cli_runs_test alm)
alm_test(cli_sweep_output_test cli_sweep_output_test.cpp)
add_dependencies(cli_sweep_output_test alm)
alm_test(cli_manifest_test cli_manifest_test.cpp)
target_link_libraries(cli_manifest_test PRIVATE alm::experiment)
add_dependencies(cli_manifest_test alm)
# A sweep under a seeded schedule of faults (runs and the sweep killed, finished runs damaged, the
# disk filled where a tmpfs can be mounted), resumed to the undisturbed sweep's tables; the long
# version's numbers are in docs/clusters.md.
add_test(NAME chaos_sweep COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/chaos-sweep --alm $<TARGET_FILE:alm> --faults 16 --seeds 2 --disk-full
                                  --work ${CMAKE_CURRENT_BINARY_DIR}/chaos)
set_tests_properties(chaos_sweep PROPERTIES TIMEOUT 600 RESOURCE_LOCK chaos LABELS slow)  # the release build only: seconds of sweeps
add_test(NAME chaos_sweep_slurm COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/chaos-sweep --slurm --alm $<TARGET_FILE:alm> --faults 12 --seeds 2
                                        --work ${CMAKE_CURRENT_BINARY_DIR}/chaos-slurm)
set_tests_properties(chaos_sweep_slurm PROPERTIES TIMEOUT 600 LABELS slurm FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm SKIP_RETURN_CODE 77)

# Sweeps on a real one-node Slurm cluster: the fixture starts scripts/slurm-local (and stops it if
# it started it); where it cannot (not root, no packages) it is skipped, and so are the tests.
add_executable(slurm_test slurm_test.cpp)
target_link_libraries(slurm_test PRIVATE alm_io alm_test_support nlohmann_json::nlohmann_json GTest::gtest_main alm_warnings)
add_dependencies(slurm_test alm)
gtest_discover_tests(slurm_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm TIMEOUT 300)
add_test(NAME slurm_cluster_start COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh start ${CMAKE_CURRENT_BINARY_DIR}/slurm-started)
add_test(NAME slurm_cluster_stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh stop ${CMAKE_CURRENT_BINARY_DIR}/slurm-started)
set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster SKIP_RETURN_CODE 77 LABELS slurm RESOURCE_LOCK slurm)
set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS slurm RESOURCE_LOCK slurm)

function(alm_sim_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE alm::sim alm::control alm_io GTest::gtest_main alm_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
alm_sim_test(sim_test sim_test.cpp)
alm_sim_test(arm7_test arm7_test.cpp)
find_package(mujoco 2.2 REQUIRED)
find_package(pugixml REQUIRED)
target_link_libraries(arm7_test PRIVATE mujoco::mujoco pugixml::pugixml)  # the oracle reads the MJCF file itself

add_executable(viewer_band_test viewer_band_test.cpp)
target_link_libraries(viewer_band_test PRIVATE alm::explore GTest::gtest_main alm_warnings)
target_include_directories(viewer_band_test PRIVATE ${PROJECT_SOURCE_DIR}/viewer/src)
gtest_discover_tests(viewer_band_test DISCOVERY_TIMEOUT 60)

find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # the window's state names ImGui's colours
add_executable(viewer_history_test viewer_history_test.cpp)
target_link_libraries(viewer_history_test PRIVATE alm::viewer GTest::gtest_main alm_warnings PkgConfig::IMGUI)
target_include_directories(viewer_history_test PRIVATE ${PROJECT_SOURCE_DIR}/viewer/src)
gtest_discover_tests(viewer_history_test DISCOVERY_TIMEOUT 60)

add_executable(viewer_test viewer_test.cpp)
target_link_libraries(viewer_test PRIVATE alm_io alm_test_support GTest::gtest_main stb)
target_include_directories(viewer_test PRIVATE /usr/include/stb)
gtest_discover_tests(viewer_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui TIMEOUT 300 RUN_SERIAL TRUE)  # xvfb-run -a: two starting at once may pick the same display
add_dependencies(viewer_test alm)

add_executable(steps_csv_test steps_csv_test.cpp)
target_link_libraries(steps_csv_test PRIVATE alm::experiment alm_io alm_test_support GTest::gtest_main alm_warnings)
target_compile_definitions(steps_csv_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(steps_csv_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(config_test config_test.cpp)
target_link_libraries(config_test PRIVATE alm::experiment alm_io alm_test_support GTest::gtest_main alm_warnings)
target_compile_definitions(config_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(config_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(family_test family_test.cpp)
target_link_libraries(family_test PRIVATE alm::experiment alm_io alm_test_support GTest::gtest_main alm_warnings)
target_compile_definitions(family_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(family_test PRIVATE ${PROJECT_SOURCE_DIR}/experiment/src)
gtest_discover_tests(family_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
add_executable(curricula_test curricula_test.cpp)
target_link_libraries(curricula_test PRIVATE alm::experiment alm_io alm_test_support GTest::gtest_main alm_warnings)
target_compile_definitions(curricula_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(curricula_test PRIVATE ${PROJECT_SOURCE_DIR}/experiment/src)
gtest_discover_tests(curricula_test DISCOVERY_TIMEOUT 60)
add_executable(family_choices_test family_choices_test.cpp)
target_link_libraries(family_choices_test PRIVATE alm::experiment alm_io alm_test_support GTest::gtest_main alm_warnings)
gtest_discover_tests(family_choices_test DISCOVERY_TIMEOUT 60)
add_executable(family_preview_test family_preview_test.cpp)
target_link_libraries(family_preview_test PRIVATE alm::experiment alm_io alm_test_support GTest::gtest_main alm_warnings)
target_compile_definitions(family_preview_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(family_preview_test PRIVATE ${PROJECT_SOURCE_DIR}/experiment/src)
gtest_discover_tests(family_preview_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(experiment_test experiment_test.cpp)
target_link_libraries(experiment_test PRIVATE alm::experiment alm_io alm_test_support GTest::gtest_main alm_warnings)
target_compile_definitions(experiment_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(experiment_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
alm_sim_test(control_test control_test.cpp)

add_executable(explore_test explore_test.cpp)
target_link_libraries(explore_test PRIVATE alm::explore GTest::gtest_main alm_warnings)
gtest_discover_tests(explore_test DISCOVERY_TIMEOUT 60)

add_executable(information_test information_test.cpp)
target_link_libraries(information_test PRIVATE alm::learn GTest::gtest_main alm_warnings)
gtest_discover_tests(information_test DISCOVERY_TIMEOUT 60)

add_executable(novelty_test novelty_test.cpp)
target_link_libraries(novelty_test PRIVATE alm::learn alm_io GTest::gtest_main alm_warnings)
gtest_discover_tests(novelty_test DISCOVERY_TIMEOUT 60)

add_executable(learn_test learn_test.cpp)
target_link_libraries(learn_test PRIVATE alm::learn alm_test_support GTest::gtest_main alm_warnings)
gtest_discover_tests(learn_test DISCOVERY_TIMEOUT 60)

add_executable(async_learner_test async_learner_test.cpp)
target_link_libraries(async_learner_test PRIVATE alm::learn alm_test_support GTest::gtest_main alm_warnings)
gtest_discover_tests(async_learner_test DISCOVERY_TIMEOUT 60)

add_executable(fuzz_replay_test fuzz_replay_test.cpp)
target_link_libraries(fuzz_replay_test PRIVATE alm::experiment alm_io GTest::gtest_main alm_warnings)
target_compile_definitions(fuzz_replay_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fuzz_replay_test DISCOVERY_TIMEOUT 60)

# find_package(alm) from an installed tree: install into a scratch prefix, build a consumer of
# the learner alone and one of the whole toolkit (alm::experiment, alm::viewer).
foreach(consumer install_consumer install_toolkit_consumer)
  add_test(NAME ${consumer}
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${consumer}
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${consumer}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
  set_tests_properties(${consumer} PROPERTIES LABELS "slow" TIMEOUT 300)
endforeach()
add_test(NAME install_relocatable COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_relocatable.sh ${PROJECT_BINARY_DIR}
                                          ${CMAKE_CURRENT_BINARY_DIR}/install_relocatable)
set_tests_properties(install_relocatable PROPERTIES LABELS "slow" TIMEOUT 300)

add_executable(resolve_test resolve_test.cpp)
target_link_libraries(resolve_test PRIVATE alm::experiment alm::lwpr alm_io alm_test_support GTest::gtest_main alm_warnings)
target_compile_definitions(resolve_test PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(resolve_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
