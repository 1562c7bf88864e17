# Benchmarks for common/ (executables that print figures).
add_executable(bench_auth bench_auth.cc)
target_link_libraries(bench_auth PRIVATE hbf_bus)
add_executable(bench_wakeup bench_wakeup.cc)
target_link_libraries(bench_wakeup PRIVATE hbf_base Threads::Threads)
add_executable(bench_fanout bench_fanout.cc)
target_link_libraries(bench_fanout PRIVATE hbf_bus)
add_executable(bench_cpu_gaps bench_cpu_gaps.cc)
target_link_libraries(bench_cpu_gaps PRIVATE hbf_base Threads::Threads)
