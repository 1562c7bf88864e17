# Tests for learner/ (see tests/CMakeLists.txt for hbf_test).
hbf_test(activation_test SOURCES activation_test.cc LIBS hbf_learner)
hbf_test(dense_layer_test SOURCES dense_layer_test.cc LIBS hbf_learner)
hbf_test(gemm_test SOURCES gemm_test.cc LIBS hbf_learner)
hbf_test(adam_test SOURCES adam_test.cc LIBS hbf_learner)
hbf_test(ddpg_config_test SOURCES ddpg_config_test.cc LIBS hbf_learner)
hbf_test(replay_memory_test SOURCES replay_memory_test.cc LIBS hbf_learner)
hbf_test(exploration_noise_test SOURCES exploration_noise_test.cc
         LIBS hbf_learner)
hbf_test(ddpg_test SOURCES ddpg_test.cc LIBS hbf_learner)
hbf_test(ddpg_agent_test SOURCES ddpg_agent_test.cc LIBS hbf_learner)
hbf_test(ddpg_allocation_test SOURCES ddpg_allocation_test.cc
         LIBS hbf_learner)
hbf_test(checkpoint_test SOURCES checkpoint_test.cc LIBS hbf_learner)
hbf_test(checkpoint_files_test LIBS hbf_learner)
hbf_test(memory_estimate_test LIBS hbf_learner)
hbf_test(single_trainer_test SOURCES single_trainer_test.cc
         LIBS hbf_single_trainer LABELS learning TIMEOUT 300)
hbf_test(single_trainer_resume_test LIBS hbf_single_trainer)
target_compile_options(single_trainer_resume_test PRIVATE
                       -Wno-maybe-uninitialized)
# The learning check's budget (docs/learner.md gives the figures).
target_compile_definitions(single_trainer_test PRIVATE
  HBF_PENDULUM_STEPS=40000 HBF_PENDULUM_L1=200 HBF_PENDULUM_L2=150)
foreach(t dense_layer_test ddpg_test ddpg_agent_test ddpg_allocation_test
          checkpoint_test)
  target_compile_options(${t} PRIVATE -Wno-maybe-uninitialized)
endforeach()
hbf_test(policy_snapshot_test LIBS hbf_learner)
hbf_test(background_trainer_test LIBS hbf_learner)
target_compile_options(background_trainer_test PRIVATE -Wno-maybe-uninitialized)
hbf_test(actor_saturation_test LIBS hbf_learner)
target_compile_options(actor_saturation_test PRIVATE -Wno-maybe-uninitialized)
hbf_test(actor_inspection_test LIBS hbf_actor_inspection hbf_single_trainer)
target_compile_options(actor_inspection_test PRIVATE -Wno-maybe-uninitialized)
