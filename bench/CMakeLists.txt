find_package(benchmark REQUIRED)
add_executable(lwpr_bench lwpr_bench.cpp)
target_link_libraries(lwpr_bench PRIVATE alm::lwpr benchmark::benchmark alm_warnings)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE alm::sim benchmark::benchmark alm_warnings)

add_executable(lwpr_cost lwpr_cost.cpp)
target_link_libraries(lwpr_cost PRIVATE alm::lwpr alm_warnings)

# the 7-DOF arm learning online in a 1 kHz loop against the wall clock (issue 13)
add_executable(realtime_bench realtime_bench.cpp)
target_link_libraries(realtime_bench PRIVATE alm::experiment alm_warnings)
target_compile_definitions(realtime_bench PRIVATE ALM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
