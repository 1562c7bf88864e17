# Finds hbf's dependencies as Debian 12 installs them.
#   Eigen 3.4 (libeigen3-dev), LCM 1.3.1 (liblcm-dev, liblcm-bin, liblcm-java),
#   MuJoCo 2.2.2 (libmujoco-dev), Boost.Program_options, GoogleTest, Java.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Threads REQUIRED)

# Debian's lcm.pc requires glib's development files and LCM 1.3.1 ships no
# CMake package, so the library and headers are found directly.
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)
find_library(LCM_LIBRARY lcm)
find_program(LCM_GEN_EXECUTABLE lcm-gen)
if(NOT LCM_INCLUDE_DIR OR NOT LCM_LIBRARY OR NOT LCM_GEN_EXECUTABLE)
  message(FATAL_ERROR
    "LCM not found (headers: ${LCM_INCLUDE_DIR}, library: ${LCM_LIBRARY}, "
    "lcm-gen: ${LCM_GEN_EXECUTABLE}). Install liblcm-dev and liblcm-bin, "
    "or run launch_scripts/setup.sh.")
endif()
add_library(lcm::lcm UNKNOWN IMPORTED)
set_target_properties(lcm::lcm PROPERTIES
  IMPORTED_LOCATION "${LCM_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR}")

# Java is only needed for the types jar that lcm-spy uses to decode.
find_package(Java 11 COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
