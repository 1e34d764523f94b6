# A project outside ALM that only wants the learner.
cmake_minimum_required(VERSION 3.25)
project(lwpr_consumer LANGUAGES CXX)
find_package(alm REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE alm::lwpr)
