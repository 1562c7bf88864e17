# Finds hbf's dependencies as Debian 12 installs them.
#   Eigen 3.4 (libeigen3-dev), LCM 1.3.1 (liblcm-dev, liblcm-bin, liblcm-java),
#   MuJoCo 2.2.2 (libmujoco-dev), Boost.Program_options, GoogleTest, Java,
#   libsodium 1.0.18 (libsodium-dev: the MAC of authenticated traffic).

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# MuJoCo 2.2.2: found directly. Debian's mujocoConfig.cmake requires the
# OpenGL development packages (hbf renders nothing) and names a missing
# include folder (/usr/include/libqhull_r/).
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(FATAL_ERROR "MuJoCo not found (headers: ${MUJOCO_INCLUDE_DIR}, "
    "library: ${MUJOCO_LIBRARY}). Install libmujoco-dev, or run "
    "launch_scripts/setup.sh.")
endif()
file(STRINGS "${MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h" _mj_version_line
     REGEX "#define mjVERSION_HEADER")
string(REGEX MATCH "[0-9]+" MUJOCO_VERSION_HEADER "${_mj_version_line}")
if(NOT MUJOCO_VERSION_HEADER EQUAL 222)
  message(WARNING "hbf is written and tested for MuJoCo 2.2.2; found header "
    "version ${MUJOCO_VERSION_HEADER}")
endif()
add_library(mujoco::mujoco UNKNOWN IMPORTED)
set_target_properties(mujoco::mujoco PROPERTIES
  IMPORTED_LOCATION "${MUJOCO_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}")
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

# libsodium: keyed BLAKE2b for the authentication trailer and random run
# keys (common/message_auth.h, hbf-keygen).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

# Python 3 generates the wire layouts of the message types
# (tools/lcm_wire_rules.py, cmake/LcmTypes.cmake).
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Java is only needed for the types jar that lcm-spy uses to decode.
find_package(Java 11 COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
