cmake_minimum_required(VERSION 3.20)
project(graindem VERSION 0.1.0
        DESCRIPTION "Header-only soft-sphere DEM for granular matter"
        LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GRAINDEM_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(GRAINDEM_IS_TOP_LEVEL ON)
endif()

option(GRAINDEM_BUILD_TESTS "Build the test suite" ${GRAINDEM_IS_TOP_LEVEL})
option(GRAINDEM_BUILD_EXAMPLES "Build the example programs" ${GRAINDEM_IS_TOP_LEVEL})
option(GRAINDEM_BUILD_BENCH "Build the benchmarks" ${GRAINDEM_IS_TOP_LEVEL})
option(GRAINDEM_OPENMP "Use OpenMP threads (simulation_options::threads)" ON)

if(GRAINDEM_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(graindem_dependencies)

add_library(graindem INTERFACE)
add_library(graindem::graindem ALIAS graindem)
target_compile_features(graindem INTERFACE cxx_std_20)
target_include_directories(graindem INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(graindem INTERFACE Eigen3::Eigen xsimd nanoflann::nanoflann)
if(GRAINDEM_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(graindem INTERFACE OpenMP::OpenMP_CXX)
endif()
set(GRAINDEM_WITH_OPENMP ${GRAINDEM_OPENMP})

# Opt-in: compile the consumer for the build machine's own instruction set.
# Kept separate so the installed package never imposes -march on anyone.
add_library(graindem_native INTERFACE)
add_library(graindem::native ALIAS graindem_native)
target_link_libraries(graindem_native INTERFACE graindem)
target_compile_options(graindem_native INTERFACE -march=native)
set_target_properties(graindem_native PROPERTIES EXPORT_NAME native)

configure_file(cmake/config.hpp.in "${PROJECT_BINARY_DIR}/include/graindem/config.hpp" @ONLY)

# ---- install and package export ---------------------------------------------
install(DIRECTORY include/graindem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${PROJECT_BINARY_DIR}/include/graindem/config.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/graindem)
install(TARGETS graindem graindem_native EXPORT graindemTargets)
set(GRAINDEM_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/graindem)
install(EXPORT graindemTargets NAMESPACE graindem:: DESTINATION ${GRAINDEM_CMAKE_DIR})
configure_package_config_file(cmake/graindemConfig.cmake.in
  "${PROJECT_BINARY_DIR}/graindemConfig.cmake"
  INSTALL_DESTINATION ${GRAINDEM_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/graindemConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/graindemConfig.cmake"
              "${PROJECT_BINARY_DIR}/graindemConfigVersion.cmake"
              cmake/graindem_dependencies.cmake
        DESTINATION ${GRAINDEM_CMAKE_DIR})

if(GRAINDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRAINDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GRAINDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
