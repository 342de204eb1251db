find_package(doctest REQUIRED)

add_library(graindem_test_main OBJECT support/test_main.cpp)
target_link_libraries(graindem_test_main PUBLIC doctest::doctest)

# One executable per test file; `labels` chooses the ctest labels
# (default: unit). The heavy physics runs carry `slow` and stay out of the
# default suite (ctest -LE slow).
# NATIVE builds SOURCE (default: name.cpp) for the build machine's own
# instruction set (graindem::native), so its widest SIMD path is tested too.
function(graindem_test name)
  cmake_parse_arguments(T "NATIVE" "SOURCE" "LABELS" ${ARGN})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_SOURCE)
    set(T_SOURCE ${name}.cpp)
  endif()
  add_executable(${name} ${T_SOURCE})
  if(T_NATIVE)
    target_link_libraries(${name} PRIVATE graindem::native graindem_test_main)
  else()
    target_link_libraries(${name} PRIVATE graindem::graindem graindem_test_main)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE GRAINDEM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

graindem_test(test_liggghts LABELS physics)
graindem_test(test_lammps LABELS physics)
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
graindem_test(test_threads_native SOURCE test_threads.cpp NATIVE)

graindem_test(test_prepare)
graindem_test(test_packing)
graindem_test(test_checkpoint)
graindem_test(test_waves)
graindem_test(test_sensors)
graindem_test(test_wave_analysis)
graindem_test(test_authors_rules)
graindem_test(test_shock)
graindem_test(test_stability)
graindem_test(test_reproducibility)

