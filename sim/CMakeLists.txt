# sim/: the environments (see docs/environments.md) and the open-loop driver.

# The half-cheetah model travels with the binaries: configure copies it into
# the build tree, and its folder is compiled in as the default location
# (EnvOptions::half_cheetah_model and $HBF_MODEL_DIR override it).
set(HBF_MODEL_DIR "${PROJECT_BINARY_DIR}/models")
configure_file(models/half_cheetah.xml "${HBF_MODEL_DIR}/half_cheetah.xml"
               COPYONLY)

add_library(hbf_envs STATIC
  action_limits.cc
  cart_double_pole.cc
  cart_pole.cc
  env_factory.cc
  half_cheetah.cc
  mujoco_model.cc
  observation_encoding.cc
  pendulum.cc
  state_input.cc)
target_link_libraries(hbf_envs PUBLIC hbf_base Eigen3::Eigen mujoco::mujoco)
target_compile_definitions(hbf_envs PRIVATE
  HBF_DEFAULT_MODEL_DIR="${HBF_MODEL_DIR}")

# The open-loop driver: library code (testable) and a thin main. It drives
# a built-in environment, or a plant process over the bus (--env external).
add_library(hbf_openloop STATIC openloop.cc)
target_link_libraries(hbf_openloop PUBLIC hbf_envs hbf_external_plant
                      Boost::program_options)
add_executable(hbf-openloop openloop_main.cc)
target_link_libraries(hbf-openloop PRIVATE hbf_openloop)

# The hbf-sim process: the experiment loop over LCM (library + thin main).
add_library(hbf_sim_process STATIC resume_point.cc run_checkpointer.cc
            sim_process.cc)
target_link_libraries(hbf_sim_process PUBLIC hbf_run hbf_resume hbf_experiment hbf_envs
                      hbf_external_plant hbf_lcmtypes)
add_executable(hbf-sim sim_main.cc)
target_link_libraries(hbf-sim PRIVATE hbf_sim_process)
