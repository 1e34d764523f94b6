# The alm Python module (pybind11 2.10, Debian's Python 3.11 with NumPy and matplotlib).
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(alm_python module.cpp learners.cpp runs.cpp)
set_target_properties(alm_python PROPERTIES OUTPUT_NAME alm LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(alm_python PRIVATE alm::lwpr alm::ssgp alm::experiment alm_io)

if(ALM_BUILD_TESTS)
  add_test(NAME python_tests COMMAND ${Python_EXECUTABLE} -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" TIMEOUT 300)
endif()

# cmake --install puts the module where Debian's Python finds it (ALM_PYTHON_INSTALL_DIR, top level)
install(TARGETS alm_python LIBRARY DESTINATION ${ALM_PYTHON_INSTALL_DIR})
