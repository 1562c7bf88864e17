# Whole-run tests: real processes over real LCM, each test in its own
# network namespace. They need every process binary built
# (HBF_PROCESS_TARGETS, tests/CMakeLists.txt).

hbf_test(whole_run_test LIBS hbf_bus NETNS TIMEOUT 900 LABELS integration)
add_dependencies(whole_run_test ${HBF_PROCESS_TARGETS})
hbf_test(bad_input_test LIBS hbf_bus NETNS TIMEOUT 120 LABELS integration)
add_dependencies(bad_input_test ${HBF_PROCESS_TARGETS})
hbf_test(learning_test LIBS hbf_bus NETNS TIMEOUT 900
         LABELS "integration;learning")
add_dependencies(learning_test ${HBF_PROCESS_TARGETS})
# A logged run with non-preset arbiter keys, re-arbitrated from its log;
# an authenticated run's log verified with its key.
hbf_test(offline_replay_run_test LIBS hbf_bus NETNS TIMEOUT 180
         LABELS integration)
add_dependencies(offline_replay_run_test ${HBF_PROCESS_TARGETS} hbf-keygen)
# Real-time runs: their figures depend on the wall clock and on a machine
# that other tests do not share (TIMING: after all others, one at a time;
# the learning test also alone under a plain ctest -j, SERIAL).
hbf_test(realtime_run_test LIBS hbf_bus NETNS TIMING TIMEOUT 300
         LABELS "integration;realtime")
add_dependencies(realtime_run_test ${HBF_PROCESS_TARGETS})
hbf_test(realtime_learning_test LIBS hbf_bus NETNS SERIAL TIMING TIMEOUT 900
         LABELS "integration;learning;realtime")
target_compile_definitions(realtime_learning_test PRIVATE
  HBF_REALTIME_SCALE="6")
add_dependencies(realtime_learning_test ${HBF_PROCESS_TARGETS})
# Whole-run checkpoints and resume (docs/resume.md): interrupted runs
# resumed bit-identical, bad resumes refused.
hbf_test(resume_test LIBS hbf_bus NETNS TIMEOUT 600 LABELS integration)
add_dependencies(resume_test ${HBF_PROCESS_TARGETS})
