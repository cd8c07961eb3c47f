find_package(GTest REQUIRED)
find_package(Ceres REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

add_executable(hrik_tests
  test_model_loading.cpp
  test_loader_errors.cpp
  test_loader_files.cpp
  test_forward_kinematics.cpp
  test_closed_form.cpp
  test_closed_form_edges.cpp
  test_closed_form_derivatives.cpp
  test_arm_rates.cpp
  test_whole_body_jacobian.cpp
  test_arm_choice.cpp
  test_fast_atan2.cpp
  test_fast_sincos.cpp
  test_arm_ik.cpp
  test_whole_body.cpp
  test_whole_body_skewed.cpp
  test_whole_body_limit_restoration.cpp
  test_hard_targets.cpp
  test_nonlinear.cpp
  test_validity.cpp
  test_solver_config.cpp
  test_solver.cpp
  test_tiny_solver_contract.cpp
  test_tracking.cpp
  test_arm_local_search.cpp
  test_acquisition.cpp
  test_criteria.cpp
  test_options_file.cpp
  test_arm_path_planner.cpp
  test_path_retiming.cpp
  test_placement_blend.cpp
  test_whole_body_path_planner.cpp
  test_pose_line.cpp
)
target_link_libraries(hrik_tests PRIVATE hrik_loader hrik_kdl_bridge hrik_workloads hrik_tools_common Ceres::ceres
                      GTest::gtest_main)
target_include_directories(hrik_tests PRIVATE ${CMAKE_SOURCE_DIR}/tools/tracking)  # tracking_metrics.h
target_compile_definitions(hrik_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
gtest_discover_tests(hrik_tests DISCOVERY_TIMEOUT 60)

# The command-line tools keep working: run them on the shipped models.
add_test(NAME selfmotion_tool_runs
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_selfmotion> -DMODEL_DIR=${HRIK_MODEL_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/selfmotion_out -P ${CMAKE_CURRENT_SOURCE_DIR}/run_selfmotion_tool.cmake)

# Allocation counting replaces the global operator new: its own executable.
add_executable(hrik_alloc_tests test_no_allocation.cpp)
target_link_libraries(hrik_alloc_tests PRIVATE hrik_loader hrik_workloads Ceres::ceres GTest::gtest_main)
target_compile_definitions(hrik_alloc_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
gtest_discover_tests(hrik_alloc_tests DISCOVERY_TIMEOUT 60)

# The benchmark tools keep working (figures are in docs/; nothing is timed here).
if(HRIK_BUILD_BENCHMARKS)
  add_test(NAME bench_kinematics_quick COMMAND hrik_bench_kinematics --quick)
  add_test(NAME bench_arm_ik_quick COMMAND hrik_bench_arm_ik --quick --model ${HRIK_MODEL_DIR}/iiwa14.yaml)
endif()
if(HRIK_BUILD_BENCHMARKS)
  add_test(NAME bench_whole_body_quick COMMAND hrik_bench_whole_body --targets 10)
  # Exits 1 unless every tray solve is solved within its step bound.
  add_test(NAME tray_solves_quick COMMAND hrik_tray_solves --quick)
  add_test(NAME bench_hard_targets_quick COMMAND hrik_bench_hard_targets --targets 10)
  add_test(NAME bench_reconfiguration_policy_quick
           COMMAND hrik_bench_reconfiguration_policy --model ${HRIK_MODEL_DIR}/lwr.yaml --paths 1 --duration 2)
  add_test(NAME dead_end_viability_quick
           COMMAND hrik_dead_end_viability --model ${HRIK_MODEL_DIR}/lwr.yaml --paths 1 --duration 3)
  add_test(NAME bench_arm_path_planner_quick
           COMMAND hrik_bench_arm_path_planner --model ${HRIK_MODEL_DIR}/lwr.yaml --kinds tame --paths 1 --duration 2)
  add_test(NAME dead_end_viability_plan_quick
           COMMAND hrik_dead_end_viability --model ${HRIK_MODEL_DIR}/lwr.yaml --paths 1 --duration 3 --plan)
endif()
# The reachability experiment, quick: the tree (KDL's tree solver) and one arm
# (KDL's LMA, the parametrisation searches).
if(HRIK_BUILD_BENCHMARKS)
  foreach(model justin lwr)
    add_test(NAME experiment_quick_${model}
             COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_experiment> -DMODEL=${model}
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/experiment_${model} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_experiment_tool.cmake)
  endforeach()
endif()

# The real-time runtime: buffers, histograms, input checks, interpolation,
# the runtime's threads (without LCM).
add_executable(hrik_rt_tests
  rt/test_lockfree_buffers.cpp
  rt/test_latency_histogram.cpp
  rt/test_joint_interpolator.cpp
  rt/test_wire_messages.cpp
  rt/test_message_checks.cpp
  rt/test_runtime.cpp
  rt/test_tracking_runtime.cpp
  rt/test_path_playing.cpp
  rt/test_forecast_deadline.cpp
)
target_link_libraries(hrik_rt_tests PRIVATE hrik_rt hrik_loader hrik_workloads GTest::gtest_main)
target_compile_definitions(hrik_rt_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
gtest_discover_tests(hrik_rt_tests DISCOVERY_TIMEOUT 60)

# The fuzz targets (tests/fuzz/) on their seed corpus and on every input that
# once broke one: the regressions of the fuzzing, without libFuzzer.
add_executable(hrik_fuzz_replay_tests fuzz/test_fuzz_replay.cpp fuzz/fuzz_targets.cpp)
target_link_libraries(hrik_fuzz_replay_tests PRIVATE hrik_rt hrik_batch_lines hrik_loader GTest::gtest_main)
target_compile_definitions(hrik_fuzz_replay_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}"
                           HRIK_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
gtest_discover_tests(hrik_fuzz_replay_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                     "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/lsan_suppressions.txt")

# Allocation counting on the real-time threads: its own operator new.
add_executable(hrik_rt_alloc_tests rt/test_rt_no_allocation.cpp)
target_link_libraries(hrik_rt_alloc_tests PRIVATE hrik_rt hrik_loader hrik_workloads GTest::gtest_main)
target_compile_definitions(hrik_rt_alloc_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
gtest_discover_tests(hrik_rt_alloc_tests DISCOVERY_TIMEOUT 60)

# The batch tool end to end, on targets it generates: all solved on Justin (the
# iterative variant from guesses within 0.05 rad, as in the experiment) and
# on iiwa14 (from the default initial configuration);
# malformed lines reported by line while the others are still solved.
add_test(NAME batch_tool_justin
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_batch> -DMODEL=${HRIK_MODEL_DIR}/justin.yaml
                 -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/solver_iterative.yaml -DINIT_NOISE=0.05 -DMODE=solve
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_justin -P ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_tool.cmake)
add_test(NAME batch_tool_iiwa14
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_batch> -DMODEL=${HRIK_MODEL_DIR}/iiwa14.yaml
                 -DCONFIG=${HRIK_MODEL_DIR}/solver.yaml -DMODE=solve
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_iiwa14 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_tool.cmake)
# Threads change neither the results nor their order: Justin with restarts
# (their random draws), across several input chunks.
add_test(NAME batch_tool_threads_same_output
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_batch> -DMODEL=${HRIK_MODEL_DIR}/justin.yaml
                 -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/solver_iterative.yaml -DINIT_NOISE=0.2 -DN=700 -DMODE=threads
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_threads -P ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_tool.cmake)
# One arm planned along a path (--make-path, --plan-arm): lwr, and Justin's left arm on a held torso.
add_test(NAME batch_tool_plan_lwr
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_batch> -DMODEL=${HRIK_MODEL_DIR}/lwr.yaml -DARM=arm -DNO_POSE=- -DMODE=plan
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_plan_lwr -P ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_tool.cmake)
add_test(NAME batch_tool_plan_justin
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_batch> -DMODEL=${HRIK_MODEL_DIR}/justin.yaml -DARM=left
                 "-DNO_POSE=- -" -DMODE=plan -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_plan_justin
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_tool.cmake)
add_test(NAME batch_tool_plan_whole_justin
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_batch> -DMODEL=${HRIK_MODEL_DIR}/justin.yaml
                 "-DNO_POSE=- -" -DMODE=plan -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_plan_whole_justin
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_tool.cmake)
add_test(NAME batch_tool_malformed_lines
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_batch> -DMODEL=${HRIK_MODEL_DIR}/iiwa14.yaml -DMODE=malformed
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_malformed -P ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_tool.cmake)

# Every tool's file options on broken files: exit 2, the file named, no
# exception out of any main.
set(startup_tools hrikd=$<TARGET_FILE:hrikd> hrik_target_sender=$<TARGET_FILE:hrik_target_sender>
    hrik_batch=$<TARGET_FILE:hrik_batch> hrik_selfmotion=$<TARGET_FILE:hrik_selfmotion>)
if(HRIK_BUILD_BENCHMARKS)
  list(APPEND startup_tools hrik_bench_kinematics=$<TARGET_FILE:hrik_bench_kinematics>
       hrik_bench_arm_ik=$<TARGET_FILE:hrik_bench_arm_ik> hrik_bench_whole_body=$<TARGET_FILE:hrik_bench_whole_body>
       hrik_experiment=$<TARGET_FILE:hrik_experiment>)
endif()
add_test(NAME tools_startup_errors
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_startup_errors.sh ${CMAKE_CURRENT_BINARY_DIR}/startup_errors
                 ${HRIK_MODEL_DIR} ${startup_tools})

# The daemon and a sender as separate processes over LCM, inside a private
# network namespace (nothing leaves loopback).
add_executable(hrik_integration_tests integration/test_daemon_over_lcm.cpp)
target_link_libraries(hrik_integration_tests PRIVATE hrik_rt hrik_loader hrik_workloads GTest::gtest_main)
target_compile_definitions(hrik_integration_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}"
                           HRIKD="$<TARGET_FILE:hrikd>" SENDER="$<TARGET_FILE:hrik_target_sender>")
add_dependencies(hrik_integration_tests hrikd hrik_target_sender)
add_test(NAME daemon_over_lcm_in_private_network
         COMMAND ${CMAKE_SOURCE_DIR}/tools/in_private_network.sh $<TARGET_FILE:hrik_integration_tests>)
# The daemon's tests follow its 1 kHz loop in real time: they must not share
# the machine with the package test's Debian install.
set_tests_properties(daemon_over_lcm_in_private_network PROPERTIES TIMEOUT 300 RESOURCE_LOCK whole_machine)

# The soak and fault test: hostile packets, sender and daemon killed and
# restarted, CLOCK_REALTIME stepped; every command checked (2 minutes, 1 in
# the sanitized build for CI's time budget; docs/runtime.md reports a
# 10-minute run).
add_executable(hrik_soak integration/soak_main.cpp)
target_link_libraries(hrik_soak PRIVATE hrik_rt hrik_loader hrik_tools_common)
target_compile_definitions(hrik_soak PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}" HRIKD="$<TARGET_FILE:hrikd>"
                           SENDER="$<TARGET_FILE:hrik_target_sender>")
add_dependencies(hrik_soak hrikd hrik_target_sender)
add_test(NAME soak_and_faults_in_private_network
         COMMAND ${CMAKE_SOURCE_DIR}/tools/in_private_network.sh $<TARGET_FILE:hrik_soak> --seconds $<IF:$<BOOL:${HRIK_SANITIZE}>,30,60>
                 --dir ${CMAKE_CURRENT_BINARY_DIR}/soak)
set_tests_properties(soak_and_faults_in_private_network PROPERTIES TIMEOUT 400 RESOURCE_LOCK whole_machine)

# The Python tools (monitor, log plotter) against a running daemon, with
# lcm-logger in between; same private network namespace.
add_test(NAME python_tools_in_private_network
         COMMAND ${CMAKE_SOURCE_DIR}/tools/in_private_network.sh ${CMAKE_CURRENT_SOURCE_DIR}/integration/run_python_tools.sh
                 $<TARGET_FILE:hrikd> ${CMAKE_SOURCE_DIR}/.venv/bin/python ${HRIK_LCM_PYTHONPATH} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/python_tools_out)
set_tests_properties(python_tools_in_private_network PROPERTIES TIMEOUT 120)

# The installed package as a user embeds it: install into a fresh prefix, then
# build and run a project outside the tree that has only find_package(hrik).
set(consumer_flags "")
if(HRIK_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install_and_find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/install_consumer -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
                 -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DVERSION=${PROJECT_VERSION}
                 -DEXTRA_FLAGS=${consumer_flags} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_consumer.cmake)
set_tests_properties(install_and_find_package_consumer PROPERTIES TIMEOUT 300)

# The Python module (docs/python.md) with pytest, in Debian's Python.
if(HRIK_BUILD_PYTHON)
  add_test(NAME python_module_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module_pytest PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${HRIK_PYTHON_MODULE_DIR};HRIK_MODEL_DIR=${HRIK_MODEL_DIR};HRIK_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data" TIMEOUT 120)
endif()

# The heavy headers every test file parses (gtest, Eigen, Jets), compiled once
# per test executable: test files are most of a build from scratch.
foreach(t hrik_tests hrik_rt_tests)  # not the allocation tests: they configure Eigen first
  target_precompile_headers(${t} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <ceres/jet.h>
                            <ceres/tiny_solver.h> <algorithm> <array> <cmath> <string> <vector>)
endforeach()

# `pip install .` into a fresh virtual environment, then the same pytest suite
# against the installed module. Its first run compiles the libraries and the
# module again (4-5 minutes on 2 shared cores: over CI's budget), so it is
# opt-in: -DHRIK_TEST_PIP_INSTALL=ON, label pip.
option(HRIK_TEST_PIP_INSTALL "Test pip install . (scikit-build-core) in a fresh virtual environment" OFF)
if(HRIK_TEST_PIP_INSTALL AND NOT HRIK_SANITIZE)
  add_test(NAME python_pip_install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pip_install.sh ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/pip_install ${HRIK_MODEL_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(python_pip_install PROPERTIES TIMEOUT 1800 LABELS pip)
endif()

# The Debian package: built by cpack, installed with apt into a fresh Debian 12
# that the test makes (mmdebstrap, root), the unit verified, the installed
# hrikd run on its options file and stopped by SIGTERM (docs/deployment.md).
# Most of its time goes to making the Debian (docs/deployment.md); label
# `package`, -DHRIK_TEST_PACKAGE=OFF leaves it out. The package is the release build's:
# not in the sanitized build.
option(HRIK_TEST_PACKAGE "Test the Debian package in a fresh Debian 12 (needs root and mmdebstrap)" ON)
if(HRIK_TEST_PACKAGE AND NOT HRIK_SANITIZE)
  add_test(NAME debian_package_in_fresh_debian
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_check.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/package_check ${CMAKE_SOURCE_DIR} ${PROJECT_VERSION})
  set_tests_properties(debian_package_in_fresh_debian PROPERTIES TIMEOUT 900 LABELS package SKIP_RETURN_CODE 77
                       RESOURCE_LOCK whole_machine)
endif()

# lcm-spy's view of our messages: one of each type encoded by our C++ code,
# decoded with Java through hrik_lcmtypes.jar, every value compared.
add_executable(hrik_encode_messages java/encode_messages.cpp)
target_link_libraries(hrik_encode_messages PRIVATE hrik_rt hrik_loader)
add_dependencies(hrik_encode_messages hrik_lcmtypes_jar)
add_test(NAME lcm_types_decoded_by_java
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/java/run_java_decode.sh $<TARGET_FILE:hrik_encode_messages>
                 ${HRIK_MODEL_DIR}/justin.yaml ${LCM_JAR} ${HRIK_LCM_JAR} ${Java_JAVAC_EXECUTABLE} ${Java_JAVA_EXECUTABLE}
                 ${CMAKE_CURRENT_BINARY_DIR}/java_decode ${HRIK_LCM_TYPES})
set_tests_properties(lcm_types_decoded_by_java PROPERTIES TIMEOUT 120)
