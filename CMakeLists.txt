cmake_minimum_required(VERSION 3.22)
project(hbf VERSION 0.1.0 LANGUAGES CXX)

# hbf: a distributed, history-based continuous action ensemble over LCM.
# See docs/architecture.md for the process layout.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Vector width: Release builds tune for the building machine by default
# (the DDPG update is the hot path, see docs/learner.md "Performance"). Turn it off
# for binaries that must run on other CPUs.
option(HBF_NATIVE "Compile with -march=native" ON)

# Fuzzing (tests/fuzz/, docs/security.md): with clang, every library is
# built with coverage for libFuzzer and with AddressSanitizer and
# UndefinedBehaviorSanitizer, and tests/fuzz adds the fuzz_<target>
# binaries. tests/fuzz/fuzz.sh configures such a build of its own.
option(HBF_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(HBF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HBF_FUZZ=ON needs clang (CXX=clang++), not "
            "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                    -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
                    -Wformat=2)
if(HBF_NATIVE)
  add_compile_options(-march=native)
endif()

# Eigen's matrix product packs its operands into blocks that it places on
# the stack up to EIGEN_STACK_ALLOCATION_LIMIT bytes and on the heap above.
# The 400x300 layers need blocks of a few hundred KiB, so the limit is raised
# to keep every DDPG update free of heap allocation (tests/learner checks
# it). Global: every translation unit instantiating Eigen must agree (ODR).
add_compile_definitions(EIGEN_STACK_ALLOCATION_LIMIT=4194304)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HbfDependencies)
include(LcmTypes)
include(HbfLayers)

# Every header is included relative to the source root: "learner/ddpg.h".
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(lcmtypes)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(learner)
add_subdirectory(arbiter)
add_subdirectory(run)
add_subdirectory(plant)
add_subdirectory(monitor)
hbf_check_layers()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
