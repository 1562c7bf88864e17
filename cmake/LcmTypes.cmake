# add_lcm_types(<name> PACKAGE <pkg> FILES <a_t.lcm> ...)
#
# Generates C++ headers, Python modules (<build>/python/<pkg>/, for
# python/hbf_log), <pkg>/wire_rules.hpp (the wire layout of every type, for
# the bounded check before decoding: common/wire_check.h) and, when Java is
# found, Java classes plus <name>.jar, all into the build tree. Enforces the
# project's conventions at configure time:
# one struct per file, file name == struct name, every file in <pkg>.
function(add_lcm_types name)
  cmake_parse_arguments(ARG "" "PACKAGE" "FILES" ${ARGN})
  set(gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
  set(hpps)
  set(javas)
  set(pys)
  set(pypath "${PROJECT_BINARY_DIR}/python")
  foreach(f ${ARG_FILES})
    get_filename_component(abs "${f}" ABSOLUTE)
    get_filename_component(type "${f}" NAME_WE)
    file(READ "${abs}" text)
    string(REGEX MATCH "package[ \t]+([A-Za-z0-9_]+)" _ "${text}")
    if(NOT CMAKE_MATCH_1 STREQUAL ARG_PACKAGE)
      message(FATAL_ERROR "${f}: package is '${CMAKE_MATCH_1}', expected '${ARG_PACKAGE}'")
    endif()
    string(REGEX MATCHALL "struct[ \t]+([A-Za-z0-9_]+)" structs "${text}")
    list(LENGTH structs n_structs)
    if(NOT n_structs EQUAL 1)
      message(FATAL_ERROR "${f}: holds ${n_structs} structs, expected exactly one")
    endif()
    string(REGEX MATCH "struct[ \t]+([A-Za-z0-9_]+)" _ "${text}")
    if(NOT CMAKE_MATCH_1 STREQUAL type)
      message(FATAL_ERROR "${f}: struct is '${CMAKE_MATCH_1}', file name says '${type}'")
    endif()
    set(hpp "${gen}/cpp/${ARG_PACKAGE}/${type}.hpp")
    set(java "${gen}/java/${ARG_PACKAGE}/${type}.java")
    set(py "${pypath}/${ARG_PACKAGE}/${type}.py")
    add_custom_command(OUTPUT "${hpp}" "${java}" "${py}"
      COMMAND "${LCM_GEN_EXECUTABLE}" --cpp --cpp-std c++11
              --cpp-hpath "${gen}/cpp" --java --jpath "${gen}/java"
              --python --ppath "${pypath}" "${abs}"
      DEPENDS "${abs}"
      COMMENT "lcm-gen ${type}"
      VERBATIM)
    list(APPEND hpps "${hpp}")
    list(APPEND javas "${java}")
    list(APPEND pys "${py}")
  endforeach()
  # lcm-gen rewrites <pkg>/__init__.py for each file it is given, listing the
  # types it has seen; one more run over all files lists every type.
  set(py_init "${pypath}/${ARG_PACKAGE}/__init__.py")
  set(abs_files)
  foreach(f ${ARG_FILES})
    get_filename_component(abs "${f}" ABSOLUTE)
    list(APPEND abs_files "${abs}")
  endforeach()
  add_custom_command(OUTPUT "${py_init}"
    COMMAND "${LCM_GEN_EXECUTABLE}" --python --ppath "${pypath}" ${abs_files}
    DEPENDS ${abs_files} ${pys}
    COMMENT "lcm-gen --python ${ARG_PACKAGE}/__init__.py"
    VERBATIM)
  # The bounded check of every type (common/wire_check.h): the wire layouts,
  # generated from the same .lcm files (tools/lcm_wire_rules.py).
  set(rules "${gen}/cpp/${ARG_PACKAGE}/wire_rules.hpp")
  set(rules_tool "${PROJECT_SOURCE_DIR}/tools/lcm_wire_rules.py")
  add_custom_command(OUTPUT "${rules}"
    COMMAND "${Python3_EXECUTABLE}" "${rules_tool}" "${rules}" ${ARG_FILES}
    DEPENDS "${rules_tool}" ${ARG_FILES}
    COMMENT "lcm_wire_rules.py ${ARG_PACKAGE}/wire_rules.hpp"
    VERBATIM)
  add_custom_target(${name}_gen DEPENDS ${hpps} ${pys} "${py_init}" "${rules}")
  add_library(${name} INTERFACE)
  # SYSTEM: lcm-gen output is not held to our warning flags.
  target_include_directories(${name} SYSTEM INTERFACE "${gen}/cpp")
  target_link_libraries(${name} INTERFACE lcm::lcm)
  add_dependencies(${name} ${name}_gen)

  if(Java_FOUND AND LCM_JAR)
    include(UseJava)
    add_jar(${name}_jar SOURCES ${javas} INCLUDE_JARS "${LCM_JAR}"
            OUTPUT_NAME ${name})
    add_dependencies(${name} ${name}_jar)
  else()
    message(WARNING "Java or lcm.jar not found: no types jar, lcm-spy will not decode hbf types")
  endif()
endfunction()
