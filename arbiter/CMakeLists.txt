# arbiter/: see docs/architecture.md and docs/strategies.md.

# The history-based ensemble strategies (no I/O, no LCM).
add_library(hbf_arbiter STATIC
  primitives.cc
  strategy.cc
  strategy_config.cc)
target_link_libraries(hbf_arbiter PUBLIC hbf_common Eigen3::Eigen)

# Offline re-arbitration over recorded proposals (CSV or LCM log).
add_library(hbf_arbiter_offline STATIC
  offline_replay.cc)
target_link_libraries(hbf_arbiter_offline
  PUBLIC hbf_arbiter hbf_lcmtypes Boost::program_options)

add_executable(hbf-arbiter-offline offline_main.cc)
target_link_libraries(hbf-arbiter-offline PRIVATE hbf_arbiter_offline)
