#pragma once

#include <string>

#include <gtest/gtest.h>

// The whole-run tests of the Java plant (plant/java/): skipped, saying why,
// where the build found no Java (HBF_HAVE_JAVA_PLANT, tests/plant/
// CMakeLists.txt).
#define REQUIRE_JAVA_PLANT()                                                \
  if (HBF_HAVE_JAVA_PLANT == 0) {                                           \
    GTEST_SKIP() << "the Java plant is not built: the build found no Java " \
                    "(see the configure output)";                           \
  }

namespace hbf::testing {

/// run_local.sh's option that starts the Java pendulum as a user starts a
/// plant of their own.
inline std::string JavaPlant() {
  return " --plant-cmd plant/java/pendulum_plant.sh";
}

}  // namespace hbf::testing
