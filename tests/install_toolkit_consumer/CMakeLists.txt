# A project outside ALM that builds on the whole toolkit: its own experiment driver on the
# installed libraries (find_package(alm) with components).
cmake_minimum_required(VERSION 3.25)
project(toolkit_consumer LANGUAGES CXX)
find_package(alm REQUIRED COMPONENTS experiment viewer)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE alm::experiment alm::viewer)
