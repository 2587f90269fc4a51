cmake_minimum_required(VERSION 3.22)
project(taskff VERSION 0.1.0 LANGUAGES C CXX)

# taskff: a MuJoCo testbed for learning task-dependent feedforward control.
# Targets: taskff_core (src/), taskff_learners (learners/), the taskff program and
# benchmarks (tools/), GoogleTest suites (tests/). Dependencies: Debian 12 packages only.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TASKFF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TASKFF_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TASKFF_BUILD_RENDER "Build off-screen rendering (taskff render)" ON)
option(TASKFF_FUZZ "Build the libFuzzer targets (clang; see the fuzz preset)" OFF)
set(TASKFF_GL_BACKEND "OSMESA" CACHE STRING "Off-screen OpenGL backend: OSMESA or EGL")
set_property(CACHE TASKFF_GL_BACKEND PROPERTY STRINGS OSMESA EGL)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Debian's mujocoConfig.cmake lists /usr/include/libqhull_r/ as an include directory
# that libmujoco-dev does not install, which makes the imported target unusable.
# Locate the header and library directly instead.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
add_library(taskff_mujoco INTERFACE)
target_include_directories(taskff_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(taskff_mujoco INTERFACE ${MUJOCO_LIBRARY})

# Warnings per target, not globally.
add_library(taskff_warnings INTERFACE)
target_compile_options(taskff_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)

# --- core library --------------------------------------------------------------------
add_library(taskff_core
  src/analytic_plant.cc
  src/arm_plant.cc
  src/bspline.cc
  src/csv.cc
  src/json_util.cc
  src/lm.cc
  src/mujoco_util.cc
  src/plant.cc
  src/plant_registry.cc
  src/random.cc
  src/rbf.cc
  src/rls.cc
  src/certainty_equivalent.cc
  src/change_detector.cc
  src/scene.cc
  src/task_box.cc
  src/tasks.cc
  src/trajectory.cc
)
target_include_directories(taskff_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(taskff_core PUBLIC cxx_std_17)
target_link_libraries(taskff_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json taskff_mujoco Threads::Threads
                                  PRIVATE taskff_warnings)
target_compile_definitions(taskff_core PRIVATE
  TASKFF_DEFAULT_MODEL="${CMAKE_CURRENT_SOURCE_DIR}/models/flexible_arm.xml"
  TASKFF_VERSION="${PROJECT_VERSION}")

# --- learners ---------------------------------------------------------------------------
add_library(taskff_learners
  learners/adaptive_affine.cc
  learners/best_fit.cc
  learners/ceiling.cc
  learners/fixed_interpolation.cc
  learners/learner.cc
  learners/sensitivity.cc
  learners/single_task.cc
  learners/zero.cc
)
target_compile_features(taskff_learners PUBLIC cxx_std_17)
target_link_libraries(taskff_learners PUBLIC taskff_core PRIVATE taskff_warnings)

# --- experiments (the loop, held-out evaluation, result files, plots) ---------------------
add_library(taskff_experiments src/experiment.cc src/plot.cc src/sweep.cc)
target_link_libraries(taskff_experiments PUBLIC taskff_learners PRIVATE taskff_warnings)
target_compile_definitions(taskff_experiments PRIVATE TASKFF_VERSION="${PROJECT_VERSION}")

# --- rendering (its own target: core and learners build and test without it) ------------
if(TASKFF_BUILD_RENDER)
  find_package(PNG REQUIRED)
  if(NOT TASKFF_GL_BACKEND MATCHES "^(OSMESA|EGL)$")
    message(FATAL_ERROR "TASKFF_GL_BACKEND must be OSMESA or EGL, got '${TASKFF_GL_BACKEND}'")
  endif()
  add_library(taskff_render src/gl_context.cc src/png_writer.cc src/renderer.cc src/render_motion.cc)
  target_link_libraries(taskff_render PUBLIC taskff_core PNG::PNG ${CMAKE_DL_LIBS} PRIVATE taskff_warnings)
  target_compile_definitions(taskff_render PRIVATE TASKFF_GL_EGL=$<STREQUAL:${TASKFF_GL_BACKEND},EGL>)
endif()

# --- programs --------------------------------------------------------------------------
add_executable(taskff tools/taskff.cc)
target_link_libraries(taskff PRIVATE taskff_experiments CLI11::CLI11 taskff_warnings)
target_compile_definitions(taskff PRIVATE TASKFF_VERSION="${PROJECT_VERSION}")
if(TASKFF_BUILD_RENDER)
  target_link_libraries(taskff PRIVATE taskff_render)
  target_compile_definitions(taskff PRIVATE TASKFF_WITH_RENDER=1)
endif()

if(TASKFF_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_plant tools/bench_plant.cc)
  target_link_libraries(bench_plant PRIVATE taskff_core benchmark::benchmark taskff_warnings)
  if(TASKFF_BUILD_RENDER)
    add_executable(bench_render tools/bench_render.cc)
    target_link_libraries(bench_render PRIVATE taskff_render taskff_warnings)
  endif()
  add_executable(bench_learners tools/bench_learners.cc)
  target_link_libraries(bench_learners PRIVATE taskff_learners benchmark::benchmark taskff_warnings)
  # It replaces operator new to count allocations; GCC 12 misreads the free() in it.
  target_compile_options(bench_learners PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)
endif()

# --- fuzz targets (libFuzzer): the scene parser, the state loader, the CLI lists ------------
if(TASKFF_FUZZ)
  foreach(target fuzz_scene fuzz_state fuzz_cli)
    add_executable(${target} tests/${target}.cc)
    target_link_libraries(${target} PRIVATE taskff_experiments)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# --- tests -------------------------------------------------------------------------------
if(TASKFF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # taskff_add_test(NAME LABEL sources...): one test file per unit, labelled for ctest -L.
  macro(taskff_add_test name label)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE taskff_experiments GTest::gtest GTest::gtest_main
                                          taskff_warnings)
    target_compile_definitions(${name} PRIVATE
      TASKFF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      TASKFF_TOOL="$<TARGET_FILE:taskff>")
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endmacro()

  taskff_add_test(bspline_test unit tests/bspline_test.cc)
  taskff_add_test(task_box_test unit tests/task_box_test.cc)
  taskff_add_test(random_test unit tests/random_test.cc)
  taskff_add_test(analytic_plant_test unit tests/analytic_plant_test.cc)
  taskff_add_test(arm_plant_test unit tests/arm_plant_test.cc)
  taskff_add_test(taskff_cli_test unit tests/taskff_cli_test.cc)
  taskff_add_test(rbf_test unit tests/rbf_test.cc)
  taskff_add_test(lm_test unit tests/lm_test.cc)
  taskff_add_test(learner_test unit tests/learner_test.cc)
  taskff_add_test(zero_test unit tests/zero_test.cc)
  taskff_add_test(fixed_interpolation_test unit tests/fixed_interpolation_test.cc)
  taskff_add_test(single_task_test unit tests/single_task_test.cc)
  taskff_add_test(sensitivity_test unit tests/sensitivity_test.cc)
  taskff_add_test(rls_test unit tests/rls_test.cc)
  taskff_add_test(certainty_equivalent_test unit tests/certainty_equivalent_test.cc)
  taskff_add_test(change_detector_test unit tests/change_detector_test.cc)
  taskff_add_test(adaptive_affine_test unit tests/adaptive_affine_test.cc)
  taskff_add_test(best_fit_test unit tests/best_fit_test.cc)
  taskff_add_test(ceiling_test unit tests/ceiling_test.cc)
  taskff_add_test(tasks_test unit tests/tasks_test.cc)
  taskff_add_test(scene_test unit tests/scene_test.cc)
  taskff_add_test(experiment_test unit tests/experiment_test.cc)
  taskff_add_test(registry_test unit tests/registry_test.cc)
  taskff_add_test(reliability_test unit tests/reliability_test.cc)
  add_dependencies(reliability_test taskff)
  taskff_add_test(sweep_test unit tests/sweep_test.cc)
  add_dependencies(sweep_test taskff)
  taskff_add_test(refusal_test unit tests/refusal_test.cc)
  add_dependencies(refusal_test taskff)
  # A one-node Slurm runs a sweep's job array (root, slurm-wlm, munge); 77: skipped, with why.
  add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm_test.sh $<TARGET_FILE:taskff>
                                    ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(slurm_sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77)
  if(TASKFF_BUILD_RENDER)
    taskff_add_test(renderer_test render tests/renderer_test.cc)
    target_link_libraries(renderer_test PRIVATE taskff_render)
    string(TOLOWER "${TASKFF_GL_BACKEND}" backend)  # the tests check they ran on it
    target_compile_definitions(renderer_test PRIVATE TASKFF_GL_BACKEND_NAME="${backend}")
  endif()
  add_dependencies(taskff_cli_test taskff)
endif()
