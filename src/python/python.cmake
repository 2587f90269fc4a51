# The Python module `taskff` (src/python): the C++ extension _taskff (pybind11) and the
# Python package beside it, assembled in build/python/taskff/ (PYTHONPATH=build/python).
#
# The interpreter: Debian's /usr/bin/python3 unless Python_EXECUTABLE is given, since the
# Debian packages the module and its tests need (python3-numpy, python3-pytest) are
# installed for it, not for an interpreter earlier on PATH (pyenv, conda).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "taskff: no Python module (needs python3-dev and pybind11-dev; tools/setup.sh installs them)")
  return()
endif()

set(TASKFF_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/taskff)
pybind11_add_module(taskff_python MODULE
  src/python/convert.cc
  src/python/module.cc
  src/python/bind_plant.cc
  src/python/bind_learner.cc
  src/python/bind_experiment.cc
  src/python/bind_probes.cc
  src/python/bind_stats.cc
  src/python/python_learner.cc)
target_link_libraries(taskff_python PRIVATE taskff_experiments taskff_warnings)
target_compile_definitions(taskff_python PRIVATE  # the bench's protocols, as the program's
  TASKFF_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/docs/results/bench")
if(TASKFF_BUILD_RENDER)  # motion_strip.png after a run, as the program draws it
  target_link_libraries(taskff_python PRIVATE taskff_render)
  target_compile_definitions(taskff_python PRIVATE TASKFF_WITH_RENDER=1)
endif()
set_target_properties(taskff_python PROPERTIES OUTPUT_NAME _taskff LIBRARY_OUTPUT_DIRECTORY ${TASKFF_PYTHON_DIR})
# pybind11's headers are heavy: the module's seven files as two unity files (one per core).
set_target_properties(taskff_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)

# The Python part, copied beside the extension whenever a file of it changes.
file(GLOB TASKFF_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/python/taskff/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/src/python/taskff/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/src/python/taskff/py.typed)
set(TASKFF_PY_COPIES)
foreach(source ${TASKFF_PY_SOURCES})
  get_filename_component(file ${source} NAME)
  add_custom_command(OUTPUT ${TASKFF_PYTHON_DIR}/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${TASKFF_PYTHON_DIR}/${file}
                     DEPENDS ${source})
  list(APPEND TASKFF_PY_COPIES ${TASKFF_PYTHON_DIR}/${file})
endforeach()
# Where this build's sources are: the package of a build tree says when it is older than
# them (taskff/build_tree.py); an installed package has no such file.
file(CONFIGURE OUTPUT ${TASKFF_PYTHON_DIR}/_build_tree.py
     CONTENT "\"\"\"Written by CMake: the sources this build tree's package is built from.\"\"\"\n\nSOURCE_DIR = \"${CMAKE_CURRENT_SOURCE_DIR}\"\n")
add_custom_target(taskff_python_files ALL DEPENDS ${TASKFF_PY_COPIES})
add_dependencies(taskff_python taskff_python_files)

if(TASKFF_BUILD_TESTS)
  add_test(NAME python_module
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   TASKFF_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} TASKFF_TOOL=$<TARGET_FILE:taskff>
                   ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/python)
  set_tests_properties(python_module PROPERTIES LABELS python)
endif()
