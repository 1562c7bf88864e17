# Benchmarks: executables that print figures; never timed tests.
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(learner)
add_subdirectory(arbiter)
add_subdirectory(whole)
