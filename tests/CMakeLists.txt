find_package(doctest REQUIRED)

add_library(graindem_test_main OBJECT support/test_main.cpp)
target_link_libraries(graindem_test_main PUBLIC doctest::doctest)

# One executable per test file; `labels` chooses the ctest labels
# (default: unit). The heavy physics runs carry `slow` and stay out of the
# default suite (ctest -LE slow).
function(graindem_test name)
  cmake_parse_arguments(T "" "" "LABELS" ${ARGN})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE graindem::graindem graindem_test_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE GRAINDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

graindem_test(test_liggghts LABELS physics)
graindem_test(test_analytic LABELS physics)
graindem_test(test_invariants LABELS physics)
graindem_test(test_slots)
graindem_test(test_materials)
graindem_test(test_neighbors)
graindem_test(test_history)
graindem_test(test_particles)
graindem_test(test_io)
graindem_test(test_drive)

# The installed package works for a downstream project (find_package + link).
add_test(NAME install_and_use_package
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_check -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install_and_use_package PROPERTIES LABELS install)

# Wrong compositions are refused at compile time with a message a user understands.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(_gd_includes ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include ${_eigen_inc})
file(GLOB _compile_fail_sources ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
foreach(src ${_compile_fail_sources})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME compile_fail_${name}
           COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DINCLUDES=${_gd_includes}" -DSOURCE=${src}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/check.cmake)
  set_tests_properties(compile_fail_${name} PROPERTIES LABELS compile_fail)
endforeach()
graindem_test(test_lanes)

graindem_test(test_chain1d LABELS physics)
graindem_test(test_threads)

graindem_test(test_prepare)
graindem_test(test_packing)
graindem_test(test_checkpoint)
graindem_test(test_waves)
graindem_test(test_sensors)
graindem_test(test_wave_analysis)
graindem_test(test_shock)
graindem_test(test_stability)
graindem_test(test_reproducibility)

# Every header is immune to include order.
add_test(NAME headers_include_order
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DINCLUDES=${_gd_includes}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/headers/check_headers.cmake)
set_tests_properties(headers_include_order PROPERTIES LABELS headers)
add_subdirectory(fuzz)
