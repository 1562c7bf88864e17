# Tests for sim/ (see tests/CMakeLists.txt for hbf_test).
hbf_test(rk4_test SOURCES rk4_test.cc LIBS hbf_envs)
hbf_test(observation_encoding_test SOURCES observation_encoding_test.cc
         LIBS hbf_envs)
hbf_test(pendulum_test SOURCES pendulum_test.cc LIBS hbf_envs)
hbf_test(cart_pole_test SOURCES cart_pole_test.cc LIBS hbf_envs)
hbf_test(cart_double_pole_test SOURCES cart_double_pole_test.cc LIBS hbf_envs)
hbf_test(mujoco_model_test SOURCES mujoco_model_test.cc LIBS hbf_envs)
hbf_test(half_cheetah_test SOURCES half_cheetah_test.cc LIBS hbf_envs)
hbf_test(env_factory_test SOURCES env_factory_test.cc LIBS hbf_envs)

# The open-loop tests also run the real executable.
hbf_test(openloop_test SOURCES openloop_test.cc LIBS hbf_openloop)
target_compile_definitions(openloop_test PRIVATE
  HBF_OPENLOOP_EXE="$<TARGET_FILE:hbf-openloop>")
add_dependencies(openloop_test hbf-openloop)
