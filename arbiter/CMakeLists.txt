# arbiter/: see docs/architecture.md and docs/strategies.md.

# The history-based ensemble strategies (no I/O, no LCM).
add_library(hbf_arbiter STATIC
  primitives.cc
  strategy.cc
  strategy_config.cc)
target_link_libraries(hbf_arbiter PUBLIC hbf_base Eigen3::Eigen)
# No fused multiply-add contraction: |a-c|^2 sums stay symmetric, so exact
# ties are exact (ties go to the lower id) and results do not depend on
# -march (docs/strategies.md, "Ties").
target_compile_options(hbf_arbiter PRIVATE -ffp-contract=off)

# Offline re-arbitration over recorded proposals (CSV or LCM log): the
# proposals CSV reader, the decisions CSV writer, LCM-log events, the replay
# engine and the command line. It reads a logged run as the online arbiter
# joins one (hbf_joined_run, hbf_protocol), without a bus; with a run key it
# verifies each event as a bus verifies a received message (hbf_bus's
# message_auth).
add_library(hbf_arbiter_offline STATIC
  decision_csv_writer.cc
  lcm_log_events.cc
  offline_options.cc
  offline_replay.cc
  proposal_csv_reader.cc)
target_link_libraries(hbf_arbiter_offline
  PUBLIC hbf_arbiter hbf_joined_run hbf_protocol hbf_lcmtypes hbf_bus
         Boost::program_options)

add_executable(hbf-arbiter-offline offline_main.cc)
target_link_libraries(hbf-arbiter-offline PRIVATE hbf_arbiter_offline)

# The hbf-arbiter process: gathers proposals over LCM (library + thin main).
add_library(hbf_arbiter_process STATIC arbiter_process.cc)
target_link_libraries(hbf_arbiter_process PUBLIC hbf_run hbf_resume hbf_arbiter
                      hbf_lcmtypes)
add_executable(hbf-arbiter arbiter_main.cc)
target_link_libraries(hbf-arbiter PRIVATE hbf_arbiter_process)
