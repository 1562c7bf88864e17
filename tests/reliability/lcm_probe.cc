// hbf-test-lcm-probe: a test tool that counts the LCM messages it hears.
//
//   hbf-test-lcm-probe URL SECONDS CHANNEL_REGEX
//
// Listens on URL for SECONDS, or until SIGINT/SIGTERM, and prints
// "received N" (messages on channels matching CHANNEL_REGEX). Used to check
// where a run's traffic reaches.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/clock.h"
#include "common/lcm_bus.h"
#include "common/signals.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s URL SECONDS CHANNEL_REGEX\n", argv[0]);
    return 2;
  }
  hbf::InstallStopHandlers();
  hbf::LcmBus bus(argv[1]);
  long received = 0;
  bus.SubscribeRaw(argv[3], [&](const lcm::ReceiveBuffer&, const std::string&) {
    received++;
  });
  const int64_t until =
      hbf::MonotonicMicros() + static_cast<int64_t>(std::atof(argv[2]) * 1e6);
  std::printf("listening\n");
  std::fflush(stdout);
  while (hbf::MonotonicMicros() < until && !hbf::StopRequested()) {
    bus.HandleTimeout(50);
  }
  bus.HandlePending();
  std::printf("received %ld\n", received);
  return 0;
}
