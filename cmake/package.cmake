# The Debian package (cpack -G DEB in the build directory): hrik_<version>_amd64.deb
# with everything `cmake --install` puts under /usr, hrikd.service and the
# options file /etc/hrik/hrikd.conf (a conffile: an edit survives upgrades).
# Its dependencies are what dpkg-shlibdeps finds the installed binaries
# need: Debian 12's runtime libraries. Embedding through find_package needs
# the -dev packages too: suggested. docs/deployment.md.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hrik)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "hrik developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time inverse kinematics for redundant robots: hrikd, tools, libraries")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "hrikd solves TCP targets received over LCM into joint commands in a\n real-time loop, with latency statistics; hrikd.service runs it with\n SCHED_FIFO, locked memory and pinned CPUs. Also the static libraries, headers\n and CMake package (find_package(hrik)), the LCM message types and the\n shipped robot models.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # hrik_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "cmake, pkg-config, libeigen3-dev, libceres-dev, liburdfdom-dev, libyaml-cpp-dev, liblcm-dev, liblcm-bin")
# Installed as into /usr, under DESTDIR: install_service.cmake then puts the
# options file under /etc.
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_PREFIX /usr)  # the prefix under DESTDIR
set(CPACK_SET_DESTDIR ON)
configure_file(${PROJECT_SOURCE_DIR}/cmake/debian/conffiles ${PROJECT_BINARY_DIR}/debian/conffiles COPYONLY)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/conffiles ${PROJECT_SOURCE_DIR}/cmake/debian/postinst
    ${PROJECT_SOURCE_DIR}/cmake/debian/prerm ${PROJECT_SOURCE_DIR}/cmake/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
