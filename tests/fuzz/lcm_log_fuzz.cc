// Fuzz target lcm_log: hbf-arbiter-offline's log mode (ReplayLcmLog(),
// arbiter/offline_replay.h) over an LCM log file: the event reader
// (arbiter/lcm_log_events.h), the bounded decoding of every event, the
// announcement and its effective configuration, the proposals' admission.
//
// Checked: bad input ends in std::runtime_error or std::invalid_argument
// (what hbf-arbiter-offline turns into exit code 2 with the message).
#include <sstream>
#include <stdexcept>
#include <string>

#include "arbiter/offline_replay.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 18)) return 0;
  hbf::OfflineReplayOptions options;
  options.input = hbf::fuzz::InputFile(data, size, ".lcmlog");
  options.compare = size > 0 && data[size - 1] % 2 == 1;
  std::ostringstream out, err;
  try {
    hbf::ReplayLcmLog(options, out, err);
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
