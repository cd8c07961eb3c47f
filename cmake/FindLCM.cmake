# Finds the LCM C/C++ library (Debian's liblcm-dev ships no CMake package) and
# defines the imported target LCM::lcm. Used by the build and installed next
# to hrikConfig.cmake, so a consumer finds LCM exactly as the build did.
find_library(LCM_LIBRARY lcm)
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(LCM REQUIRED_VARS LCM_LIBRARY LCM_INCLUDE_DIR)

if(LCM_FOUND AND NOT TARGET LCM::lcm)
  add_library(LCM::lcm UNKNOWN IMPORTED)
  set_target_properties(LCM::lcm PROPERTIES IMPORTED_LOCATION "${LCM_LIBRARY}"
                                            INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR}")
endif()
mark_as_advanced(LCM_LIBRARY LCM_INCLUDE_DIR)
