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
