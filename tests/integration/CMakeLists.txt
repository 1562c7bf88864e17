# Tests for integration/ (see tests/CMakeLists.txt for hbf_test).
