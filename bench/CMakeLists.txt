find_package(benchmark REQUIRED)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE graindem::native benchmark::benchmark)

# One step of the benchmark run, phase by phase (Google Benchmark), on the
# committed bed, unpacked into the build folder.
find_program(GRAINDEM_XZ xz REQUIRED)
set(bench_bed ${CMAKE_CURRENT_BINARY_DIR}/paper_bed_28973.dump)
add_custom_command(OUTPUT ${bench_bed}
  COMMAND ${GRAINDEM_XZ} -dc ${CMAKE_CURRENT_SOURCE_DIR}/beds/paper_bed_28973.dump.xz > ${bench_bed}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/beds/paper_bed_28973.dump.xz
  COMMENT "unpacking the benchmark bed")
add_custom_target(bench_bed DEPENDS ${bench_bed})
add_executable(bench_phases bench_phases.cpp)
target_link_libraries(bench_phases PRIVATE graindem::native benchmark::benchmark)
target_compile_definitions(bench_phases PRIVATE GRAINDEM_BENCH_BED_FILE="${bench_bed}")
add_dependencies(bench_phases bench_bed)

# The benchmarks measure what graindem does on this machine: compiled for its
# own instruction set.
add_executable(bench_run bench_run.cpp)
target_link_libraries(bench_run PRIVATE graindem::native)

add_executable(dump_to_data dump_to_data.cpp)
target_link_libraries(dump_to_data PRIVATE graindem::graindem)

# Long-run soak: particle count, NaN, memory and resume over a million steps.
add_executable(soak_run soak_run.cpp)
target_link_libraries(soak_run PRIVATE graindem::native)

# Round-off growth and the effect of one extra rebuild on the bed (docs/mpi.md).
add_executable(order_sensitivity order_sensitivity.cpp)
target_link_libraries(order_sensitivity PRIVATE graindem::native)

# The MPI slab decomposition's whole-run throughput (mpirun -np P bench_mpi_run BED STEPS).
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_executable(bench_mpi_run bench_mpi_run.cpp)
  target_link_libraries(bench_mpi_run PRIVATE graindem::native MPI::MPI_CXX)
endif()

# The phase profile is complete and consistent (one short iteration; no timing is checked).
# (GRAINDEM_PYTHON3: the test suite's, tests/CMakeLists.txt)
if(GRAINDEM_BUILD_TESTS)
  add_test(NAME bench_phases_profile
           COMMAND sh -c "\"$0\" --benchmark_filter='BM_step_phases/1/' --benchmark_min_time=0.0001 --benchmark_format=json | \"$1\" \"$2\""
                   $<TARGET_FILE:bench_phases> ${GRAINDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_phases.py)
  set_tests_properties(bench_phases_profile PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "phase profile complete")
endif()
