# monitor/: hbf-top, a live view of a run in the terminal
# (docs/architecture.md, "Layers and libraries").
#
#   hbf_monitor      what the monitor knows (MonitorState, fed with decoded
#                    messages) and the screen it draws (DrawScreen). Message
#                    structs only, no bus.
#   hbf_top_process  the terminal and the bus: RunTop(). Listens only.

add_library(hbf_monitor STATIC monitor_state.cc screen.cc)
target_link_libraries(hbf_monitor PUBLIC hbf_joined_run hbf_lcmtypes)

add_library(hbf_top_process STATIC terminal.cc top_process.cc)
target_link_libraries(hbf_top_process PUBLIC hbf_monitor hbf_bus)

add_executable(hbf-top top_main.cc)
target_link_libraries(hbf-top PRIVATE hbf_top_process)
