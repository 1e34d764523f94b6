find_package(benchmark REQUIRED)
add_executable(lwpr_bench lwpr_bench.cpp)
target_link_libraries(lwpr_bench PRIVATE alm::lwpr benchmark::benchmark alm_warnings)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE alm::sim benchmark::benchmark alm_warnings)

add_executable(lwpr_cost lwpr_cost.cpp)
target_link_libraries(lwpr_cost PRIVATE alm::lwpr alm_warnings)
