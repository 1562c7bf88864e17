# Tests mirror the source tree: tests/<component>/<file>_test.cc tests
# <component>/<file>.cc. Each test is one line through hbf_test().
include(GoogleTest)
find_package(GTest REQUIRED)

# hbf_test(<name> SOURCES <files> LIBS <libs> [LABELS <labels>] [TIMEOUT <s>]
#          [NETNS] [SERIAL] [TIMING])
# Builds one gtest executable and registers every test in it with ctest.
# NETNS runs each test (and the discovery) inside a private network namespace
# (tests/tools/run_in_netns.sh): use it for every test that opens udpm
# sockets or starts processes. SERIAL runs each test alone (RUN_SERIAL): a
# real-time run whose figures must not share the machine with other tests.
# TIMING marks a test that depends on wall-clock timing or an idle machine:
# the label `timing`, which launch_scripts/test.sh runs after all others,
# one at a time; and a resource lock, so that a plain `ctest -j` never runs
# two of them together either.
set(HBF_NETNS_WRAPPER "${CMAKE_CURRENT_SOURCE_DIR}/tools/run_in_netns.sh")
function(hbf_test name)
  cmake_parse_arguments(ARG "NETNS;SERIAL;TIMING" "TIMEOUT" "SOURCES;LIBS;LABELS"
                        ${ARGN})
  if(NOT ARG_SOURCES)
    set(ARG_SOURCES "${name}.cc")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  if(ARG_NETNS)
    set_target_properties(${name} PROPERTIES
      CROSSCOMPILING_EMULATOR "${HBF_NETNS_WRAPPER}")
    list(APPEND ARG_LABELS netns)
  endif()
  target_compile_definitions(${name} PRIVATE
    HBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HBF_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)
  endif()
  set(timing_properties "")
  if(ARG_TIMING)
    list(APPEND ARG_LABELS timing)
    set(timing_properties RESOURCE_LOCK timing)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    PROPERTIES TIMEOUT ${ARG_TIMEOUT}
               RUN_SERIAL ${serial} ${timing_properties}
    DISCOVERY_TIMEOUT 60)
  # The labels, set by a script that ctest reads after the discovered tests
  # (${name}_TESTS): CMake 3.25's gtest_discover_tests passes a list
  # property through as separate words, so that every label after the first
  # became a property of its own and `ctest -L` missed them.
  set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_script}"
       "if(${name}_TESTS)\n"
       "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
endfunction()

# Every process a whole-run test may start (tests/integration, tests/plant,
# ...): those tests depend on them all. The Java plant is built only where
# Java was found (plant/CMakeLists.txt).
set(HBF_PROCESS_TARGETS hbf-sim hbf-arbiter hbf-learner hbf-arbiter-offline
    hbf-openloop hbf-train-single hbf-logger hbf-checkpoint hbf-plant
    hbf-test-lcm-probe)
if(TARGET hbf_java_plant)
  list(APPEND HBF_PROCESS_TARGETS hbf_java_plant)
endif()

add_subdirectory(common)
add_subdirectory(lcmtypes)
add_subdirectory(sim)
add_subdirectory(learner)
add_subdirectory(arbiter)
add_subdirectory(run)
add_subdirectory(plant)
add_subdirectory(monitor)
add_subdirectory(python)
add_subdirectory(integration)
add_subdirectory(reliability)
add_subdirectory(benchmark)
add_subdirectory(experiments)
add_subdirectory(fuzz)

# Every C++ file is clang-formatted (Google style, docs/style.md).
add_test(NAME clang_format_check
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_format.sh"
                 "${PROJECT_SOURCE_DIR}")

# lcm-spy (launch_scripts/spy.sh) under Xvfb decodes hbf's channels.
add_test(NAME lcm_spy_under_xvfb
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/tools/run_in_netns.sh"
                 "${CMAKE_CURRENT_SOURCE_DIR}/tools/spy_test.sh"
                 "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}")
set_tests_properties(lcm_spy_under_xvfb PROPERTIES TIMEOUT 240 LABELS "netns")

# Every launch script's --help, a missing option value, and the command
# lines of bench_decide, bench_member_updates, hbf-top, hbf-keygen,
# hbf-inspect-actor and hbf-plot; replay.sh --key-file's refusal of an
# unsigned log.
add_test(NAME cli_help
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_help_test.sh"
                 "${PROJECT_SOURCE_DIR}" $<TARGET_FILE:bench_decide>
                 $<TARGET_FILE:bench_member_updates> $<TARGET_FILE:hbf-top>
                 $<TARGET_FILE:hbf-keygen> $<TARGET_FILE:hbf-arbiter-offline>
                 $<TARGET_FILE:hbf-inspect-actor>)
set_tests_properties(cli_help PROPERTIES TIMEOUT 120)

# No link to a missing file, no citation of files the repository lacks.
find_program(HBF_PYTHON3 NAMES python3 REQUIRED)
add_test(NAME doc_links_and_citations
         COMMAND "${HBF_PYTHON3}"
                 "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_doc_links.py"
                 "${PROJECT_SOURCE_DIR}")

# Every port a test's runs lock is that test file's own (run_local.sh's port
# locks are shared by the host's network namespaces).
add_test(NAME test_ports_check
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_test_ports.py"
                 "${PROJECT_SOURCE_DIR}")

# The include side of the layers (docs/architecture.md); the link side is
# checked at configure time (cmake/HbfLayers.cmake).
add_test(NAME layers_check
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py"
                 "${PROJECT_SOURCE_DIR}")
