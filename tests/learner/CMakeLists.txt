# Tests for learner/ (see tests/CMakeLists.txt for hbf_test).
