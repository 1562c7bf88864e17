# Tests for plant/: plants as processes (docs/plants.md).

# A plant that misbehaves on purpose, for bad_plant_test.
add_executable(misbehaving_plant misbehaving_plant_main.cc)
target_link_libraries(misbehaving_plant PRIVATE hbf_plant)

hbf_test(bad_plant_test NETNS TIMEOUT 600)
add_dependencies(bad_plant_test hbf-sim hbf-arbiter hbf-learner hbf-plant
                 misbehaving_plant)
