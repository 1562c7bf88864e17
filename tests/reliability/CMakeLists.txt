# Reliability, distribution and security (issue 8): faults injected into real
# runs (killed processes, packet loss, disorder, foreign traffic, bad input,
# divergence, a full disk), runs over several test hosts, each test in its
# own network namespace. They need every process binary and the two test
# tools below.
add_executable(hbf-test-lcm-probe lcm_probe.cc)
target_link_libraries(hbf-test-lcm-probe PRIVATE hbf_bus)
add_executable(hbf-test-reorder-relay reorder_relay.cc)
target_link_libraries(hbf-test-reorder-relay PRIVATE hbf_bus)
set(HBF_RELIABILITY_DEPS hbf-sim hbf-arbiter hbf-learner hbf-arbiter-offline
    hbf-openloop hbf-train-single hbf-logger hbf-checkpoint hbf-keygen
    hbf-plant hbf-test-lcm-probe hbf-test-reorder-relay)

foreach(test multi_host_test learner_fault_test peer_loss_test
             packet_loss_test foreign_traffic_test bad_input_more_test
             ctrl_c_test frozen_test logger_test no_members_test
             full_disk_test bad_config_test network_fault_test
             forged_lengths_test auth_traffic_test)
  hbf_test(${test} LIBS hbf_bus hbf_lcmtypes NETNS TIMEOUT 240
           LABELS reliability)
  add_dependencies(${test} ${HBF_RELIABILITY_DEPS})
endforeach()

# Builds a NaN checkpoint in-process, so it links the learner and the config.
hbf_test(divergence_test LIBS hbf_run_config hbf_learner hbf_envs NETNS
         TIMEOUT 240 LABELS reliability)
add_dependencies(divergence_test ${HBF_RELIABILITY_DEPS})
