# Google Benchmark programs (built when find_package(benchmark) succeeds).
add_executable(bench_transcriptions bench_transcriptions.cc)
target_link_libraries(bench_transcriptions PRIVATE nmpc_sim benchmark::benchmark)
