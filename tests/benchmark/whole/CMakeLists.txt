# Benchmarks for whole (executables that print figures).
