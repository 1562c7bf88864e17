# Whole-ensemble benchmarks (bench_ensemble.sh runs them; figures, not tests).
add_executable(bench_member_updates bench_member_updates.cc)
target_link_libraries(bench_member_updates PRIVATE hbf_run_config hbf_learner
                      hbf_envs)
