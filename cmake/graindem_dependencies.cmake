# The libraries graindem's headers use, found the same way in the source tree
# and in an installed package (graindemConfig.cmake includes this file).
include(CMakeFindDependencyMacro)
if(NOT TARGET Eigen3::Eigen)
  find_dependency(Eigen3 3.3 NO_MODULE)
endif()
# Debian's xsimd package names a link dependency "xtl" without declaring it;
# finding xtl first turns that name into the header-only target it means.
if(NOT TARGET xtl)
  find_package(xtl QUIET)
endif()
if(NOT TARGET xsimd)
  find_dependency(xsimd 8)
endif()
if(NOT TARGET nanoflann::nanoflann)
  find_dependency(nanoflann)
endif()
if(TARGET xsimd AND NOT TARGET xtl)
  get_target_property(_graindem_xsimd_links xsimd INTERFACE_LINK_LIBRARIES)
  if(_graindem_xsimd_links MATCHES "xtl")
    message(FATAL_ERROR "graindem: the installed xsimd links a library named 'xtl' "
                        "that CMake cannot find. On Debian: apt-get install xtl-dev")
  endif()
endif()
