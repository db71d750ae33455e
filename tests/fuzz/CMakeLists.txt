# libFuzzer targets for the file readers (LEGO_FUZZ=ON, the "fuzz" preset).
# Only the sources the readers need are compiled, instrumented with
# -fsanitize=fuzzer-no-link,address,undefined; each <reader>_fuzz.cpp links
# them with -fsanitize=fuzzer into one target, and ctest runs every target on
# a fresh copy of its seed corpus (corpus/<reader>/) for LEGO_FUZZ_SECONDS.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LEGO_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ or use `cmake --preset fuzz`")
endif()

set(LEGO_FUZZ_SECONDS 20 CACHE STRING
    "Seconds each fuzz target runs under ctest (-max_total_time)")
set(LEGO_FUZZ_RSS_MB 2048 CACHE STRING "libFuzzer -rss_limit_mb per target")

set(LEGO_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(fmt 9 REQUIRED)
find_package(spdlog REQUIRED)
find_package(pugixml REQUIRED)
# For their headers: renderer.cpp, video_writer.cpp and pitchfx_fit.cpp are
# compiled for their options' Check(); --as-needed keeps the libraries out of
# the targets when nothing reachable calls them.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(Ceres REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_path(PCG_INCLUDE_DIR pcg_random.hpp REQUIRED)

# scene.cpp includes the embedded default scene.
file(READ ${CMAKE_SOURCE_DIR}/scenes/default.json LEGO_DEFAULT_SCENE_TEXT)
configure_file(${CMAKE_SOURCE_DIR}/cmake/embedded_default_scene.h.in
               ${CMAKE_BINARY_DIR}/generated/sim/embedded_default_scene.h @ONLY)

# tracker_options.cpp includes the compiled-in tracker profiles, and
# ablation_plan.cpp the ablation plan.
foreach(profile default paper)
  string(TOUPPER ${profile} upper)
  file(READ ${CMAKE_SOURCE_DIR}/scenes/profiles/${profile}.json LEGO_${upper}_PROFILE_TEXT)
endforeach()
configure_file(${CMAKE_SOURCE_DIR}/cmake/embedded_tracker_profiles.h.in
               ${CMAKE_BINARY_DIR}/generated/tracker/embedded_tracker_profiles.h @ONLY)
file(READ ${CMAKE_SOURCE_DIR}/scenes/profiles/ablation.json LEGO_ABLATION_PLAN_TEXT)
configure_file(${CMAKE_SOURCE_DIR}/cmake/embedded_ablation.h.in
               ${CMAKE_BINARY_DIR}/generated/eval/embedded_ablation.h @ONLY)

# detection_error_model.cpp includes the compiled-in detection error model.
file(READ ${CMAKE_SOURCE_DIR}/scenes/place/detection_error_model.json
     LEGO_DETECTION_ERROR_MODEL_TEXT)
configure_file(${CMAKE_SOURCE_DIR}/cmake/embedded_detection_error_model.h.in
               ${CMAKE_BINARY_DIR}/generated/eval/embedded_detection_error_model.h @ONLY)

# The readers and what they call while parsing, from lego_core, lego_sim,
# lego_tracker and lego_eval: the option structs' Check() functions live beside
# the code they configure. Everything else those files define (rendering,
# tracking, the truth computation) is dropped by --gc-sections, so the rest of
# the libraries is not built; a reader reaching a function outside this list
# fails the link.
set(LEGO_FUZZ_READER_SOURCES
    tracker/core/camera.cpp
    tracker/core/cameras_io.cpp
    tracker/core/detections_io.cpp
    tracker/core/json_reader.cpp
    tracker/core/openpose_io.cpp
    tracker/core/pitchfx_model.cpp
    tracker/core/pose_types.cpp
    tracker/core/parallel.cpp
    tracker/core/signal_cleanup.cpp
    sim/physics/air_density.cpp
    sim/physics/ball_flight.cpp
    sim/people/batter_motion.cpp
    sim/scene/camera_presets.cpp
    sim/truth/image_leg_peak.cpp
    sim/sensors/object_detector_model.cpp
    sim/physics/pitch_launch.cpp
    sim/physics/pitch_types.cpp
    sim/people/pitcher_delivery.cpp
    sim/scene/play.cpp
    sim/scene/play_spec.cpp
    sim/scene/render_options.cpp
    sim/sensors/object_detector_options.cpp
    sim/sensors/pose_detector_options.cpp
    sim/sensors/pose_detector_model.cpp
    sim/scene/scene.cpp
    sim/scene/scene_sampling.cpp
    sim/people/skeleton.cpp
    sim/scene/stadium_geometry.cpp
    sim/truth/truth.cpp
    tracker/players/bat_tracker.cpp
    tracker/events/batter_events.cpp
    tracker/players/batter_run_view.cpp
    tracker/events/first_movement.cpp
    tracker/ball/fmoc.cpp
    tracker/ball/gbcv.cpp
    tracker/players/joint_trajectory.cpp
    tracker/ball/pitch_track_selection.cpp
    tracker/ball/track_extension.cpp
    tracker/fit3d/pitchfx_fit.cpp
    tracker/fit3d/nathan_fit.cpp
    tracker/fit3d/fit_support.cpp
    tracker/fit3d/statcast_pitch.cpp
    tracker/ball/plane_speed.cpp
    tracker/pipeline/play_tracking.cpp
    tracker/players/player_localization.cpp
    tracker/events/release_from_arm.cpp
    tracker/pipeline/track_result.cpp
    tracker/pipeline/tracker_options.cpp
    tracker/pipeline/tracker_profiles.cpp
    tracker/pipeline/world_leg_height.cpp
    tracker/fit3d/triangulation.cpp
    tracker/ball/gbcv_online.cpp
    tracker/pipeline/view_defaults.cpp
    tracker/ball/ball_image_model.cpp
    eval/scoring/score_summary.cpp
    eval/regress/regression_gate.cpp
    eval/tune/tune_space.cpp
    eval/ablate/ablation_plan.cpp
    eval/scoring/ball_scoring.cpp
    eval/place/detection_error_model.cpp
    eval/place/placement_spec.cpp
)
list(TRANSFORM LEGO_FUZZ_READER_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/)
add_library(lego_fuzz_readers STATIC ${LEGO_FUZZ_READER_SOURCES})
target_include_directories(lego_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR} ${PCG_INCLUDE_DIR}
                           ${OpenCV_INCLUDE_DIRS} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(lego_fuzz_readers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      fmt::fmt spdlog::spdlog pugixml::pugixml ${OpenCV_LIBS} embree TBB::tbb Ceres::ceres
                      PkgConfig::FFMPEG)
target_compile_options(lego_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link
                       ${LEGO_FUZZ_SANITIZERS} -ffunction-sections -fdata-sections)
target_link_options(lego_fuzz_readers INTERFACE -Wl,--gc-sections -Wl,-z,start-stop-gc -Wl,--as-needed)

file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src IN LISTS fuzz_srcs)
  get_filename_component(target ${src} NAME_WE)  # <reader>_fuzz
  string(REGEX REPLACE "_fuzz$" "" reader ${target})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE lego_fuzz_readers)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${LEGO_FUZZ_SANITIZERS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${LEGO_FUZZ_SANITIZERS})
  add_test(NAME fuzz.${reader}
           COMMAND ${CMAKE_COMMAND}
                   -DFUZZER=$<TARGET_FILE:${target}>
                   -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${reader}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${reader}
                   -DSECONDS=${LEGO_FUZZ_SECONDS}
                   -DRSS_MB=${LEGO_FUZZ_RSS_MB}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
  # libFuzzer stops at -max_total_time; the margin covers loading the corpus.
  math(EXPR fuzz_timeout "${LEGO_FUZZ_SECONDS} * 2 + 120")
  set_tests_properties(fuzz.${reader} PROPERTIES TIMEOUT ${fuzz_timeout})
endforeach()
