# What the tool mains share: the option parser, the pose-line parser, the
# guard that keeps exceptions inside main.
add_library(hrik_tools_common options.cpp pose_line.cpp)
target_include_directories(hrik_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hrik_tools_common PUBLIC hrik_core)
