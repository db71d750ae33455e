cmake_minimum_required(VERSION 3.22)
project(legotracker LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(LEGO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra)
if(LEGO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# ThreadSanitizer (the `tsan` preset). Debian's TBB is not instrumented, so
# TSan cannot see its fork and join edges: this build's ParallelRunner
# (tracker/core/parallel.h) runs on std::thread instead, whose edges TSan sees.
# tests/tsan.supp (passed by the preset through TSAN_OPTIONS) holds the few
# suppressions for uninstrumented libraries' internals, none for project code.
option(LEGO_TSAN "Build with ThreadSanitizer" OFF)
if(LEGO_TSAN)
  if(LEGO_SANITIZE)
    message(FATAL_ERROR "LEGO_TSAN and LEGO_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_compile_definitions(LEGO_PARALLEL_STD_THREADS)
  add_link_options(-fsanitize=thread)
endif()

# The fuzz build (tests/fuzz/, CMakePresets.json "fuzz"): clang's libFuzzer
# targets for every file reader, and only the sources the readers need.
option(LEGO_FUZZ "Build only the libFuzzer targets of the file readers (clang)" OFF)
if(LEGO_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio imgcodecs)
# OpenImageIO's CMake package in Debian references its command-line tools and
# the Python Imath bindings; pkg-config needs neither.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# The video writer drives FFmpeg's libraries itself (OpenCV's writer cannot
# pass x264 options such as the CRF or the thread count).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(spdlog REQUIRED)
find_package(pugixml REQUIRED)
find_package(NLopt REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)

include(CTest)
include(GoogleTest)

# One library per pipeline stage (docs/architecture.md). A library's
# sources are every .cpp of its folders except the *_test.cpp unit tests,
# which are collected in <name>_TESTS for the stage's test binary. Each
# library links only what it uses, so a test binary pulls in no more than its
# stage: only sim/render (lego_render) links Embree and FFmpeg.
function(lego_library name)
  set(srcs "")
  set(tests "")
  foreach(dir IN LISTS ARGN)
    file(GLOB dir_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
    file(GLOB dir_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*_test.cpp)
    file(GLOB dir_benchmarks CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*_benchmark.cpp)
    list(APPEND srcs ${dir_srcs})
    list(APPEND tests ${dir_tests})
    if(dir_tests OR dir_benchmarks)
      list(REMOVE_ITEM srcs ${dir_tests} ${dir_benchmarks})
    endif()
  endforeach()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR} ${PCG_INCLUDE_DIR})
  set(${name}_TESTS ${tests} PARENT_SCOPE)
endfunction()

# tracker/core: cameras, transforms, file formats (the contract between the
# simulator and the tracker), and the shared utilities.
lego_library(lego_core tracker/core)
target_link_libraries(lego_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      fmt::fmt spdlog::spdlog ${OpenCV_LIBS} PkgConfig::OIIO TBB::tbb)
target_include_directories(lego_core PUBLIC ${OpenCV_INCLUDE_DIRS})

# The tracker, stage by stage; lego_tracker is the whole pipeline.
lego_library(lego_ball tracker/ball)
target_link_libraries(lego_ball PUBLIC lego_core)
lego_library(lego_players tracker/players)
target_link_libraries(lego_players PUBLIC lego_ball)
lego_library(lego_events tracker/events)
target_link_libraries(lego_events PUBLIC lego_players)
lego_library(lego_fit3d tracker/fit3d)
target_link_libraries(lego_fit3d PUBLIC lego_ball Ceres::ceres)
lego_library(lego_tracker tracker/pipeline)
target_link_libraries(lego_tracker PUBLIC lego_events lego_fit3d)
# The tracker profiles (scenes/profiles/*.json) are compiled in, so
# --tracker-profile works without the sources.
foreach(profile default paper)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${CMAKE_SOURCE_DIR}/scenes/profiles/${profile}.json)
  string(TOUPPER ${profile} upper)
  file(READ ${CMAKE_SOURCE_DIR}/scenes/profiles/${profile}.json LEGO_${upper}_PROFILE_TEXT)
endforeach()
configure_file(cmake/embedded_tracker_profiles.h.in
               ${CMAKE_BINARY_DIR}/generated/tracker/embedded_tracker_profiles.h @ONLY)
target_include_directories(lego_tracker PRIVATE ${CMAKE_BINARY_DIR}/generated)
set(lego_tracker_all_TESTS ${lego_ball_TESTS} ${lego_players_TESTS} ${lego_events_TESTS}
    ${lego_fit3d_TESTS} ${lego_tracker_TESTS})

# The simulator without rendering: physics, people, the scene and the play,
# the simulated sensors (pose and object detector models), the truth.
lego_library(lego_sim sim/physics sim/people sim/scene sim/sensors sim/truth)
target_link_libraries(lego_sim PUBLIC lego_core)
# scenes/default.json is compiled in, so `legotracker run` works without files.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenes/default.json)
file(READ ${CMAKE_SOURCE_DIR}/scenes/default.json LEGO_DEFAULT_SCENE_TEXT)
configure_file(cmake/embedded_default_scene.h.in
               ${CMAKE_BINARY_DIR}/generated/sim/embedded_default_scene.h @ONLY)
target_include_directories(lego_sim PUBLIC ${CMAKE_BINARY_DIR}/generated)

# Rendering and encoding: the only library that links Embree and FFmpeg.
lego_library(lego_render sim/render)
target_link_libraries(lego_render PUBLIC lego_sim embree PRIVATE PkgConfig::FFMPEG)

# Evaluation: scoring needs no renderer; overlays and the render benchmark do.
lego_library(lego_scoring eval/scoring)
target_link_libraries(lego_scoring PUBLIC lego_sim lego_tracker)
lego_library(lego_viz eval/viz)
target_link_libraries(lego_viz PUBLIC lego_scoring lego_render)
lego_library(lego_bench_lib eval/bench)
target_link_libraries(lego_bench_lib PUBLIC lego_render lego_tracker)
# Scene sets, the render cache and scoring a whole set (renders: Embree).
lego_library(lego_sets eval/sets)
target_link_libraries(lego_sets PUBLIC lego_scoring lego_render)
# The regression gate: metrics against a baseline, JUnit XML (no renderer).
lego_library(lego_regress eval/regress)
target_link_libraries(lego_regress PUBLIC lego_scoring pugixml::pugixml)
# Threshold tuning: the search space and strategies (NLopt); no renderer.
lego_library(lego_tune eval/tune)
target_link_libraries(lego_tune PUBLIC lego_tracker NLopt::nlopt)
# The Pareto plot script is compiled in, so `tune` can draw without the sources.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scripts/plot_tune.py)
file(READ ${CMAKE_SOURCE_DIR}/scripts/plot_tune.py LEGO_PLOT_TUNE_TEXT)
configure_file(cmake/embedded_plot_tune.h.in
               ${CMAKE_BINARY_DIR}/generated/eval/embedded_plot_tune.h @ONLY)

# Ablations: the variants and their table (no renderer); the plan is compiled in.
lego_library(lego_ablate eval/ablate)
target_link_libraries(lego_ablate PUBLIC lego_regress lego_tracker)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_SOURCE_DIR}/scenes/profiles/ablation.json)
file(READ ${CMAKE_SOURCE_DIR}/scenes/profiles/ablation.json LEGO_ABLATION_PLAN_TEXT)
configure_file(cmake/embedded_ablation.h.in
               ${CMAKE_BINARY_DIR}/generated/eval/embedded_ablation.h @ONLY)
