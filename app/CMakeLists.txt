find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(alm main.cpp csv.cpp lwpr_commands.cpp fit_command.cpp run_command.cpp sweep_command.cpp doctor_command.cpp huge_pages.cpp)
target_link_libraries(alm PRIVATE alm::lwpr alm::experiment alm::viewer alm_io ZLIB::ZLIB CLI11::CLI11 nlohmann_json::nlohmann_json alm_warnings)
install(TARGETS alm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(alm PRIVATE
  ALM_VERSION="${PROJECT_VERSION}"
  ALM_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/python/alm_plot.py"
  ALM_DATA_INSTALL_DIR="${ALM_DATA_INSTALL_DIR}"
  ALM_PYTHON_INSTALL_DIR="${ALM_PYTHON_INSTALL_DIR}"
  ALM_PYTHON_MODULE_DIR="${PROJECT_BINARY_DIR}/python")
