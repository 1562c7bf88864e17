# The experiment tools (experiments/, Python 3 from Debian): unit tests of
# the statistics and the grouping rule, and the runner for real (resume
# after a kill, pre-learned members), which starts processes and so runs
# in a private network namespace.
find_program(HBF_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HBF_PYTHON3)
  find_program(HBF_PYTHON3 NAMES python3 REQUIRED)
endif()
set(HBF_EXP_TEST_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_test(NAME experiments_stats
         COMMAND "${HBF_PYTHON3}" -m unittest -v stats_test
         WORKING_DIRECTORY "${HBF_EXP_TEST_DIR}")
add_test(NAME experiments_grouping
         COMMAND "${HBF_PYTHON3}" -m unittest -v grouping_test
         WORKING_DIRECTORY "${HBF_EXP_TEST_DIR}")
add_test(NAME experiments_runner
         COMMAND "${HBF_NETNS_WRAPPER}" "${HBF_PYTHON3}" -m unittest -v runner_test
         WORKING_DIRECTORY "${HBF_EXP_TEST_DIR}")
set_tests_properties(experiments_stats experiments_grouping PROPERTIES
                     TIMEOUT 60 LABELS experiments)
set_tests_properties(experiments_runner PROPERTIES
                     TIMEOUT 300 LABELS "experiments;netns"
                     ENVIRONMENT "HBF_BUILD_DIR=${PROJECT_BINARY_DIR}")
