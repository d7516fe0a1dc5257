# Google Benchmark programs (built when find_package(benchmark) succeeds).
add_executable(bench_transcriptions bench_transcriptions.cc)
target_link_libraries(bench_transcriptions PRIVATE nmpc_sim benchmark::benchmark)
add_executable(bench_plant_kernels bench_plant_kernels.cc)
target_link_libraries(bench_plant_kernels PRIVATE nmpc_sim benchmark::benchmark)
add_executable(bench_equations bench_equations.cc)
target_link_libraries(bench_equations PRIVATE nmpc_sim benchmark::benchmark)
target_compile_definitions(bench_equations PRIVATE NMPC_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
