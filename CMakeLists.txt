cmake_minimum_required(VERSION 3.22)
# The version is written once, in the Python package (pyproject.toml reads it too).
file(STRINGS src/python/taskff/_version.py TASKFF_VERSION_LINE REGEX "^__version__ = ")
string(REGEX REPLACE "^__version__ = \"([0-9.]+)\"$" "\\1" TASKFF_VERSION_FROM_PY "${TASKFF_VERSION_LINE}")
project(taskff VERSION ${TASKFF_VERSION_FROM_PY} LANGUAGES C CXX)

# taskff: a MuJoCo testbed for learning task-dependent feedforward control.
# Targets: a library per layer of src/ (taskff_io, _numerics, _plants, _experiments,
# _render), taskff_learners (learners/), the taskff program and benchmarks (tools/),
# GoogleTest suites (tests/), each linked to the layer it tests. Dependencies: Debian 12 packages only.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TASKFF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TASKFF_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TASKFF_BUILD_RENDER "Build off-screen rendering (taskff render)" ON)
option(TASKFF_FUZZ "Build the libFuzzer targets (clang; see the fuzz preset)" OFF)
# OFF in the sanitizer build: it leaves out the plants' and the learners' unit tests (the
# learners run under it through the experiments' and the program's tests) and the
# end-to-end tests of kills and resumes (label e2e), which take most of its time.
option(TASKFF_ALL_TESTS "Build every test program (else the sanitizer build's subset)" ON)
option(TASKFF_PYTHON "Build the Python module (src/python) when pybind11 is found" ON)
set(TASKFF_GL_BACKEND "OSMESA" CACHE STRING "Off-screen OpenGL backend: OSMESA or EGL")
set_property(CACHE TASKFF_GL_BACKEND PROPERTY STRINGS OSMESA EGL)

# ccache when installed (Debian's ccache): a rebuild, another preset or a fresh clone
# recompiles only what changed. TASKFF_CCACHE=OFF builds without it.
option(TASKFF_CCACHE "Compile through ccache when it is installed" ON)
find_program(TASKFF_CCACHE_PROGRAM ccache)
if(TASKFF_CCACHE AND TASKFF_CCACHE_PROGRAM)
  # Paths relative to the source (BASEDIR) and the build folder left out of the hash
  # (NOHASHDIR): the egl and default presets share every object they compile alike.
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${TASKFF_CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_C_COMPILER_LAUNCHER})
endif()

# The Python module links the libraries into a shared object: everything is compiled as
# position-independent code when it is built (-fPIC for every target alike, so that one
# precompiled header serves the libraries, the programs and the tests).
if(TASKFF_PYTHON)
  add_compile_options(-fPIC)
endif()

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
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wmissing-declarations>)

# --- the layers: one library per folder of src/, each linked only to the layers below --
# io (JSON, CSV, durable files, plots) < numerics (RBF, least squares, the solves, random
# streams) < plants (the plant interface, the arm and the analytic plant, MuJoCo, offline
# LM on a plant) < learners/ < experiments (scenes, the run, held-out, checkpoints,
# results, comparisons, sweeps); rendering sits on plants. An include that runs upward
# is a link error.
add_library(taskff_io src/io/cache.cc src/io/csv.cc src/io/files.cc src/io/json_numbers.cc
                      src/io/json_parse.cc src/io/option_reader.cc src/io/output_folder.cc
                      src/io/parallel.cc src/io/plot.cc src/io/sealed_json.cc src/io/stop.cc
                      src/io/text.cc)
