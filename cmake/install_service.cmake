# Run by `cmake --install` (install.cmake): hrikd.service and its options file
# hrikd.conf, written with the paths of the prefix installed into. The options
# file goes where GNUInstallDirs puts a sysconfdir: /etc for the /usr prefix
# (the Debian package), else <prefix>/etc. Set by install.cmake: HRIK_DAEMON_DIR
# (the templates), HRIK_STAGING_DIR, HRIK_BINDIR, HRIK_MODELDIR, HRIK_UNITDIR.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(etc /etc)
else()
  set(etc ${CMAKE_INSTALL_PREFIX}/etc)
endif()
set(HRIK_CONF_FILE ${etc}/hrik/hrikd.conf)
set(HRIK_HRIKD ${CMAKE_INSTALL_PREFIX}/${HRIK_BINDIR}/hrikd)
set(HRIK_MODELS ${CMAKE_INSTALL_PREFIX}/${HRIK_MODELDIR})
configure_file(${HRIK_DAEMON_DIR}/hrikd.conf.in ${HRIK_STAGING_DIR}/hrikd.conf @ONLY)
configure_file(${HRIK_DAEMON_DIR}/hrikd.service.in ${HRIK_STAGING_DIR}/hrikd.service @ONLY)
file(INSTALL ${HRIK_STAGING_DIR}/hrikd.conf DESTINATION ${etc}/hrik)
file(INSTALL ${HRIK_STAGING_DIR}/hrikd.service DESTINATION ${CMAKE_INSTALL_PREFIX}/${HRIK_UNITDIR})
