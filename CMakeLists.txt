cmake_minimum_required(VERSION 3.25)
project(hrik LANGUAGES CXX VERSION 0.1.0)

# Real-time IK for highly redundant robots: closed-form S-R-S arm sub-chains
# inside a Levenberg-Marquardt optimisation over the redundant joints.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HRIK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HRIK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HRIK_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(HRIK_BUILD_PYTHON "Build the Python module hrik (Debian's pybind11; not with the sanitizers)" ON)
option(HRIK_FUZZ "Build only the libFuzzer targets, with clang (tools/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# sqrt inlines to one instruction without the errno path; no other math changes.
add_compile_options(-fno-math-errno)
if(HRIK_SANITIZE)
  # UBSan without its null and alignment checks: they instrument every reference binding and
  # member access, which doubles the compile time of Eigen-heavy code; a null dereference still
  # faults and ASan reports it with its stack, as does a misaligned vectorised Eigen access.
  set(hrik_ubsan_skipped -fno-sanitize=null,alignment)
  add_compile_options(-fsanitize=address,undefined ${hrik_ubsan_skipped} -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)  # FindLCM.cmake
include(GNUInstallDirs)
# Where the installed package keeps its data (cmake/install.cmake); the tools find
# the models there relative to their own directory (tools/common/model_dir.h).
set(HRIK_INSTALL_MODELDIR ${CMAKE_INSTALL_DATADIR}/hrik/models)
set(HRIK_INSTALL_LCMDIR ${CMAKE_INSTALL_DATADIR}/hrik/lcmtypes)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(yaml-cpp REQUIRED)

# Where the shipped robot models live, for tools and tests.
set(HRIK_MODEL_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models")

if(HRIK_BUILD_PYTHON AND (HRIK_SANITIZE OR HRIK_FUZZ))
  set(HRIK_BUILD_PYTHON OFF)  # an instrumented module needs the sanitizer runtime preloaded into Python
endif()
if(HRIK_BUILD_PYTHON)
  # Debian's Python, whose NumPy and pytest tools/setup.sh installs, over any other on the PATH.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  # The static libraries the module links must be position independent.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(core)
add_subdirectory(lcmtypes)
if(HRIK_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(rt)
add_subdirectory(tools)
if(HRIK_BUILD_PYTHON)
  add_subdirectory(tools/python)
endif()
include(cmake/install.cmake)
include(cmake/package.cmake)

if(HRIK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
