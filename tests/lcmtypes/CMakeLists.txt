# Tests for lcmtypes/ (see tests/CMakeLists.txt for hbf_test).
