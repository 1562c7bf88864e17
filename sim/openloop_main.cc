// hbf-openloop: drives one environment open-loop from an action file and
// prints its trajectory as CSV (see docs/environments.md).
#include <iostream>

#include "sim/openloop.h"

int main(int argc, char** argv) {
  return hbf::OpenLoopMain(argc, argv, std::cout, std::cerr);
}