target_include_directories(lego_ablate PRIVATE ${CMAKE_BINARY_DIR}/generated)

# The plane-vs-3D speed study (no renderer); its plot script is compiled in.
lego_library(lego_study eval/study)
target_link_libraries(lego_study PUBLIC lego_sim lego_tracker)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scripts/plot_plane_study.py)
file(READ ${CMAKE_SOURCE_DIR}/scripts/plot_plane_study.py LEGO_PLOT_PLANE_STUDY_TEXT)
configure_file(cmake/embedded_plot_plane_study.h.in
               ${CMAKE_BINARY_DIR}/generated/eval/embedded_plot_plane_study.h @ONLY)

# Camera placement: candidates, Embree visibility, predicted errors, the
# search, maps and verification renders (links the renderer through lego_sets).
# The measured 2D detection error model is compiled in.
lego_library(lego_place eval/place)
target_link_libraries(lego_place PUBLIC lego_sets)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_SOURCE_DIR}/scenes/place/detection_error_model.json)
file(READ ${CMAKE_SOURCE_DIR}/scenes/place/detection_error_model.json
     LEGO_DETECTION_ERROR_MODEL_TEXT)
configure_file(cmake/embedded_detection_error_model.h.in
               ${CMAKE_BINARY_DIR}/generated/eval/embedded_detection_error_model.h @ONLY)