target_include_directories(taskff_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(taskff_io PUBLIC cxx_std_17)
target_link_libraries(taskff_io PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                                PRIVATE taskff_warnings)
# The version as a generated header (not a definition: every target reuses one PCH).
configure_file(src/io/version.h.in ${CMAKE_BINARY_DIR}/generated/taskff_version.h @ONLY)
target_include_directories(taskff_io PUBLIC ${CMAKE_BINARY_DIR}/generated)

add_library(taskff_numerics
  src/numerics/bootstrap.cc
  src/numerics/bspline.cc
  src/numerics/certainty_equivalent.cc
  src/numerics/change_detector.cc
  src/numerics/levenberg_marquardt.cc
  src/numerics/random.cc
  src/numerics/rbf.cc
  src/numerics/rls.cc
  src/numerics/svd.cc
  src/numerics/task_box.cc
)
target_link_libraries(taskff_numerics PUBLIC taskff_io PRIVATE taskff_warnings)

add_library(taskff_plants
  src/plants/analytic_plant.cc
  src/plants/arm_model.cc
  src/plants/arm_modes.cc
  src/plants/arm_options.cc
  src/plants/arm_parameters.cc
  src/plants/arm_model_values.cc
  src/plants/arm_plant.cc
  src/plants/arm_record.cc
  src/plants/arm_servo.cc
  src/plants/arm_tangent.cc
  src/plants/arm_structure.cc
  src/plants/channel_map_plant.cc
  src/plants/counting_plant.cc
  src/plants/task_plan.cc
  src/plants/identification.cc
  src/plants/mujoco_util.cc
  src/plants/plant.cc
  src/plants/plant_registry.cc
  src/plants/trajectory.cc
)
target_link_libraries(taskff_plants PUBLIC taskff_numerics taskff_mujoco PRIVATE taskff_warnings)
target_compile_definitions(taskff_plants PRIVATE
  TASKFF_DEFAULT_MODEL="${CMAKE_CURRENT_SOURCE_DIR}/models/flexible_arm.xml")

# --- learners ---------------------------------------------------------------------------
add_library(taskff_learners
  learners/adaptive_affine.cc
  learners/best_fit.cc
  learners/ceiling.cc
  learners/fixed_interpolation.cc
  learners/learner.cc
  learners/learner_toolkit.cc
  learners/model_plans.cc
  learners/node_optima.cc
  learners/probed_gauss_newton.cc
  learners/identified_model.cc
  learners/registry.cc
  learners/sensitivity.cc
  learners/single_task.cc
  learners/zero.cc
)
target_link_libraries(taskff_learners PUBLIC taskff_plants PRIVATE taskff_warnings)

# --- experiments (scenes, the loop, held-out evaluation, result files, comparisons, sweeps)
add_library(taskff_experiments
  src/experiments/bench.cc
  src/experiments/bench_baselines.cc
  src/experiments/bench_scorecard.cc
  src/experiments/checkpoint.cc
  src/experiments/comparison.cc
  src/experiments/comparison_stats.cc
  src/experiments/heldout_pool.cc
  src/experiments/learning_probes.cc
  src/experiments/refinement.cc
  src/experiments/report.cc
  src/experiments/report_motion.cc
  src/experiments/run_files.cc
  src/experiments/run_folder.cc
  src/experiments/run_logs.cc
  src/experiments/run_plots.cc
  src/experiments/run_result.cc
  src/experiments/run.cc
  src/experiments/runs_plot.cc
  src/experiments/saved_learner.cc
  src/experiments/scene.cc
  src/experiments/scene_compare.cc
  src/experiments/scene_settings.cc
  src/experiments/scene_learner.cc
  src/experiments/sweep.cc
  src/experiments/sweep_run.cc
  src/experiments/sweep_collect.cc
  src/experiments/tasks.cc
)
target_link_libraries(taskff_experiments PUBLIC taskff_learners PRIVATE taskff_warnings)

# --- rendering (its own target: the rest builds and tests without it) --------------------
if(TASKFF_BUILD_RENDER)
  find_package(PNG REQUIRED)
  if(NOT TASKFF_GL_BACKEND MATCHES "^(OSMESA|EGL)$")
    message(FATAL_ERROR "TASKFF_GL_BACKEND must be OSMESA or EGL, got '${TASKFF_GL_BACKEND}'")
  endif()
  add_library(taskff_render src/rendering/gl_context.cc src/rendering/png_writer.cc src/rendering/renderer.cc
                            src/rendering/render_motion.cc
                            src/rendering/video_pipe.cc)
  target_link_libraries(taskff_render PUBLIC taskff_plants PNG::PNG ${CMAKE_DL_LIBS} PRIVATE taskff_warnings)
  target_compile_definitions(taskff_render PRIVATE TASKFF_GL_EGL=$<STREQUAL:${TASKFF_GL_BACKEND},EGL>)
endif()

# --- precompiled headers: Eigen, nlohmann/json and the standard library parsed once per
# build for the libraries and once for the tests (with GoogleTest), not once per file.
option(TASKFF_PCH "Precompile the heavy headers once per build" ON)
set(TASKFF_PCH_HEADERS <Eigen/Dense> <nlohmann/json.hpp> <algorithm> <cmath> <cstdio> <filesystem> <fstream>
    <map> <memory> <sstream> <stdexcept> <string> <vector>)
macro(taskff_reuse_pch owner)
  if(TASKFF_PCH)
    foreach(t ${ARGN})
      target_precompile_headers(${t} REUSE_FROM ${owner})
    endforeach()
  endif()
endmacro()
# Unity builds: each library and test program compiled as batches of up to 8 files, so
# that the Eigen and JSON templates its files share are instantiated once per batch (8
# measured 351 s of compiler CPU against 403 s with 4, and 16 gave no more;
# TASKFF_UNITY=OFF for one file each). The Ninja generator (the presets') compiles a
# layer's files while the layer below still compiles; only linking waits.
option(TASKFF_UNITY "Compile each library as unity batches" ON)
set(TASKFF_UNITY_BATCH 8 CACHE STRING "Files per unity batch")
if(TASKFF_UNITY)
  set_target_properties(taskff_io taskff_numerics taskff_plants taskff_learners taskff_experiments
                        PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${TASKFF_UNITY_BATCH})
endif()
if(TASKFF_PCH)
  target_precompile_headers(taskff_io PRIVATE ${TASKFF_PCH_HEADERS})
  taskff_reuse_pch(taskff_io taskff_numerics taskff_plants taskff_learners taskff_experiments)
  if(TASKFF_BUILD_RENDER)
    taskff_reuse_pch(taskff_io taskff_render)
  endif()
endif()

# --- programs --------------------------------------------------------------------------
add_executable(taskff
  src/cli/bench.cc
  src/cli/collect.cc
  src/cli/compare.cc
  src/cli/eval.cc
  src/cli/list.cc
  src/cli/jobs.cc
  src/cli/main.cc
  src/cli/render.cc
  src/cli/report.cc
  src/cli/run.cc
  src/cli/scene_flags.cc
  src/cli/simulate.cc
  src/cli/sweep.cc
)
target_link_libraries(taskff PRIVATE taskff_experiments CLI11::CLI11 taskff_warnings)
# The bench's protocols and stored baselines (docs/results/bench), found by name.
target_compile_definitions(taskff PRIVATE
  TASKFF_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/docs/results/bench")
taskff_reuse_pch(taskff_io taskff)
if(TASKFF_UNITY)  # one file per subcommand, compiled together: CLI11 parsed once per batch
  set_target_properties(taskff PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
endif()
if(TASKFF_BUILD_RENDER)
  target_link_libraries(taskff PRIVATE taskff_render)
  target_compile_definitions(taskff PRIVATE TASKFF_WITH_RENDER=1)
endif()

if(TASKFF_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_plant tools/bench_plant.cc)
  target_link_libraries(bench_plant PRIVATE taskff_plants benchmark::benchmark taskff_warnings)
  target_compile_definitions(bench_plant PRIVATE TASKFF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  if(TASKFF_BUILD_RENDER)
    add_executable(bench_render tools/bench_render.cc)
    target_link_libraries(bench_render PRIVATE taskff_render taskff_warnings)
  endif()
  add_executable(bench_learners tools/bench_learners.cc)
  target_link_libraries(bench_learners PRIVATE taskff_learners benchmark::benchmark taskff_warnings)
  # It replaces operator new to count allocations; GCC 12 misreads the free() in it.
  target_compile_options(bench_learners PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)
endif()

# --- the Python module (src/python): build/python/taskff, with pybind11 (Debian pybind11-dev)
if(TASKFF_PYTHON)
  include(src/python/python.cmake)
endif()

# --- fuzz targets (libFuzzer): the scene reader, the state and checkpoint loaders, the CLI
# lists, and the readers of taskff's own folders (CSV, markers and seals, cache entries, plans)
if(TASKFF_FUZZ)
  foreach(target fuzz_scene fuzz_state fuzz_checkpoint fuzz_cli fuzz_files)
    add_executable(${target} tests/${target}.cc)
    target_link_libraries(${target} PRIVATE taskff_experiments)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${target} PRIVATE TASKFF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endforeach()
endif()

# --- tests -------------------------------------------------------------------------------
if(TASKFF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # taskff_add_tests(NAME LABEL LAYER sources...): the test files of one layer (one file
  # per unit) as one program, labelled for ctest -L, linked to the layer it tests (and so
  # to the layers below it only). Compiled as unity batches of up to 8 files, so that the
  # GoogleTest and Eigen code they share is instantiated once per batch, and linked once
  # instead of once per file. Each test file's helpers are in its own anonymous namespace;
  # shared ones are in tests/test_util.h.
  macro(taskff_add_tests name label layer)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE ${layer} GTest::gtest GTest::gtest_main taskff_warnings)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # -O1: the tests run the libraries' -O2 code; their own code is assertions and set-up,
    # and compiles in two thirds of the time.
    target_compile_options(${name} PRIVATE $<$<CONFIG:RelWithDebInfo>:-O1>)
    if(NOT "${name}" STREQUAL "numerics_tests")
      taskff_reuse_pch(numerics_tests ${name})
    endif()
    if(TASKFF_UNITY)
      set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${TASKFF_UNITY_BATCH})
    endif()
    target_compile_definitions(${name} PRIVATE
      TASKFF_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      TASKFF_TOOL="$<TARGET_FILE:taskff>")
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endmacro()
  macro(taskff_test_files var)
    set(${var})
    foreach(t ${ARGN})
      list(APPEND ${var} tests/${t}_test.cc)
    endforeach()
  endmacro()

  taskff_test_files(files output_folder text bootstrap bspline task_box random rbf rls change_detector
                    levenberg_marquardt)  # (the io layer's tests too)
  taskff_add_tests(numerics_tests unit taskff_numerics ${files})
  if(TASKFF_PCH)  # the tests' headers, GoogleTest with them, parsed once for every test
    target_precompile_headers(numerics_tests PRIVATE ${TASKFF_PCH_HEADERS} <gtest/gtest.h>)
  endif()
  if(TASKFF_ALL_TESTS)  # (the sanitizer build runs the learners through the layers above)
    taskff_test_files(files certainty_equivalent analytic_plant arm_plant arm_parameters arm_family task_plan identification)  # (the affine test plant is a plant)
    taskff_add_tests(plants_tests unit taskff_plants ${files})
    taskff_test_files(files learner zero fixed_interpolation single_task sensitivity adaptive_affine
                      adaptive_affine_illustrative best_fit
                      ceiling probed_gauss_newton identified_model model_plans)
    taskff_add_tests(learners_tests unit taskff_learners ${files})
  endif()
  taskff_test_files(files tasks scene experiment report runs_plot)
  taskff_add_tests(experiments_tests unit taskff_experiments ${files})
  # The registry test registers a toy plant and a toy learner, and the plant-runs test toy
  # learners that probe: a program of their own, so that no other test sees them among the
  # names.
  taskff_add_tests(registry_tests unit taskff_experiments tests/registry_test.cc
                   tests/plant_runs_test.cc)
  # The README's C++ learner as written (its ```cpp block and its registry line), compiled
  # and run by tests/recipe_test.cc; copied only when the README's text of them changes.
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/README.md taskff_readme)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS README.md)
  string(REGEX MATCH "```cpp\n// learners/my_learner.h\n([^`]*)```" taskff_recipe "${taskff_readme}")
  if(NOT taskff_recipe)
    message(FATAL_ERROR "README.md: the C++ learner's block (```cpp, // learners/my_learner.h) is not there")
  endif()
  file(WRITE ${CMAKE_BINARY_DIR}/recipe/my_learner.h.new "${CMAKE_MATCH_1}")
  string(REGEX MATCH "`(Entry<MyLearner>[^`]*\\)),`" taskff_recipe_line "${taskff_readme}")
  if(NOT taskff_recipe_line)
    message(FATAL_ERROR "README.md: the registry line `Entry<MyLearner>(…),` is not there")
  endif()
  file(WRITE ${CMAKE_BINARY_DIR}/recipe/registry_line.inc.new "${CMAKE_MATCH_1}\n")
  configure_file(${CMAKE_BINARY_DIR}/recipe/my_learner.h.new
                 ${CMAKE_BINARY_DIR}/recipe/learners/my_learner.h COPYONLY)
  configure_file(${CMAKE_BINARY_DIR}/recipe/registry_line.inc.new
                 ${CMAKE_BINARY_DIR}/recipe/registry_line.inc COPYONLY)
  # tools/new_learner.py as a user runs it, on a scratch copy of the two files it edits
  # (CMakeLists.txt, learners/registry.cc): the learner's pair and test it writes are
  # compiled into recipe_tests, and registered there by the line it added to the registry.
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(taskff_nl ${CMAKE_BINARY_DIR}/recipe/new_learner)
  file(REMOVE_RECURSE ${taskff_nl})
  file(COPY ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt DESTINATION ${taskff_nl})
  file(COPY ${CMAKE_CURRENT_SOURCE_DIR}/learners/registry.cc DESTINATION ${taskff_nl}/learners)
  file(MAKE_DIRECTORY ${taskff_nl}/tests)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS tools/new_learner.py
                                                                  learners/registry.cc)
  execute_process(COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/new_learner.py
                          template_learner --root ${taskff_nl}
                  RESULT_VARIABLE taskff_nl_rc OUTPUT_QUIET ERROR_VARIABLE taskff_nl_err)
  if(NOT taskff_nl_rc EQUAL 0)
    message(FATAL_ERROR "tools/new_learner.py failed on a copy of the tree: ${taskff_nl_err}")
  endif()
  file(READ ${taskff_nl}/learners/registry.cc taskff_nl_registry)
  string(REGEX MATCH "(Entry<TemplateLearner>[^\n]*\\)),\n" taskff_nl_line "${taskff_nl_registry}")
  if(NOT taskff_nl_line)
    message(FATAL_ERROR "tools/new_learner.py: no Entry<TemplateLearner>(…) line in the registry it wrote")
  endif()
  file(WRITE ${taskff_nl}/template_line.inc "${CMAKE_MATCH_1}\n")
  foreach(f learners/template_learner.h learners/template_learner.cc tests/template_learner_test.cc
            template_line.inc)
    configure_file(${taskff_nl}/${f} ${CMAKE_BINARY_DIR}/recipe/${f} COPYONLY)
  endforeach()
  taskff_add_tests(recipe_tests unit taskff_experiments tests/recipe_test.cc
                   ${CMAKE_BINARY_DIR}/recipe/learners/template_learner.cc
                   ${CMAKE_BINARY_DIR}/recipe/tests/template_learner_test.cc)
  target_include_directories(recipe_tests PRIVATE ${CMAKE_BINARY_DIR}/recipe)

  # The program's own tests run taskff itself.
  taskff_test_files(files taskff_cli refusal hostile_input folder_lock hostile_folders bench)
  taskff_add_tests(program_tests unit taskff_experiments ${files})
  add_dependencies(program_tests taskff)
  # End to end: real runs and sweeps killed, stopped and resumed, many processes each.
  if(TASKFF_ALL_TESTS)
    taskff_add_tests(e2e_tests e2e taskff_experiments tests/reliability_test.cc tests/sweep_test.cc)
    add_dependencies(e2e_tests taskff)
  endif()
  # The README and docs/ name only paths, targets and flags that exist (needs an interpreter).
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    add_test(NAME docs_names_exist COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/docs_test.py
                                           --tool $<TARGET_FILE:taskff> --root ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(docs_names_exist PROPERTIES LABELS unit)
    set(soak_python ${Python3_EXECUTABLE})  # the module's interpreter when there is one
    if(DEFINED Python_EXECUTABLE)
      set(soak_python ${Python_EXECUTABLE})
    endif()
    # Every sh and python block of the README and docs/ runs (quick: 20 tasks, 5 held-out)
    # or says why not; needs the Python module for its python blocks.
    if(TARGET taskff_python)
      add_test(NAME docs_examples_run
               COMMAND ${soak_python} ${CMAKE_CURRENT_SOURCE_DIR}/tests/examples_test.py
                       --tool $<TARGET_FILE:taskff> --python ${CMAKE_BINARY_DIR}/python
                       --root ${CMAKE_CURRENT_SOURCE_DIR})
      set_tests_properties(docs_examples_run PROPERTIES LABELS unit TIMEOUT 120)
    endif()
    # The soak test: runs, a sweep and a Python run at once, stopped at seeded moments and
    # resumed, for SOAK_SECONDS; then repeated in-process runs whose memory must stay flat.
    set(TASKFF_SOAK_SECONDS 25 CACHE STRING "How long the soak test runs (ctest -L soak)")
    add_test(NAME soak COMMAND ${soak_python} ${CMAKE_CURRENT_SOURCE_DIR}/tests/soak_test.py
                               --tool $<TARGET_FILE:taskff> --source ${CMAKE_CURRENT_SOURCE_DIR}
                               --python ${CMAKE_BINARY_DIR}/python --seconds ${TASKFF_SOAK_SECONDS})
    set_tests_properties(soak PROPERTIES LABELS soak TIMEOUT 300)
  endif()
  # A one-node Slurm runs a sweep's job array (root, slurm-wlm, munge); 77: skipped, with why.
  add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm_test.sh $<TARGET_FILE:taskff>
                                    ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(slurm_sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77)
  if(TASKFF_BUILD_RENDER)
    taskff_add_tests(render_tests render taskff_render tests/renderer_test.cc tests/video_test.cc)
    string(TOLOWER "${TASKFF_GL_BACKEND}" backend)  # the tests check they ran on it
    target_compile_definitions(render_tests PRIVATE TASKFF_GL_BACKEND_NAME="${backend}")
    add_dependencies(render_tests taskff)
  endif()
endif()
