# A controller project embedding hrik from an installed prefix, as a user's
# would: nothing but find_package(hrik) (tests/install/run_install_consumer.cmake).
cmake_minimum_required(VERSION 3.25)
project(hrik_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hrik REQUIRED)
message(STATUS "hrik ${hrik_VERSION}, models in ${hrik_MODEL_DIR}")

add_executable(hrik_consumer consumer_main.cpp)
target_link_libraries(hrik_consumer PRIVATE hrik::loader hrik::core hrik::rt hrik::lcmtypes)
target_compile_definitions(hrik_consumer PRIVATE HRIK_MODEL_DIR="${hrik_MODEL_DIR}"
                           HRIK_VERSION="${hrik_VERSION}")
