# Benchmarks for sim (executables that print figures).
