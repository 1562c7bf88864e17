# Benchmarks for learner (executables that print figures).
