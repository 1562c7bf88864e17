# Tests for sim/ (see tests/CMakeLists.txt for hbf_test).
