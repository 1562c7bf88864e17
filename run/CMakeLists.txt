# run/: the protocol layer between common/ and the processes
# (docs/architecture.md, "Layers and libraries").
#
#   hbf_experiment   the episode loop and the results files shared by hbf-sim
#                    and hbf-train-single; a real-time run's measurements.
#                    No LCM.
#   hbf_run_config   the run configuration: every key, resolution, the
#                    effective config. No LCM.
#   hbf_protocol     the rules of a run as pure state machines (clock passed
#                    in, messages in and out, no bus): the sim's step exchange
#                    and start gate, the real-time tick schedule and its
#                    wake-ups after the machine's memory monitor, the
#                    arbiter's proposal gathering, the
#                    learner's step rules, the plant session, silence and
#                    timers, outcomes.
#   hbf_joined_run   reading a run announcement (JoinedRun, MakeRunStrategy),
#                    for the online processes and the offline replay. No bus.
#   hbf_run          joining a run over the bus (RunWatcher).
#   hbf_resume       whole-run checkpoint sets (docs/resume.md): their files,
#                    manifests and the shared transition record, and the
#                    sim's checkpoint round. No bus.

add_library(hbf_experiment STATIC episode_loop.cc latency_record.cc
            realtime_report.cc results_files.cc run_folder.cc run_report.cc)
target_link_libraries(hbf_experiment PUBLIC hbf_envs hbf_base)

add_library(hbf_run_config STATIC member_resources.cc run_config.cc)
target_link_libraries(hbf_run_config PUBLIC hbf_base hbf_learner hbf_arbiter
                      hbf_envs)

add_library(hbf_protocol STATIC
  learner_steps.cc
  member_absence.cc
  member_claim.cc
  monitor_wakeup.cc
  plant_session.cc
  proposal_gathering.cc
  proposal_slots.cc
  publish_watch.cc
  sim_contact.cc
  skipped_ticks.cc
  start_gate.cc
  step_exchange.cc
  tick_schedule.cc)
target_link_libraries(hbf_protocol PUBLIC hbf_base hbf_arbiter hbf_lcmtypes)

add_library(hbf_joined_run STATIC joined_run.cc)
target_link_libraries(hbf_joined_run PUBLIC hbf_run_config hbf_arbiter
                      hbf_lcmtypes)

add_library(hbf_resume STATIC arbiter_checkpoint.cc checkpoint_round.cc
            resume_set.cc sim_checkpoint.cc transition_record.cc)
target_link_libraries(hbf_resume PUBLIC hbf_experiment hbf_learner hbf_base
                      hbf_lcmtypes)

add_library(hbf_run STATIC run_watcher.cc)
target_link_libraries(hbf_run PUBLIC hbf_protocol hbf_joined_run
                      hbf_run_config hbf_bus hbf_lcmtypes)
