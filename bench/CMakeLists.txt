find_package(benchmark REQUIRED)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE graindem::native benchmark::benchmark)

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
