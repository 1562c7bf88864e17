# learner/: one DDPG learner (docs/learner.md).

# EIGEN_STACK_ALLOCATION_LIMIT is raised for the whole project (root
# CMakeLists.txt) so that DDPG updates never allocate.

add_library(hbf_learner STATIC
  acting_policy.cc
  actor_saturation.cc
  action_scaling.cc
  activation.cc
  adam.cc
  background_trainer.cc
  checkpoint.cc
  checkpoint_files.cc
  ddpg.cc
  ddpg_agent.cc
  ddpg_config.cc
  dense_layer.cc
  exploration_noise.cc
  gemm.cc
  memory_estimate.cc
  network.cc
  replay_memory.cc)
target_link_libraries(hbf_learner PUBLIC hbf_base Eigen3::Eigen)
# GCC 12 warns falsely inside its own AVX-512 intrinsics as Eigen uses them.
target_compile_options(hbf_learner PRIVATE -Wno-maybe-uninitialized)
# Lets the fused Adam loop use vector sqrt (errno is never read).
set_source_files_properties(adam.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# The single-agent trainer: library code (testable) and a thin main.
add_library(hbf_single_trainer STATIC single_trainer.cc)
target_link_libraries(hbf_single_trainer PUBLIC hbf_learner hbf_experiment hbf_resume
                      hbf_envs)
add_executable(hbf-train-single train_single_main.cc)
target_link_libraries(hbf-train-single PRIVATE hbf_single_trainer
                      Boost::program_options)

# hbf-inspect-actor: whether a learner's actor can still learn (library +
# thin main; it reads run folders, so it sits above the run config).
add_library(hbf_actor_inspection STATIC actor_inspection.cc)
target_link_libraries(hbf_actor_inspection PUBLIC hbf_learner hbf_run_config
                      hbf_envs)
add_executable(hbf-inspect-actor inspect_actor_main.cc)
target_link_libraries(hbf-inspect-actor PRIVATE hbf_actor_inspection
                      Boost::program_options)

# The hbf-learner process: one member over LCM (library + thin main).
add_library(hbf_learner_process STATIC learner_process.cc)
target_link_libraries(hbf_learner_process PUBLIC hbf_run hbf_resume hbf_learner
                      hbf_lcmtypes)
add_executable(hbf-learner learner_main.cc)
target_link_libraries(hbf-learner PRIVATE hbf_learner_process
                      Boost::program_options)