# The MPI decomposition against the serial run on the benchmark bed, with 1,
# 2 and 3 processes (OpenMPI's mpirun; the machine may have fewer cores).
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  function(graindem_mpi_program name)
    add_executable(${name} mpi/${name}.cpp)
    target_link_libraries(${name} PRIVATE graindem::graindem MPI::MPI_CXX)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/bench ${CMAKE_CURRENT_SOURCE_DIR}/mpi)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  endfunction()
  # graindem_mpi_test(NAME PROCESSES PROGRAM ARGS... [PROPERTIES ...]): mpirun, label mpi, the bed fixture
  function(graindem_mpi_test name np program)
    cmake_parse_arguments(T "" "" "PROPERTIES" ${ARGN})
    add_test(NAME ${name}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${np}
                     $<TARGET_FILE:${program}> ${T_UNPARSED_ARGUMENTS})
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED mpi_bed LABELS mpi ENVIRONMENT "OMP_NUM_THREADS=1"
                         ${T_PROPERTIES})
  endfunction()
  graindem_mpi_program(test_mpi_slabs)
  graindem_mpi_program(test_mpi_checkpoint)
  set(_mpi_bed ${CMAKE_CURRENT_BINARY_DIR}/mpi/paper_bed_28973.dump)
  add_test(NAME mpi_unpack_bed
           COMMAND sh -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/mpi' && xz -dc '${PROJECT_SOURCE_DIR}/bench/beds/paper_bed_28973.dump.xz' > '${_mpi_bed}'")
  set_tests_properties(mpi_unpack_bed PROPERTIES FIXTURES_SETUP mpi_bed LABELS mpi)
  # 1,000 steps, the slab boundaries re-evaluated at every rebuild so particles migrate
  foreach(np 1 2 3)
    graindem_mpi_test(test_mpi_slabs_np${np} ${np} test_mpi_slabs ${_mpi_bed} 1000 1)
  endforeach()
  # half way the boundaries jump by 2 cm: thousands of particles change process with their pair and wall history
  graindem_mpi_test(test_mpi_slabs_np3_jump 3 test_mpi_slabs ${_mpi_bed} 1000 1 jump)
  # a NaN on one process stops every process (a hang would hit the timeout)
  graindem_mpi_test(test_mpi_slabs_np3_nan 3 test_mpi_slabs ${_mpi_bed} 20 1 nan PROPERTIES TIMEOUT 120)
  # hybrid: 2 processes of 2 threads each
  graindem_mpi_test(test_mpi_slabs_np2_threads2 2 test_mpi_slabs ${_mpi_bed} 300 1 plain 2)
  # process grids: the periodic x cut (2 along it: each process is both neighbours of the other; 3: a ring),
  # x and y (corner ghosts), y and z (the layout for many processes)
  foreach(layout "2;2x1x1" "3;3x1x1" "4;2x2x1" "4;1x2x2")
    list(GET layout 0 np)
    list(GET layout 1 grid)
    graindem_mpi_test(test_mpi_grid_np${np}_${grid} ${np} test_mpi_slabs ${_mpi_bed} 1000 1 plain 1 ${grid})
  endforeach()
  # a checkpoint written by 3 processes, read by 3 (write) and by 2 (read), each against a serial run reading it
  set(_mpi_ckpt ${CMAKE_CURRENT_BINARY_DIR}/mpi/three_processes.ckpt)
  graindem_mpi_test(test_mpi_checkpoint_write_np3 3 test_mpi_checkpoint ${_mpi_bed} 300 write ${_mpi_ckpt}
                    PROPERTIES FIXTURES_SETUP mpi_ckpt)
  graindem_mpi_test(test_mpi_checkpoint_read_np2 2 test_mpi_checkpoint ${_mpi_bed} 300 read ${_mpi_ckpt})
  set_tests_properties(test_mpi_checkpoint_read_np2 PROPERTIES FIXTURES_REQUIRED "mpi_bed;mpi_ckpt")
  # a law acting beyond touching over processes whose grains differ in size (each lists as far as the bed's widest reach)
  graindem_mpi_program(test_mpi_reach)
  foreach(np 2 3)
    graindem_mpi_test(test_mpi_reach_np${np} ${np} test_mpi_reach)
  endforeach()
  # pouring, settling, tapping and trimming on 2 and 3 processes against the serial preparation
  graindem_mpi_program(test_mpi_prepare)
  foreach(np 2 3)
    graindem_mpi_test(test_mpi_prepare_np${np} ${np} test_mpi_prepare)
  endforeach()
  foreach(dir ${MPI_CXX_INCLUDE_DIRS})
    list(APPEND _gd_includes ${dir})
  endforeach()
  set(_with_mpi ON)
else()
  message(STATUS "MPI not found: decompose/mpi_slabs.hpp and its tests are skipped")
  set(_with_mpi OFF)
endif()

# Every header is immune to include order.
add_test(NAME headers_include_order
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} "-DINCLUDES=${_gd_includes}" -DWITH_MPI=${_with_mpi}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/headers/check_headers.cmake)
set_tests_properties(headers_include_order PROPERTIES LABELS headers)
add_subdirectory(fuzz)
# The folders of include/graindem/ are layers: no include cycle between them
# (and the check finds one where there is).
find_program(GRAINDEM_PYTHON3 python3 REQUIRED)
add_test(NAME include_layers
         COMMAND ${GRAINDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/headers/include_layers.py ${PROJECT_SOURCE_DIR}/include)
set_tests_properties(include_layers PROPERTIES LABELS headers PASS_REGULAR_EXPRESSION "no cycle between the")
add_test(NAME include_layers_finds_a_cycle
         COMMAND ${GRAINDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/headers/include_layers.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/headers/cycle_fixture)
set_tests_properties(include_layers_finds_a_cycle PROPERTIES LABELS headers
  PASS_REGULAR_EXPRESSION "cycle: alpha <-> beta\n  alpha/a.hpp -> beta/b.hpp\n  beta/b.hpp -> alpha/a.hpp\n1 cycle")

# The metre runs' comparison with the paper's tables (docs/metre_runs/comparison.md)
# stays honest: every run the manifest names has its summary and matches one
# row of the paper's table, and the key comparisons read as docs/metre.md says.
set(_check_exit "\"$0\" \"$1\" \"$2\" --check 2>&1; echo \"exit status $?\"")
add_test(NAME paper_compare_metre_runs
         COMMAND sh -c "${_check_exit}" ${GRAINDEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/paper/compare_runs.py
                 ${PROJECT_SOURCE_DIR}/docs/metre_runs/comparisons.csv)
set_tests_properties(paper_compare_metre_runs PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "fill_height: height_cm=10, vp_m_s=10 \\| c_p \\[m/s\\] \\| 9\\.46 \\| 9\\.54 \\+- 0\\.55 \\| -0\\.1 \\|.*exit status 0")
# The paper-geometry runs' table (docs/paper_runs/table.md) is the runs' own
# summaries under both measurements, and reads as docs/paper_scale.md says.
add_test(NAME paper_scale_table_current
         COMMAND sh -c "\"$0\" \"$1\" \"$2\" --check \"$3\" 2>&1; echo \"exit status $?\""
                 ${GRAINDEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/paper/paper_scale_table.py
                 ${PROJECT_SOURCE_DIR}/docs/paper_runs/manifest.csv ${PROJECT_SOURCE_DIR}/docs/paper_runs/table.md)
set_tests_properties(paper_scale_table_current PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "ploughs \\(Dec 2023 script\\), total_force \\| wave_sweep: bed=L.n=1 \\| c_p \\[m/s\\] \\| 9\\.181 \\(\\+1\\.1\\).*exit status 0")
add_test(NAME paper_compare_refuses_wrong_rows
         COMMAND sh -c "${_check_exit}" ${GRAINDEM_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/paper/compare_runs.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/paper/wrong_rows.csv)
set_tests_properties(paper_compare_refuses_wrong_rows PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "no_such_run: no summary.csv.*0 rows of wave_sweep.csv match 'bed=Q;n=1'.*exit status 1")
