# What `cmake --install <build> --prefix P` puts under P (docs/deployment.md):
# the libraries and their public headers, the generated LCM headers and the
# .lcm files, hrikd and the tools, the shipped models with the default solver
# configuration, the CMake package (hrikConfig.cmake: hrik::core,
# hrik::loader, hrik::rt, hrik::lcmtypes), and hrikd's service (the systemd
# unit and its options file).
include(CMakePackageConfigHelpers)

set(HRIK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hrik)

install(TARGETS hrik_core hrik_loader hrik_rt hrik_lcmtypes EXPORT hrikTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hrikd hrik_batch hrik_selfmotion hrik_target_sender hrik_tracking_client
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Public headers: the core's and the loader's both under include/hrik/, the
# runtime's under include/hrik_rt/, the generated messages under include/hrik_lcm/.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/hrik ${PROJECT_SOURCE_DIR}/core/loader/include/hrik
                  ${PROJECT_SOURCE_DIR}/rt/include/hrik_rt
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${HRIK_LCM_CPP_DIR}/hrik_lcm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The message definitions, the Python modules lcm-gen made from them, and the
# jar for lcm-spy.
install(FILES ${HRIK_LCM_FILES} DESTINATION ${HRIK_INSTALL_LCMDIR})
install(DIRECTORY ${HRIK_LCM_PYTHONPATH}/hrik_lcm DESTINATION ${CMAKE_INSTALL_DATADIR}/hrik/python)
install(FILES ${HRIK_LCM_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)

# The shipped robots (URDF + sidecar) and the default solver configuration.
install(DIRECTORY ${HRIK_MODEL_DIR}/ DESTINATION ${HRIK_INSTALL_MODELDIR})

install(EXPORT hrikTargets NAMESPACE hrik:: DESTINATION ${HRIK_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hrikConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/hrikConfig.cmake
                              INSTALL_DESTINATION ${HRIK_INSTALL_CMAKEDIR}
                              PATH_VARS HRIK_INSTALL_MODELDIR HRIK_INSTALL_LCMDIR)
# 0.x: a minor version may break the interface, so only the same minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hrikConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hrikConfig.cmake ${PROJECT_BINARY_DIR}/hrikConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindLCM.cmake
        DESTINATION ${HRIK_INSTALL_CMAKEDIR})

# hrikd.service and /etc/hrik/hrikd.conf (or <prefix>/etc/...): their paths
# are the prefix's, known only at install time.
install(CODE "set(HRIK_DAEMON_DIR \"${PROJECT_SOURCE_DIR}/rt/daemon\")
              set(HRIK_STAGING_DIR \"${PROJECT_BINARY_DIR}/service\")
              set(HRIK_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
              set(HRIK_MODELDIR \"${HRIK_INSTALL_MODELDIR}\")
              set(HRIK_UNITDIR \"lib/systemd/system\")")
install(SCRIPT ${PROJECT_SOURCE_DIR}/cmake/install_service.cmake)
