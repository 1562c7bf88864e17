# hbf_common: what every process shares (random numbers, the LCM layer,
# settings, files, signals).
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                OUTPUT_VARIABLE HBF_GIT_REVISION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HBF_GIT_REVISION)
  set(HBF_GIT_REVISION "unknown")
endif()
configure_file(version.h.in "${PROJECT_BINARY_DIR}/generated/common/version.h")

add_library(hbf_common STATIC
  channel_filter.cc
  files.cc
  lcm_bus.cc
  settings.cc
  signals.cc)
target_include_directories(hbf_common PUBLIC "${PROJECT_BINARY_DIR}/generated")
target_link_libraries(hbf_common PUBLIC Eigen3::Eigen lcm::lcm
                      Boost::program_options Threads::Threads)

# The run configuration ties the components' settings together; it links
# the component libraries, so it is a library of its own.
add_library(hbf_run_config STATIC run_config.cc run_watcher.cc)
target_link_libraries(hbf_run_config PUBLIC hbf_common hbf_learner hbf_arbiter
                      hbf_envs hbf_lcmtypes)

# hbf-logger: records every channel without LCM 1.3.1's silent queue drops.
add_executable(hbf-logger logger_main.cc)
target_link_libraries(hbf-logger PRIVATE hbf_common)

# hbf-checkpoint: asks the learners of a running run to checkpoint.
add_executable(hbf-checkpoint checkpoint_request_main.cc)
target_link_libraries(hbf-checkpoint PRIVATE hbf_common hbf_lcmtypes)
