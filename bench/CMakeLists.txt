find_package(benchmark REQUIRED)
add_executable(bench_padding bench_padding.cpp)
target_link_libraries(bench_padding PRIVATE demix benchmark::benchmark)
