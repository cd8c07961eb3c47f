# Command-line tools and benchmarks.
find_package(orocos_kdl REQUIRED)

add_subdirectory(common)

# Workloads: random and valid configurations, nearby guesses, smooth paths,
# tracking paths, target sets. Used by the tests, the benchmarks, the
# experiment and the tools; hrik_core, and the tools' one list syntax.
add_library(hrik_workloads STATIC workloads/src/configurations.cpp workloads/src/targets.cpp workloads/src/paths.cpp
            workloads/src/tracking_paths.cpp workloads/src/hard_targets.cpp)
target_include_directories(hrik_workloads PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/workloads/include)
target_link_libraries(hrik_workloads PUBLIC hrik_core PRIVATE hrik_tools_common)  # its list syntax

# Builds Orocos KDL chains and trees from our Model: the independent
# implementation that tests and benchmarks compare against.
add_library(hrik_kdl_bridge kdl_bridge/kdl_from_model.cpp)
target_include_directories(hrik_kdl_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kdl_bridge ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(hrik_kdl_bridge PUBLIC hrik_core ${orocos_kdl_LIBRARIES})

add_executable(hrik_selfmotion selfmotion/selfmotion_main.cpp)
target_link_libraries(hrik_selfmotion PRIVATE hrik_loader hrik_tools_common)

# Solves a file of targets with the configured solver; also writes reachable targets.
# The target-line parser is its own library: the fuzzer links it too.
add_library(hrik_batch_lines batch/target_line.cpp)
target_include_directories(hrik_batch_lines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/batch)
target_link_libraries(hrik_batch_lines PUBLIC hrik_tools_common)
add_executable(hrik_batch batch/batch_main.cpp batch/batch_plan.cpp)
target_link_libraries(hrik_batch PRIVATE hrik_batch_lines hrik_loader hrik_workloads)

if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_bench_kinematics bench/bench_kinematics.cpp)
  target_link_libraries(hrik_bench_kinematics PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads hrik_tools_common)
  target_compile_definitions(hrik_bench_kinematics PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
endif()

if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_bench_arm_ik bench/bench_arm_ik.cpp)
  target_link_libraries(hrik_bench_arm_ik PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads hrik_tools_common)
  target_compile_definitions(hrik_bench_arm_ik PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
endif()

if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_bench_whole_body bench/bench_whole_body.cpp)
  target_link_libraries(hrik_bench_whole_body PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads hrik_rt hrik_tools_common)
  target_compile_definitions(hrik_bench_whole_body PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
  # The tray stream solved as hrikd does, alone in its process: for counting a solve's work.
  add_executable(hrik_tray_solves bench/tray_solves.cpp)
  target_link_libraries(hrik_tray_solves PRIVATE hrik_loader hrik_workloads hrik_rt hrik_tools_common)
  target_compile_definitions(hrik_tray_solves PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
  add_executable(hrik_bench_hard_targets bench/bench_hard_targets.cpp)
  target_link_libraries(hrik_bench_hard_targets PRIVATE hrik_loader hrik_workloads hrik_tools_common)
  target_compile_definitions(hrik_bench_hard_targets PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
endif()

# Sends TCP targets to the daemon over LCM (tray demo, random, replay).
add_executable(hrik_target_sender sender/target_sender_main.cpp)
target_link_libraries(hrik_target_sender PRIVATE hrik_rt hrik_loader hrik_workloads hrik_tools_common)

# The reachability experiment (docs/experiments.md): error rate and solve time of
# every variant and KDL against the deviation of the initial guess.
if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_experiment experiments/experiment_main.cpp experiments/experiment_options.cpp
                 experiments/experiment_workload.cpp experiments/experiment_cases.cpp
                 experiments/experiment_report.cpp experiments/progress.cpp
                 experiments/parametrisation_search.cpp)
  target_link_libraries(hrik_experiment PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads hrik_tools_common)
  target_compile_definitions(hrik_experiment PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}"
                             HRIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# Tracking: the sequence measures a robot sees (largest step, jumps,
# reacquisition) over the tracking paths of hrik_workloads.
if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_bench_tracking tracking/bench_tracking.cpp)
  target_include_directories(hrik_bench_tracking PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench ${CMAKE_CURRENT_SOURCE_DIR}/tracking)
  target_link_libraries(hrik_bench_tracking PRIVATE hrik_workloads hrik_loader hrik_rt hrik_kdl_bridge hrik_tools_common)
  target_compile_definitions(hrik_bench_tracking PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
  # The daemon's IK task along the same paths, offline: what each policy hands the interpolator.
  add_executable(hrik_bench_reconfiguration_policy tracking/bench_reconfiguration_policy.cpp)
  target_include_directories(hrik_bench_reconfiguration_policy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  target_link_libraries(hrik_bench_reconfiguration_policy PRIVATE hrik_workloads hrik_loader hrik_rt hrik_tools_common)
  target_compile_definitions(hrik_bench_reconfiguration_policy PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
  # Whether a look-ahead could avoid one arm's flagged reconfigurations
  # (docs/tracking.md, "Looking ahead").
  add_executable(hrik_dead_end_viability tracking/dead_end_viability.cpp)
  target_link_libraries(hrik_dead_end_viability PRIVATE hrik_workloads hrik_loader hrik_tools_common)
  # One arm planned along a whole path known ahead, against the stream
  # (docs/tracking.md, "Planning a path known ahead").
  add_executable(hrik_bench_arm_path_planner tracking/bench_arm_path_planner.cpp)
  target_include_directories(hrik_bench_arm_path_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench ${CMAKE_CURRENT_SOURCE_DIR}/tracking)
  target_link_libraries(hrik_bench_arm_path_planner PRIVATE hrik_workloads hrik_loader hrik_rt hrik_tools_common)
  target_compile_definitions(hrik_bench_arm_path_planner PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
endif()

# A user's program tracking a path through hrikd over LCM: streams targets,
# checks every command (tools/tracking/run_tracking_over_lcm.sh runs it).
add_executable(hrik_tracking_client tracking/tracking_client_main.cpp)
target_include_directories(hrik_tracking_client PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench ${CMAKE_CURRENT_SOURCE_DIR}/tracking)
target_link_libraries(hrik_tracking_client PRIVATE hrik_workloads hrik_rt hrik_loader hrik_tools_common)
