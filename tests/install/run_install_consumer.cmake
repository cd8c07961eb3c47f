# Installs the build into a fresh prefix, then configures, builds and runs a
# consumer project outside the tree that knows hrik only through
# find_package(hrik REQUIRED) with that prefix on CMAKE_PREFIX_PATH.
#   -DBUILD_DIR=<hrik build> -DOUT=<scratch dir> -DCONSUMER=<tests/install/consumer>
#   -DSOURCE_DIR=<hrik source> -DGENERATOR=... -DCXX=... -DVERSION=<hrik version>
#   [-DEXTRA_FLAGS=...]: compile and link flags the installed libraries need (the sanitizers)
file(REMOVE_RECURSE ${OUT})
set(prefix ${OUT}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# What the issue asks to be installed, by path.
foreach(f bin/hrikd bin/hrik_batch bin/hrik_selfmotion bin/hrik_target_sender
          include/hrik/solve/solver.h include/hrik/loader/model_loader.h include/hrik_rt/runtime.h
          include/hrik_lcm/joint_command_t.hpp share/hrik/lcmtypes/tcp_targets_t.lcm
          share/hrik/models/justin.yaml share/hrik/models/justin.urdf share/hrik/models/solver.yaml
          etc/hrik/hrikd.conf lib/systemd/system/hrikd.service)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
file(GLOB_RECURSE config_files ${prefix}/*/hrikConfig.cmake)
list(LENGTH config_files n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one installed hrikConfig.cmake, found: ${config_files}")
endif()
# The package must not point back into the source or build tree.
get_filename_component(cmake_dir ${config_files} DIRECTORY)
file(GLOB package_files ${cmake_dir}/*.cmake)
foreach(f IN LISTS package_files)
  file(READ ${f} text)
  foreach(tree ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${text}" "${tree}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} refers to ${tree}")
    endif()
  endforeach()
endforeach()

# The service's files name the prefix's hrikd, options file and models.
file(READ ${prefix}/lib/systemd/system/hrikd.service unit)
string(FIND "${unit}" "ExecStart=${prefix}/bin/hrikd --options-file ${prefix}/etc/hrik/hrikd.conf\n" at)
if(at EQUAL -1)
  message(FATAL_ERROR "hrikd.service does not start the prefix's hrikd on its options file:\n${unit}")
endif()
file(READ ${prefix}/etc/hrik/hrikd.conf conf)
string(FIND "${conf}" "\nmodel = ${prefix}/share/hrik/models/justin.yaml\n" at)
if(at EQUAL -1)
  message(FATAL_ERROR "hrikd.conf does not name the prefix's model:\n${conf}")
endif()

# The consumer: configured against the prefix only.
set(flags_args)
if(EXTRA_FLAGS)
  set(flags_args -DCMAKE_CXX_FLAGS=${EXTRA_FLAGS} -DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS})
endif()
run("configuring the consumer" ${CMAKE_COMMAND} -S ${CONSUMER} -B ${OUT}/consumer-build -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} ${flags_args})
string(FIND "${last_output}" "hrik ${VERSION}, models in ${prefix}/" at)
if(at EQUAL -1)
  message(FATAL_ERROR "find_package(hrik) did not report version ${VERSION} and models under the prefix:\n${last_output}")
endif()
run("building the consumer" ${CMAKE_COMMAND} --build ${OUT}/consumer-build)
run("running the consumer" ${OUT}/consumer-build/hrik_consumer)
if(NOT last_output MATCHES "^consumer: solved justin with hrik ${VERSION}: ")
  message(FATAL_ERROR "unexpected consumer output:\n${last_output}")
endif()
message(STATUS "${last_output}")

# An installed tool on the installed models.
run("installed hrik_batch" ${prefix}/bin/hrik_batch --model ${prefix}/share/hrik/models/iiwa14.yaml --make-targets 2
    --out ${OUT}/targets.txt)
run("installed hrik_batch solving" ${prefix}/bin/hrik_batch --model ${prefix}/share/hrik/models/iiwa14.yaml
    --config ${prefix}/share/hrik/models/solver.yaml --in ${OUT}/targets.txt --out ${OUT}/results.txt)
