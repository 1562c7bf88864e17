# Benchmarks for learner (executables that print figures).
add_executable(bench_ddpg_update bench_ddpg_update.cc)
target_link_libraries(bench_ddpg_update PRIVATE hbf_learner Threads::Threads)
target_compile_options(bench_ddpg_update PRIVATE -Wno-maybe-uninitialized)
