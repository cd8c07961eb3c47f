# Command-line tools and benchmarks.
add_executable(hrik_selfmotion selfmotion/selfmotion_main.cpp)
target_link_libraries(hrik_selfmotion PRIVATE hrik_loader)
