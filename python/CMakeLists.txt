# The alm Python module (pybind11 2.10, Debian's Python 3.11 with NumPy and matplotlib).
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
# The package `alm`: the compiled part alm/_alm and the Python beside it (package/alm/*.py),
# laid out in the build tree as they are installed, so that PYTHONPATH=build/release/python
# imports it.
# No link-time optimisation (pybind11's default in a release build): the libraries it links are
# not compiled for it, so it gains nothing, and GCC 12 warns at the link where it compiles none.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(alm_python module.cpp learners.cpp runs.cpp strategies.cpp curricula.cpp)
set_target_properties(alm_python PROPERTIES OUTPUT_NAME _alm LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/alm)
target_link_libraries(alm_python PRIVATE alm::lwpr alm::ssgp alm::experiment alm_io alm_warnings)
set(ALM_PYTHON_SOURCES alm/__init__.py alm/sklearn.py alm/strategy.py alm/curriculum.py alm/runs.py alm/_alm.pyi alm/py.typed)  # in package/, not beside the scripts: there it would shadow the built one
set(copied)
foreach(f ${ALM_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package/${f})
  list(APPEND copied ${CMAKE_CURRENT_BINARY_DIR}/${f})
endforeach()
add_custom_target(alm_python_package ALL DEPENDS ${copied})
add_dependencies(alm_python alm_python_package)

if(ALM_BUILD_TESTS)
  add_test(NAME python_tests COMMAND ${Python_EXECUTABLE} -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};ALM_BINARY=${PROJECT_BINARY_DIR}/app/alm" TIMEOUT 300)
  # the package's types (the stubs of the compiled part, the annotations of the rest) and the
  # examples written against them, as an editor's checker sees them (Debian's mypy)
  find_program(ALM_MYPY mypy)
  if(ALM_MYPY)
    add_test(NAME python_types COMMAND ${ALM_MYPY} --python-executable ${Python_EXECUTABLE} --no-incremental --cache-dir=/dev/null
                                       ${CMAKE_CURRENT_BINARY_DIR}/alm ${PROJECT_SOURCE_DIR}/examples/pid_completion.py ${PROJECT_SOURCE_DIR}/examples/max_uncertainty.py
                                       ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_strategy.py)
    set_tests_properties(python_types PROPERTIES ENVIRONMENT "MYPYPATH=${CMAKE_CURRENT_BINARY_DIR}" TIMEOUT 300)
  else()
    message(STATUS "mypy not found: the test python_types is left out (scripts/bootstrap installs it)")
  endif()
endif()

# cmake --install puts the package where Debian's Python finds it (ALM_PYTHON_INSTALL_DIR/alm)
install(TARGETS alm_python LIBRARY DESTINATION ${ALM_PYTHON_INSTALL_DIR}/alm)
install(FILES ${copied} DESTINATION ${ALM_PYTHON_INSTALL_DIR}/alm)
