# The real-time runtime: periodic loop, IK task, LCM bridge, statistics,
# and the daemon hrikd.
find_package(Threads REQUIRED)

add_library(hrik_rt
  src/latency_histogram.cpp
  src/names.cpp
  src/joint_interpolator.cpp
  src/ik_task.cpp
  src/runtime.cpp
  src/realtime_setup.cpp
  src/wire_messages.cpp
  src/message_checks.cpp
  src/lcm_bridge.cpp
  src/socket_stats.cpp
  src/latency_table.cpp
  src/demo_targets.cpp
  src/target_status.cpp
  src/target_message.cpp
  src/path_planning.cpp
)
add_library(hrik::rt ALIAS hrik_rt)
set_target_properties(hrik_rt PROPERTIES EXPORT_NAME rt)
target_include_directories(hrik_rt PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hrik_rt PUBLIC hrik_core hrik_lcmtypes Threads::Threads)

add_executable(hrikd daemon/hrikd_main.cpp)
target_link_libraries(hrikd PRIVATE hrik_rt hrik_loader hrik_tools_common)
