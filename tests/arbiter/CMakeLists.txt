# Tests for arbiter/ (see tests/CMakeLists.txt for hbf_test).
hbf_test(primitives_test SOURCES primitives_test.cc LIBS hbf_arbiter)
hbf_test(strategy_config_test SOURCES strategy_config_test.cc LIBS hbf_arbiter)
hbf_test(strategy_test SOURCES strategy_test.cc LIBS hbf_arbiter)
hbf_test(offline_replay_test SOURCES offline_replay_test.cc
         LIBS hbf_arbiter_offline)
# The test runs the real executable.
add_dependencies(offline_replay_test hbf-arbiter-offline)
