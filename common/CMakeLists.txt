# hbf_common: what every process shares (random numbers, the LCM layer,
# configuration, files).
add_library(hbf_common INTERFACE)
target_link_libraries(hbf_common INTERFACE Eigen3::Eigen)
