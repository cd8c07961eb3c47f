# libFuzzer targets (clang only: configured by tools/fuzz.sh with
# -DHRIK_FUZZ=ON, which builds nothing else). Each binary links the parsers
# it fuzzes, built here from their sources with coverage instrumentation,
# ASan and UBSan.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HRIK_FUZZ needs clang (tools/fuzz.sh configures it)")
endif()
# What is fuzzed gets coverage, ASan and UBSan; the solver core, which the
# parsers only link, is built at -O0 without them (ten times faster to compile).
set(fuzz_flags -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(hrik_core PRIVATE -O0 -g0)
target_compile_options(hrik_loader PRIVATE ${fuzz_flags})
set(hrik_src ${CMAKE_SOURCE_DIR})
add_library(hrik_fuzz_subjects STATIC
  fuzz_targets.cpp
  ${hrik_src}/rt/src/wire_messages.cpp
  ${hrik_src}/rt/src/message_checks.cpp
  ${hrik_src}/rt/src/names.cpp
  ${hrik_src}/tools/batch/target_line.cpp
  ${hrik_src}/tools/common/pose_line.cpp)
target_include_directories(hrik_fuzz_subjects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${hrik_src}/rt/include
                           ${hrik_src}/tools/batch ${hrik_src}/tools/common)
target_link_libraries(hrik_fuzz_subjects PUBLIC hrik_loader hrik_lcmtypes)
target_compile_definitions(hrik_fuzz_subjects PRIVATE HRIK_MODEL_DIR="${HRIK_MODEL_DIR}")
target_compile_options(hrik_fuzz_subjects PRIVATE ${fuzz_flags})

set(HRIK_FUZZ_TARGETS tcp_targets=tcpTargets tcp_path=tcpPath joint_state=jointState batch_line=batchLine urdf=urdf sidecar=sidecar
    solver_config=solverConfig)
foreach(pair ${HRIK_FUZZ_TARGETS})
  string(REPLACE "=" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 entry)
  add_executable(fuzz_${name} fuzz_main.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE HRIK_FUZZ_ENTRY=${entry})
  target_compile_options(fuzz_${name} PRIVATE ${fuzz_flags})
  target_link_libraries(fuzz_${name} PRIVATE hrik_fuzz_subjects)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=address,undefined,fuzzer)
endforeach()
