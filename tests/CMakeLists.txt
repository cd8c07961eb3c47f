find_package(GTest REQUIRED)
find_package(Ceres REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

add_executable(hrik_tests
  test_model_loading.cpp
  test_loader_errors.cpp
  test_forward_kinematics.cpp
  test_closed_form.cpp
  test_closed_form_edges.cpp
  test_closed_form_derivatives.cpp
  test_arm_choice.cpp
  test_fast_atan2.cpp
  test_arm_ik.cpp
  test_whole_body.cpp
  test_nonlinear.cpp
  test_validity.cpp
)
target_link_libraries(hrik_tests PRIVATE hrik_loader hrik_kdl_bridge Ceres::ceres GTest::gtest_main)
target_compile_definitions(hrik_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
gtest_discover_tests(hrik_tests DISCOVERY_TIMEOUT 60)

# The command-line tools keep working: run them on the shipped models.
add_test(NAME selfmotion_tool_runs
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hrik_selfmotion> -DMODEL_DIR=${HRIK_MODEL_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/selfmotion_out -P ${CMAKE_CURRENT_SOURCE_DIR}/run_selfmotion_tool.cmake)

# Allocation counting replaces the global operator new: its own executable.
add_executable(hrik_alloc_tests test_no_allocation.cpp)
target_link_libraries(hrik_alloc_tests PRIVATE hrik_loader Ceres::ceres GTest::gtest_main)
target_compile_definitions(hrik_alloc_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
gtest_discover_tests(hrik_alloc_tests DISCOVERY_TIMEOUT 60)

# The benchmark tools keep working (figures are in docs/; nothing is timed here).
if(HRIK_BUILD_BENCHMARKS)
  add_test(NAME bench_kinematics_quick COMMAND hrik_bench_kinematics --quick)
  add_test(NAME bench_arm_ik_quick COMMAND hrik_bench_arm_ik --quick --model ${HRIK_MODEL_DIR}/iiwa14.yaml)
endif()
if(HRIK_BUILD_BENCHMARKS)
  add_test(NAME bench_whole_body_quick COMMAND hrik_bench_whole_body --targets 10)
endif()
