# Tests for arbiter/ (see tests/CMakeLists.txt for hbf_test).
