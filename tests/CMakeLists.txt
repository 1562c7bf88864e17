# Tests mirror the source tree: tests/<component>/<file>_test.cc tests
# <component>/<file>.cc. Each test is one line through hbf_test().
include(GoogleTest)
find_package(GTest REQUIRED)

# hbf_test(<name> SOURCES <files> LIBS <libs> [LABELS <labels>] [TIMEOUT <s>])
# Builds one gtest executable and registers every test in it with ctest.
function(hbf_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_SOURCES)
    set(ARG_SOURCES "${name}.cc")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HBF_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(lcmtypes)
add_subdirectory(sim)
add_subdirectory(learner)
add_subdirectory(arbiter)
add_subdirectory(integration)
add_subdirectory(benchmark)
