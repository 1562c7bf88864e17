# common/: what every part of hbf shares, in two libraries so that the build
# itself keeps LCM out of the algorithms (docs/architecture.md):
#   hbf_base  files, CSV, settings, signals and the stop rules on them,
#             thread priorities, huge pages, sequence counting, LCM URL
#             checks, the bounded check of encoded messages (wire_check),
#             run key files and when a run needs one
#             (key_file, run_key_policy); header-only random numbers, clocks and
#             checks. No LCM.
#   hbf_bus   LcmBus, its kernel-side channel filter, its own receive socket
#             for the control path (direct_receiver) and the authentication
#             trailer of its messages (message_auth). Links LCM and
#             libsodium.
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                OUTPUT_VARIABLE HBF_GIT_REVISION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HBF_GIT_REVISION)
  set(HBF_GIT_REVISION "unknown")
endif()
configure_file(version.h.in "${PROJECT_BINARY_DIR}/generated/common/version.h")

add_library(hbf_base STATIC
  boundary_stop.cc
  command_line.cc
  config_key.cc
  files.cc
  huge_pages.cc
  memory_monitor.cc
  key_file.cc
  lcm_url.cc
  number_parse.cc
  positional_command_line.cc
  run_key_policy.cc
  sequence_tracker.cc
  settings.cc
  signals.cc
  thread_priority.cc
  wire_check.cc)
target_include_directories(hbf_base PUBLIC "${PROJECT_BINARY_DIR}/generated")
target_link_libraries(hbf_base PUBLIC Eigen3::Eigen Boost::program_options
                      Threads::Threads)

add_library(hbf_bus STATIC
  channel_filter.cc
  direct_receiver.cc
  bus_params.cc
  lcm_bus.cc
  message_auth.cc)
# The bus checks every message against its generated wire layout
# (hbf/wire_rules.hpp of hbf_lcmtypes) before it decodes it.
target_link_libraries(hbf_bus PUBLIC hbf_base hbf_lcmtypes lcm::lcm
                      PkgConfig::SODIUM)

# hbf-logger: records every channel without LCM 1.3.1's silent queue drops.
add_executable(hbf-logger logger_main.cc)
target_link_libraries(hbf-logger PRIVATE hbf_bus)

# hbf-checkpoint: asks the learners of a running run to checkpoint.
add_executable(hbf-checkpoint checkpoint_request_main.cc)
target_link_libraries(hbf-checkpoint PRIVATE hbf_bus hbf_lcmtypes)

# hbf-keygen: writes a random run key file (docs/security.md).
add_executable(hbf-keygen keygen_main.cc)
target_link_libraries(hbf-keygen PRIVATE hbf_base PkgConfig::SODIUM)