target_include_directories(lego_place PRIVATE ${CMAKE_BINARY_DIR}/generated)

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/eval/cli/*.cpp)
add_executable(legotracker ${cli_srcs})
target_link_libraries(legotracker PRIVATE lego_viz lego_bench_lib lego_sets lego_regress lego_tune lego_ablate lego_place lego_study CLI11::CLI11)
target_include_directories(legotracker PRIVATE ${CMAKE_BINARY_DIR}/generated)

# Registers the test cases of `target` with ctest, each as its own test,
# except the suites named after SHARED_SUITES: their cases share one
# expensive fixture (a render, a sampled population of plays) built once per
# process, so each such suite is one ctest test (named Suite.*) running all
# its cases in one process. Any failing case fails it, and its output names
# the case.
function(lego_register_tests target)
  cmake_parse_arguments(ARG "" "" "SHARED_SUITES;ENVIRONMENT" ${ARGN})
  set(exclude "")
  foreach(suite IN LISTS ARG_SHARED_SUITES)
    list(APPEND exclude "${suite}.*")
    add_test(NAME "${suite}.*" COMMAND ${target} "--gtest_filter=${suite}.*")
    if(ARG_ENVIRONMENT)
      set_tests_properties("${suite}.*" PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
    endif()
  endforeach()
  set(filter "*")
  if(exclude)
    list(JOIN exclude ":" joined)
    set(filter "-${joined}")
  endif()
  if(ARG_ENVIRONMENT)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "${filter}"
                         PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "${filter}")
  endif()
endfunction()

# Unit tests: one binary per stage, linking only that stage's library.
# Tests that render (sim/render, eval/viz, eval/bench) are in lego_e2e_test,
# the one binary that links Embree.
function(lego_test_binary name lib tests)
  if(tests)
    add_executable(${name} ${tests})
    target_link_libraries(${name} PRIVATE ${lib} GTest::gtest GTest::gtest_main GTest::gmock)
    lego_register_tests(${name} ${ARGN} ENVIRONMENT "LEGO_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endif()
endfunction()
lego_test_binary(lego_core_test lego_core "${lego_core_TESTS}")
lego_test_binary(lego_sim_test lego_sim "${lego_sim_TESTS}" SHARED_SUITES PlayPopulation BatterMotion Truth)
lego_test_binary(lego_tracker_test lego_tracker "${lego_tracker_all_TESTS}")
lego_test_binary(lego_eval_test "lego_regress;lego_tune;lego_ablate;lego_study" "${lego_scoring_TESTS};${lego_regress_TESTS};${lego_tune_TESTS};${lego_ablate_TESTS};${lego_study_TESTS}")

# Cross-module and end-to-end tests in tests/, and the tests that render.
file(GLOB e2e_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
list(APPEND e2e_tests ${lego_render_TESTS} ${lego_viz_TESTS} ${lego_bench_lib_TESTS} ${lego_sets_TESTS}
     ${lego_place_TESTS})
add_executable(lego_e2e_test ${e2e_tests})
target_link_libraries(lego_e2e_test PRIVATE lego_viz lego_bench_lib lego_sets lego_regress lego_place GTest::gtest GTest::gtest_main GTest::gmock)
target_compile_definitions(lego_e2e_test PRIVATE
    LEGO_CLI_PATH="$<TARGET_FILE:legotracker>" LEGO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(lego_e2e_test legotracker)
lego_register_tests(lego_e2e_test SHARED_SUITES TinySceneRun TinyPlayRender RenderedPlay RegressCli
                    ENVIRONMENT "LEGO_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

if(benchmark_FOUND)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/eval/bench/*_benchmark.cpp)
  if(bench_srcs)
    add_executable(lego_bench ${bench_srcs})
    target_link_libraries(lego_bench PRIVATE lego_bench_lib benchmark::benchmark)
  endif()
endif()
