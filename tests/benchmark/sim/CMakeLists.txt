# Benchmarks for sim (executables that print figures).
add_executable(bench_envs bench_envs.cc)
target_link_libraries(bench_envs PRIVATE hbf_envs)
