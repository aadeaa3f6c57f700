cmake_minimum_required(VERSION 3.18)
project(imaginav CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(IMAGINAV_WERROR "Treat warnings as errors" OFF)
add_compile_options(-Wall -Wextra)
if(IMAGINAV_WERROR)
  add_compile_options(-Werror)
endif()

# libFuzzer instrumentation for every target (`make fuzz`, build-fuzz/, clang only).
option(IMAGINAV_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(IMAGINAV_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer for every target (`make test-asan`, build-asan/).
option(IMAGINAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(IMAGINAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Torch REQUIRED)
find_package(octomap REQUIRED)
find_package(Ceres REQUIRED)
# Torch resolves sgemm_ (its transposed convolutions) from the first BLAS in load order. Ceres
# brings in ATLAS' libf77blas; linking the system libblas.so.3 first (OpenBLAS, which
# `make deps` installs, through Debian's alternatives) makes inference about 1.5x faster. Its
# threaded build is the safe one when several threads infer at once (see network.cpp).
find_library(IMAGINAV_BLAS NAMES blas REQUIRED)
set(IMAGINAV_BLAS_FIRST -Wl,--push-state,--no-as-needed ${IMAGINAV_BLAS} -Wl,--pop-state)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Git revision, refreshed on every build, rewritten only when it changes.
set(VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(imaginav_version_file
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${VERSION_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${VERSION_CPP})

# One target per lib/ module; dependencies follow DESIGN.md (no cycles).
add_library(imaginav_core
  lib/core/error.cpp lib/core/io.cpp lib/core/writer.cpp lib/core/image_io.cpp
  lib/core/map_server_io.cpp lib/core/csv.cpp lib/core/options.cpp lib/core/yaml_reader.cpp
  lib/core/progress.cpp lib/core/paper.cpp lib/core/distance.cpp lib/core/gnuplot.cpp
  lib/core/npz.cpp lib/core/apng.cpp
  ${VERSION_CPP})
add_dependencies(imaginav_core imaginav_version_file)
target_include_directories(imaginav_core PUBLIC ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(imaginav_core PUBLIC Eigen3::Eigen yaml-cpp opencv_core opencv_imgcodecs opencv_imgproc)

add_library(imaginav_world lib/world/shape.cpp lib/world/map.cpp lib/world/raster.cpp
                           lib/world/render.cpp lib/world/map_writer.cpp)
target_link_libraries(imaginav_world PUBLIC imaginav_core opencv_imgproc PRIVATE CGAL::CGAL)

add_library(imaginav_sensing lib/sensing/semantic_laser.cpp lib/sensing/egocentric.cpp lib/sensing/memory.cpp
                             lib/sensing/scene.cpp)
target_link_libraries(imaginav_sensing PUBLIC imaginav_world opencv_imgproc)

# libtorch is private to this module (network.cpp and train.cpp, through network_torch.h).
add_library(imaginav_imagination lib/imagination/dataset_format.cpp lib/imagination/evaluation.cpp lib/imagination/dataset.cpp
                                 lib/imagination/model_info.cpp lib/imagination/imaginer.cpp
                                 lib/imagination/metrics.cpp lib/imagination/figure.cpp
                                 lib/imagination/network.cpp lib/imagination/train.cpp
                                 lib/imagination/calibration.cpp lib/imagination/agent.cpp)
target_link_libraries(imaginav_imagination PUBLIC imaginav_sensing PRIVATE ${TORCH_LIBRARIES})

add_library(imaginav_mapping lib/mapping/fused_map.cpp lib/mapping/costmap.cpp
                             lib/mapping/layered_costmap.cpp)
target_link_libraries(imaginav_mapping PUBLIC imaginav_core opencv_imgproc PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(imaginav_mapping PRIVATE ${OCTOMAP_INCLUDE_DIRS})

add_library(imaginav_planning lib/planning/astar.cpp lib/planning/dwa.cpp lib/planning/elastic_band.cpp
            lib/planning/planners.cpp)
target_link_libraries(imaginav_planning PUBLIC imaginav_mapping PRIVATE Ceres::ceres)

add_library(imaginav_scenario lib/scenario/generator.cpp lib/scenario/interchange.cpp)
target_link_libraries(imaginav_scenario PUBLIC imaginav_planning imaginav_world)

add_library(imaginav_sim lib/sim/robot.cpp lib/sim/supervisor.cpp lib/sim/metrics.cpp
            lib/sim/episode_options.cpp lib/sim/episode.cpp lib/sim/costmap_layers.cpp lib/sim/episode_config.cpp
            lib/sim/figure.cpp lib/sim/bag_recorder.cpp lib/sim/record.cpp lib/sim/replay.cpp)
target_link_libraries(imaginav_sim PUBLIC imaginav_imagination imaginav_planning)
# Where the bag recorder finds its writer (python/imaginav/rosbag_writer.py).
target_compile_definitions(imaginav_sim PRIVATE IMAGINAV_PYTHON_DIR="${CMAKE_SOURCE_DIR}/python")

add_library(imaginav_experiment lib/experiment/config.cpp lib/experiment/schedule.cpp
  lib/experiment/folder.cpp
            lib/experiment/report.cpp lib/experiment/runner.cpp
            lib/experiment/compare.cpp lib/experiment/stats.cpp lib/experiment/figures.cpp
            lib/experiment/html_report.cpp lib/experiment/compare_report.cpp)
target_link_libraries(imaginav_experiment PUBLIC imaginav_sim)

# Tools: build/bin/imaginav-<stage>. Only the tools' shared frame (bin/tool.cpp) sees CLI11.
add_library(imaginav_tool STATIC bin/tool.cpp)
target_link_libraries(imaginav_tool PUBLIC imaginav_core CLI11::CLI11)
target_include_directories(imaginav_tool PUBLIC ${CMAKE_SOURCE_DIR})
function(imaginav_tool stage)
  add_executable(imaginav-${stage} bin/${stage}.cpp)
  target_link_libraries(imaginav-${stage} PRIVATE ${IMAGINAV_BLAS_FIRST} ${ARGN} imaginav_tool)
  target_include_directories(imaginav-${stage} PRIVATE ${CMAKE_SOURCE_DIR})
  # The repository, where a tool run from elsewhere finds the shipped models.
  target_compile_definitions(imaginav-${stage} PRIVATE IMAGINAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()
imaginav_tool(scan imaginav_sensing)
imaginav_tool(render imaginav_world)
imaginav_tool(dataset imaginav_imagination)
imaginav_tool(train imaginav_imagination)
imaginav_tool(imagine imaginav_sim)
imaginav_tool(model imaginav_imagination)
imaginav_tool(eval imaginav_sim)
imaginav_tool(navigate imaginav_sim)
imaginav_tool(plan imaginav_sim)
imaginav_tool(replay imaginav_sim)
imaginav_tool(experiment imaginav_experiment)
imaginav_tool(compare imaginav_experiment)
imaginav_tool(generate imaginav_scenario imaginav_sim)
imaginav_tool(import imaginav_scenario)
imaginav_tool(export imaginav_scenario)

# ROS 1 (optional, `make ros`): the imagination node and the simulation bridge, built against
# Debian's roscpp and message packages. Nothing else depends on them.
option(IMAGINAV_ROS "build the ROS 1 programs (imaginav-ros-imagination, imaginav-ros-sim)" OFF)
if(IMAGINAV_ROS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ROS REQUIRED IMPORTED_TARGET roscpp tf2_ros sensor_msgs nav_msgs
                    geometry_msgs tf2_msgs rosgraph_msgs)
  foreach(program imagination sim)
    add_executable(imaginav-ros-${program} ros/${program}_node.cpp)
    target_link_libraries(imaginav-ros-${program} PRIVATE ${IMAGINAV_BLAS_FIRST} imaginav_sim
                          PkgConfig::ROS)
    target_include_directories(imaginav-ros-${program} PRIVATE ${CMAKE_SOURCE_DIR})
    target_compile_definitions(imaginav-ros-${program} PRIVATE
                               IMAGINAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
  # build/ros/imaginav: a ROS package (package.xml, the programs, the launch files), so that
  # `ROS_PACKAGE_PATH=build/ros roslaunch imaginav imagination.launch` finds them.
  set(ROS_PACKAGE_DIR ${CMAKE_BINARY_DIR}/ros/imaginav)
  file(MAKE_DIRECTORY ${ROS_PACKAGE_DIR})
  configure_file(ros/package.xml ${ROS_PACKAGE_DIR}/package.xml COPYONLY)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/ros/launch ${ROS_PACKAGE_DIR}/launch SYMBOLIC)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/ros/imaginav.rviz ${ROS_PACKAGE_DIR}/imaginav.rviz SYMBOLIC)
  foreach(program imagination sim)
    file(CREATE_LINK ${CMAKE_BINARY_DIR}/bin/imaginav-ros-${program}
         ${ROS_PACKAGE_DIR}/imaginav-ros-${program} SYMBOLIC)
  endforeach()
  # With a master of their own (tests/ros/ros_test.py); labelled `ros` (`make test-ros`).
  foreach(t bag sim bad_params replay latency preset)
    add_test(NAME ros_${t} COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/ros/ros_test.py
             ${CMAKE_BINARY_DIR}/bin ${t})
    set_tests_properties(ros_${t} PROPERTIES LABELS ros RUN_SERIAL TRUE)
  endforeach()
  add_test(NAME ros_docs COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs/ros_docs_test.sh
           ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(ros_docs PROPERTIES LABELS ros RUN_SERIAL TRUE)
endif()

# PyTorch interchange tests (optional, `make python`: Debian's python3-torch, numpy, opencv and
# yaml for /usr/bin/python3); labelled `python` (`make test-python`).
option(IMAGINAV_PYTHON "register the PyTorch interchange tests (tests/python)" OFF)
if(IMAGINAV_PYTHON)
  foreach(t export import tampered arguments train npz)
    add_test(NAME python_${t} COMMAND /usr/bin/python3
             ${CMAKE_SOURCE_DIR}/tests/python/pytorch_test.py ${CMAKE_BINARY_DIR}/bin ${t})
    set_tests_properties(python_${t} PROPERTIES LABELS python
                         ENVIRONMENT PYTHONPATH=${CMAKE_SOURCE_DIR}/python)
  endforeach()
  add_test(NAME python_docs COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs/pytorch_docs_test.sh
           ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(python_docs PROPERTIES LABELS python)
endif()

# Tests: one GoogleTest binary per module, discovered by ctest.
enable_testing()
include(GoogleTest)
function(imaginav_test module)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${module}/*.cpp)
  add_executable(test_${module} ${srcs})
  target_link_libraries(test_${module} PRIVATE ${IMAGINAV_BLAS_FIRST} ${ARGN} GTest::gtest_main)
  target_include_directories(test_${module} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(test_${module} PRIVATE
    IMAGINAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}" IMAGINAV_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(test_${module} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()
imaginav_test(core imaginav_core)
imaginav_test(world imaginav_world)
imaginav_test(sensing imaginav_sensing)
imaginav_test(imagination imaginav_imagination)
imaginav_test(mapping imaginav_mapping)
imaginav_test(planning imaginav_planning Ceres::ceres)
imaginav_test(sim imaginav_sim imaginav_scenario)
imaginav_test(experiment imaginav_experiment)
add_dependencies(test_experiment imaginav-experiment imaginav-compare)
imaginav_test(scenario imaginav_scenario)
# The map_server tracing's work guard: a grid of single occupied cells within a time limit.
add_test(NAME MapServer.TracingWorkGuard
         COMMAND test_scenario --gtest_also_run_disabled_tests
                 --gtest_filter=MapServer.DISABLED_TracingGrowsWithTheCellsNotCellsTimesBlobs
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(MapServer.TracingWorkGuard PROPERTIES
                     LABELS scenario TIMEOUT 60)
add_dependencies(test_scenario imaginav-import imaginav-export imaginav-generate imaginav-render
                 imaginav-plan)
imaginav_test(cli imaginav_core)
add_dependencies(test_cli imaginav-scan imaginav-render imaginav-dataset imaginav-train
                 imaginav-imagine imaginav-eval imaginav-navigate imaginav-plan
                 imaginav-experiment imaginav-compare imaginav-model)
imaginav_test(tools imaginav_core)
add_dependencies(test_tools imaginav-scan imaginav-render imaginav-dataset imaginav-train imaginav-model
                 imaginav-imagine imaginav-eval imaginav-navigate imaginav-plan
                 imaginav-experiment imaginav-compare imaginav-replay)

# Every declared option of imaginav-navigate at its limits, just outside them, NaN, +-inf and ''
# on a 3 s episode: exit 0 or 2, no signal, at most 2 GiB (tests/tools/option_sweep.py).
add_test(NAME Tools.EveryDeclaredOptionAtItsLimits
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/tools/option_sweep.py
                 ${CMAKE_BINARY_DIR}/bin --jobs 2)
set_tests_properties(Tools.EveryDeclaredOptionAtItsLimits PROPERTIES LABELS tools TIMEOUT 1800
                     PROCESSORS 2)

# The tutorial (docs/tutorial.md): every command in it, run as written.
add_test(NAME Tutorial.EveryCommandRuns
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs/tutorial_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(Tutorial.EveryCommandRuns PROPERTIES LABELS docs TIMEOUT 900)
# The result tables of README.md and docs/ are generated from results/reference (make docs).
add_test(NAME Docs.TablesAreWhatTheReferenceFilesGive
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/docs/docs_test.sh)
set_tests_properties(Docs.TablesAreWhatTheReferenceFilesGive PROPERTIES LABELS docs TIMEOUT 120)

# docs/architecture.md's module table and data-flow diagram against CMakeLists.txt, the includes
# and the headers.
add_test(NAME Docs.ArchitectureIsTheCode
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/docs/architecture_test.py
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(Docs.ArchitectureIsTheCode PROPERTIES LABELS docs TIMEOUT 60)

# Fuzz targets (tests/fuzz/): with IMAGINAV_FUZZ (clang) libFuzzer binaries for `make fuzz`;
# otherwise each harness is linked with a replay driver and ctest feeds it the regression inputs
# of past findings (tests/fuzz/regressions/<target>/).
foreach(target map experiment dataset model_info compare map_server flatland record)
  if(IMAGINAV_FUZZ)
    add_executable(fuzz_${target} tests/fuzz/${target}_fuzz.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} tests/fuzz/${target}_fuzz.cpp tests/fuzz/replay_main.cpp)
    add_test(NAME fuzz_replay_${target}
             COMMAND fuzz_${target} ${CMAKE_SOURCE_DIR}/tests/fuzz/regressions/${target})
    set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS fuzz)
  endif()
  target_link_libraries(fuzz_${target} PRIVATE ${IMAGINAV_BLAS_FIRST} imaginav_experiment
                        imaginav_scenario)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(fuzz_${target} PRIVATE IMAGINAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()

# Benchmarks: `make bench` runs every bench_<module> and writes results/bench/<module>.json.
option(IMAGINAV_BENCH "Build the Google Benchmark targets" ON)
function(imaginav_bench module)
  if(NOT IMAGINAV_BENCH)
    return()
  endif()
  add_executable(bench_${module} tests/bench/${module}.cpp)
  target_link_libraries(bench_${module} PRIVATE ${IMAGINAV_BLAS_FIRST} ${ARGN} benchmark::benchmark)
  target_compile_definitions(bench_${module} PRIVATE IMAGINAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()
imaginav_bench(sensing imaginav_sensing)
imaginav_bench(imagination imaginav_imagination)
imaginav_bench(navigation imaginav_sim)
