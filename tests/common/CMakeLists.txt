# Tests for common/ (see tests/CMakeLists.txt for hbf_test).
