# The Python tools (python/): the LCM log reader and hbf-plot, each on a
# real short run, so in a private network namespace. Debian's python3 (its
# python3-matplotlib and python3-numpy).
find_program(HBF_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach(test hbf_log_test hbf_plot_test)
  add_test(NAME python_${test}
           COMMAND "${HBF_NETNS_WRAPPER}" "${HBF_PYTHON3}" -m unittest -v
                   ${test}
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
  set_tests_properties(python_${test} PROPERTIES
                       TIMEOUT 120 LABELS "python;netns"
                       ENVIRONMENT "HBF_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()
