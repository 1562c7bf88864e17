# Tests for plant/ (docs/plants.md; see tests/CMakeLists.txt for hbf_test): plant processes
# over real LCM, each test in its own network namespace. The tests of the
# Java plant (plant/java/) are skipped, saying why, where the build found no
# Java (plant/CMakeLists.txt).
if(TARGET hbf_java_plant)
  set(HBF_HAVE_JAVA_PLANT 1)
else()
  set(HBF_HAVE_JAVA_PLANT 0)
  message(STATUS "tests/plant: the Java plant is not built; its tests are "
          "skipped")
endif()

# The plant protocol as the Java and the C++ plant speak it (lockstep and
# real time), and hbf-openloop --env external against both: the same
# trajectories as the built-in pendulum.
hbf_test(java_pendulum_plant_test LIBS hbf_bus hbf_lcmtypes hbf_envs NETNS
         TIMEOUT 180
         LABELS "integration;plant")
target_compile_definitions(java_pendulum_plant_test PRIVATE
  HBF_HAVE_JAVA_PLANT=${HBF_HAVE_JAVA_PLANT})
add_dependencies(java_pendulum_plant_test ${HBF_PROCESS_TARGETS})

# Whole runs against the Java plant: the reduced ensemble learns (lockstep);
# a short real-time run completes with its figures (TIMING).
hbf_test(java_pendulum_run_test LIBS hbf_bus NETNS TIMEOUT 1200
         LABELS "integration;plant;learning")
target_compile_definitions(java_pendulum_run_test PRIVATE
  HBF_HAVE_JAVA_PLANT=${HBF_HAVE_JAVA_PLANT})
add_dependencies(java_pendulum_run_test ${HBF_PROCESS_TARGETS})
hbf_test(java_pendulum_realtime_test LIBS hbf_bus NETNS TIMING TIMEOUT 300
         LABELS "integration;plant;realtime")
target_compile_definitions(java_pendulum_realtime_test PRIVATE
  HBF_HAVE_JAVA_PLANT=${HBF_HAVE_JAVA_PLANT})
add_dependencies(java_pendulum_realtime_test ${HBF_PROCESS_TARGETS})

# hbf-plant against the environments inside hbf-sim, and bad plants (a
# plant that misbehaves on purpose).
add_executable(misbehaving_plant misbehaving_plant_main.cc)
target_link_libraries(misbehaving_plant PRIVATE hbf_plant)

hbf_test(plant_run_test NETNS TIMEOUT 600)
add_dependencies(plant_run_test ${HBF_PROCESS_TARGETS} misbehaving_plant)
