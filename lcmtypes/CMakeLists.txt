# Message types, generated at build time by lcm-gen: C++ headers for the
# daemon and tests, Python modules for the tools, and a jar so lcm-spy can
# show our messages (tools/setup.sh installs the JDK).
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(LCM REQUIRED)  # cmake/FindLCM.cmake: LCM::lcm

set(HRIK_LCM_TYPES tcp_targets_t tcp_path_t joint_state_t joint_command_t latency_histogram_t rt_stats_t)
set(lcm_files "")
set(cpp_headers "")
set(py_modules "")
set(java_sources "")
foreach(t ${HRIK_LCM_TYPES})
  list(APPEND lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/${t}.lcm)
  list(APPEND cpp_headers ${CMAKE_CURRENT_BINARY_DIR}/cpp/hrik_lcm/${t}.hpp)
  list(APPEND py_modules ${CMAKE_CURRENT_BINARY_DIR}/python/hrik_lcm/${t}.py)
  list(APPEND java_sources ${CMAKE_CURRENT_BINARY_DIR}/java/hrik_lcm/${t}.java)
endforeach()

add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${CMAKE_CURRENT_BINARY_DIR}/cpp ${lcm_files}
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen: C++ message types")
add_custom_command(
  OUTPUT ${py_modules}
  COMMAND ${LCM_GEN} --python --ppath ${CMAKE_CURRENT_BINARY_DIR}/python ${lcm_files}
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen: Python message types")
add_custom_target(hrik_lcmtypes_gen ALL DEPENDS ${cpp_headers} ${py_modules})

add_library(hrik_lcmtypes INTERFACE)
add_library(hrik::lcmtypes ALIAS hrik_lcmtypes)
set_target_properties(hrik_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
add_dependencies(hrik_lcmtypes hrik_lcmtypes_gen)
target_include_directories(hrik_lcmtypes SYSTEM INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/cpp>)
# (Not SYSTEM: CMake would export that relative path unprefixed. A consumer sees
# an imported target's includes as system headers anyway.)
target_include_directories(hrik_lcmtypes INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hrik_lcmtypes INTERFACE LCM::lcm)

# For the Python tools: PYTHONPATH=<build>/lcmtypes/python
set(HRIK_LCM_PYTHONPATH ${CMAKE_CURRENT_BINARY_DIR}/python PARENT_SCOPE)
# For the install rules (cmake/install.cmake).
set(HRIK_LCM_FILES ${lcm_files} PARENT_SCOPE)
set(HRIK_LCM_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/cpp PARENT_SCOPE)
set(HRIK_LCM_JAR ${CMAKE_CURRENT_BINARY_DIR}/hrik_lcmtypes.jar PARENT_SCOPE)

find_package(Java COMPONENTS Runtime Development REQUIRED)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH REQUIRED)  # liblcm-java
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/hrik_lcmtypes.jar
  COMMAND ${LCM_GEN} --java --jpath ${CMAKE_CURRENT_BINARY_DIR}/java ${lcm_files}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${CMAKE_CURRENT_BINARY_DIR}/classes ${java_sources}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${CMAKE_CURRENT_BINARY_DIR}/hrik_lcmtypes.jar -C ${CMAKE_CURRENT_BINARY_DIR}/classes .
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen + javac: hrik_lcmtypes.jar for lcm-spy")
add_custom_target(hrik_lcmtypes_jar ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/hrik_lcmtypes.jar)
# For the Java decoding test (LCM_JAR and Java's executables are cached).
set(HRIK_LCM_TYPES ${HRIK_LCM_TYPES} PARENT_SCOPE)
