# Benchmarks for arbiter (executables that print figures).
