find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(hrik_tests
  test_model_loading.cpp
  test_closed_form.cpp
)
target_link_libraries(hrik_tests PRIVATE hrik_loader GTest::gtest_main)
target_compile_definitions(hrik_tests PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
gtest_discover_tests(hrik_tests DISCOVERY_TIMEOUT 60)
