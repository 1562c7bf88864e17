# hbf-top (monitor/): its state and screen without sockets, and the program
# itself under tmux against a real run (in a private network namespace).
hbf_test(monitor_state_test LIBS hbf_monitor)
hbf_test(screen_test LIBS hbf_monitor)
hbf_test(top_tmux_test LIBS hbf_bus NETNS TIMEOUT 240 LABELS integration)
add_dependencies(top_tmux_test hbf-top hbf-sim hbf-arbiter hbf-learner
                 hbf-logger)
