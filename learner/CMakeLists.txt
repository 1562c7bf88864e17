# learner/: one DDPG learner (docs/learner.md).

# Eigen's matrix product packs its operands into blocks that it places on
# the stack up to EIGEN_STACK_ALLOCATION_LIMIT bytes and on the heap above.
# The 400x300 layers need blocks of a few hundred KiB, so the limit is raised
# to keep every update free of heap allocation (tests/learner checks it).
# PUBLIC: every translation unit that instantiates the products must agree.
set(HBF_EIGEN_STACK_LIMIT 4194304)

add_library(hbf_learner STATIC
  activation.cc
  adam.cc
  checkpoint.cc
  ddpg.cc
  ddpg_agent.cc
  ddpg_config.cc
  dense_layer.cc
  exploration_noise.cc
  network.cc
  replay_memory.cc)
target_link_libraries(hbf_learner PUBLIC hbf_common Eigen3::Eigen)
# GCC 12 warns falsely inside its own AVX-512 intrinsics as Eigen uses them.
target_compile_options(hbf_learner PRIVATE -Wno-maybe-uninitialized)
# Lets the fused Adam loop use vector sqrt (errno is never read).
set_source_files_properties(adam.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_compile_definitions(hbf_learner PUBLIC
  EIGEN_STACK_ALLOCATION_LIMIT=${HBF_EIGEN_STACK_LIMIT})

# The single-agent trainer: library code (testable) and a thin main.
add_library(hbf_single_trainer STATIC single_trainer.cc)
target_link_libraries(hbf_single_trainer PUBLIC hbf_learner hbf_envs)
add_executable(hbf-train-single train_single_main.cc)
target_link_libraries(hbf-train-single PRIVATE hbf_single_trainer
                      Boost::program_options)

# The hbf-learner process: one member over LCM (library + thin main).
add_library(hbf_learner_process STATIC learner_process.cc)
target_link_libraries(hbf_learner_process PUBLIC hbf_run_config hbf_learner
                      hbf_lcmtypes)
add_executable(hbf-learner learner_main.cc)
target_link_libraries(hbf-learner PRIVATE hbf_learner_process
                      Boost::program_options)
