find_package(benchmark REQUIRED)
add_executable(bench_padding bench_padding.cpp)
target_link_libraries(bench_padding PRIVATE demix benchmark::benchmark)
add_executable(bench_dem_step bench_dem_step.cpp)
target_link_libraries(bench_dem_step PRIVATE demix benchmark::benchmark)
add_executable(bench_fem_step bench_fem_step.cpp)
target_link_libraries(bench_fem_step PRIVATE demix benchmark::benchmark)
add_executable(bench_bond_step bench_bond_step.cpp)
target_link_libraries(bench_bond_step PRIVATE demix benchmark::benchmark)
add_executable(bench_real_step bench_real_step.cpp)
target_link_libraries(bench_real_step PRIVATE demix benchmark::benchmark)
add_executable(bench_link_layout bench_link_layout.cpp)
target_link_libraries(bench_link_layout PRIVATE demix benchmark::benchmark)
# sqrt in one instruction, as in the library, and divisions that may run on
# every lane (no trap is ever enabled): what lets the SIMD kernel vectorise;
# no FMA contraction in its AVX-512 clone, as in the library's link law.
target_compile_options(bench_link_layout PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
# The real loop spread over processes (mpirun -np N): each process's step parts and the halo's share.
add_executable(bench_spread_step bench_spread_step.cpp)
target_link_libraries(bench_spread_step PRIVATE demix)
