find_package(benchmark REQUIRED)

add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE graindem::graindem benchmark::benchmark)

add_executable(bench_run bench_run.cpp)
target_link_libraries(bench_run PRIVATE graindem::graindem)
