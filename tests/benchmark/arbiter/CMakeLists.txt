# Benchmarks for arbiter (executables that print figures).
add_executable(bench_decide bench_decide.cc)
target_link_libraries(bench_decide PRIVATE hbf_arbiter)
