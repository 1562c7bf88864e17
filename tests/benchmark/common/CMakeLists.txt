# Benchmarks for common/ (executables that print figures).
add_executable(bench_auth bench_auth.cc)
target_link_libraries(bench_auth PRIVATE hbf_bus)
