# Benchmarks: executables that print figures; never timed tests.
