# Tests for plant/: plants as processes (docs/plants.md).

# A plant that misbehaves on purpose, for plant_run_test.
add_executable(misbehaving_plant misbehaving_plant_main.cc)
target_link_libraries(misbehaving_plant PRIVATE hbf_plant)

hbf_test(plant_run_test NETNS TIMEOUT 600)
add_dependencies(plant_run_test hbf-sim hbf-arbiter hbf-learner hbf-plant
                 misbehaving_plant)
