# plant/java/: the Java pendulum plant, the example of a plant written in
# another language (docs/plant-java-example.md). Built only when Java and
# lcm.jar were found (plant/CMakeLists.txt); plant/java/pendulum_plant.sh
# runs it from the build tree.
#
#   hbf_java_plant.jar  hbf.plants.*: Rng, Plant, PlantDescription,
#                       PlantOutput, PlantServer (the protocol), Pendulum
#                       (the dynamics), PendulumPlant (main)
include(UseJava)
file(GLOB HBF_JAVA_PLANT_SOURCES CONFIGURE_DEPENDS
     "${CMAKE_CURRENT_SOURCE_DIR}/hbf/plants/*.java")
# Java 11 is the oldest the build accepts (cmake/HbfDependencies.cmake).
set(CMAKE_JAVA_COMPILE_FLAGS --release 11 -Xlint:all -encoding UTF-8)
add_jar(hbf_java_plant
  SOURCES ${HBF_JAVA_PLANT_SOURCES}
  INCLUDE_JARS "${LCM_JAR}" hbf_lcmtypes_jar
  OUTPUT_NAME hbf_java_plant)
