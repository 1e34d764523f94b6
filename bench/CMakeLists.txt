find_package(benchmark REQUIRED)
add_executable(lwpr_bench lwpr_bench.cpp)
target_link_libraries(lwpr_bench PRIVATE alm::lwpr alm::learn benchmark::benchmark alm_warnings)

add_executable(ssgp_bench ssgp_bench.cpp)
target_link_libraries(ssgp_bench PRIVATE alm::ssgp alm::lwpr alm::learn benchmark::benchmark alm_warnings)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE alm::sim benchmark::benchmark alm_warnings)

# A short run of each learner's benchmark in the tests: it prints every case's arithmetic floor
# beside its time (the ratios themselves are measured by hand: docs/learners.md, "Speed").
if(ALM_BUILD_TESTS)
  add_test(NAME lwpr_bench_prints_floors COMMAND lwpr_bench --benchmark_filter=predict/conf_cross_2to1 --benchmark_min_time=0.01)
  add_test(NAME ssgp_bench_prints_floors COMMAND ssgp_bench --benchmark_filter=predict_var/cross_2to1 --benchmark_min_time=0.01)
  set_tests_properties(lwpr_bench_prints_floors ssgp_bench_prints_floors PROPERTIES
    PASS_REGULAR_EXPRESSION "floor_us=[0-9.]+[munk]? .*x_floor=[0-9.]+" FAIL_REGULAR_EXPRESSION "error|ERROR|nan|inf" LABELS "slow" TIMEOUT 120)
endif()

add_executable(lwpr_cost lwpr_cost.cpp)
target_link_libraries(lwpr_cost PRIVATE alm::lwpr alm_warnings)

# what an adaptive curriculum's choice costs against a trial, on the 7-DOF arm's family
add_executable(curriculum_bench curriculum_bench.cpp)
target_link_libraries(curriculum_bench PRIVATE alm::experiment alm_warnings)
target_compile_definitions(curriculum_bench PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# the 7-DOF arm learning online in a 1 kHz loop against the wall clock
add_executable(realtime_bench realtime_bench.cpp)
target_link_libraries(realtime_bench PRIVATE alm::experiment alm_warnings)
target_compile_definitions(realtime_bench PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A short run of it in the tests: it starts, keeps its loop, and prints the JSON line it promises
# (the goals themselves are measured by hand: docs/robots.md, "Seven joints").
if(ALM_BUILD_TESTS)
  add_test(NAME realtime_bench_runs
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:realtime_bench> -P ${CMAKE_CURRENT_SOURCE_DIR}/realtime_bench_check.cmake)
  set_tests_properties(realtime_bench_runs PROPERTIES LABELS "slow" TIMEOUT 120)
endif()
