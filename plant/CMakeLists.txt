# plant/: the environment as a process of its own (docs/plants.md).
#
#   hbf_plant_spec      plant spec <-> environment spec and encoding. No bus.
#   hbf_external_plant  hbf-sim's side: an Environment whose steps are
#                       commands to a plant process over the bus.
#   hbf_plant           the plant's side, for plants written in C++: a Plant
#                       (describe, seed, reset, step) served by PlantServer;
#                       EnvironmentPlant serves a built-in environment.
#   hbf-plant           a built-in environment as a plant process.
#   java/               the Java pendulum plant (hbf_java_plant.jar), when
#                       Java is found.

add_library(hbf_plant_spec STATIC plant_spec.cc)
target_link_libraries(hbf_plant_spec PUBLIC hbf_protocol hbf_envs hbf_lcmtypes)

add_library(hbf_external_plant STATIC external_plant.cc)
target_link_libraries(hbf_external_plant PUBLIC hbf_plant_spec hbf_bus)

add_library(hbf_plant STATIC environment_plant.cc plant_server.cc)
target_link_libraries(hbf_plant PUBLIC hbf_plant_spec hbf_bus hbf_envs)

add_executable(hbf-plant plant_main.cc)
target_link_libraries(hbf-plant PRIVATE hbf_plant Boost::program_options)

# The Java plant needs a JDK (javac, 11 or newer) and LCM's Java library
# (lcm.jar), as the types jar does (cmake/LcmTypes.cmake).
if(Java_FOUND AND LCM_JAR)
  add_subdirectory(java)
else()
  message(WARNING "The Java pendulum plant (plant/java/) and its tests "
          "(tests/plant/) are skipped: no Java development kit 11+ "
          "(javac; Debian: default-jdk) or no lcm.jar (Debian: "
          "liblcm-java) was found. launch_scripts/setup.sh installs both.")
endif()
