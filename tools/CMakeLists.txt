# Command-line tools and benchmarks.
find_package(orocos_kdl REQUIRED)

# Workloads: random and valid configurations, nearby guesses, smooth paths,
# target sets. Used by the tests, the benchmarks, the experiment and the
# tools; hrik_core only.
add_library(hrik_workloads STATIC workloads/src/configurations.cpp workloads/src/targets.cpp workloads/src/paths.cpp)
target_include_directories(hrik_workloads PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/workloads/include)
target_link_libraries(hrik_workloads PUBLIC hrik_core)

# Builds Orocos KDL chains and trees from our Model: the independent
# implementation that tests and benchmarks compare against.
add_library(hrik_kdl_bridge kdl_bridge/kdl_from_model.cpp)
target_include_directories(hrik_kdl_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/kdl_bridge ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(hrik_kdl_bridge PUBLIC hrik_core ${orocos_kdl_LIBRARIES})

add_executable(hrik_selfmotion selfmotion/selfmotion_main.cpp)
target_link_libraries(hrik_selfmotion PRIVATE hrik_loader)

# Solves a file of targets with the configured solver; also writes reachable targets.
add_executable(hrik_batch batch/batch_main.cpp batch/target_line.cpp)
target_link_libraries(hrik_batch PRIVATE hrik_loader hrik_workloads)

if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_bench_kinematics bench/bench_kinematics.cpp)
  target_link_libraries(hrik_bench_kinematics PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads)
  target_compile_definitions(hrik_bench_kinematics PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
endif()

if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_bench_arm_ik bench/bench_arm_ik.cpp)
  target_link_libraries(hrik_bench_arm_ik PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads)
  target_compile_definitions(hrik_bench_arm_ik PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
endif()

if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_bench_whole_body bench/bench_whole_body.cpp)
  target_link_libraries(hrik_bench_whole_body PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads hrik_rt)
  target_compile_definitions(hrik_bench_whole_body PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
endif()

# Sends TCP targets to the daemon over LCM (tray demo, random, replay).
add_executable(hrik_target_sender sender/target_sender_main.cpp)
target_link_libraries(hrik_target_sender PRIVATE hrik_rt hrik_loader hrik_workloads)
target_compile_definitions(hrik_target_sender PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")

# The reachability experiment (docs/experiments.md): error rate and solve time of
# every variant and KDL against the deviation of the initial guess.
if(HRIK_BUILD_BENCHMARKS)
  add_executable(hrik_experiment experiments/experiment_main.cpp experiments/experiment_options.cpp
                 experiments/experiment_workload.cpp experiments/experiment_cases.cpp
                 experiments/experiment_report.cpp experiments/progress.cpp
                 experiments/parametrisation_search.cpp)
  target_link_libraries(hrik_experiment PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads)
  target_compile_definitions(hrik_experiment PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}"
                             HRIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
