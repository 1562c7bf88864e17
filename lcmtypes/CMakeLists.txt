# The wire protocol, one struct per file (file name == struct name), package
# hbf. See docs/protocol.md.
file(GLOB HBF_LCM_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.lcm")
add_lcm_types(hbf_lcmtypes PACKAGE hbf FILES ${HBF_LCM_FILES})
