// Fuzz target lcm_log: hbf-arbiter-offline's log mode (ReplayLcmLog(),
// arbiter/offline_replay.h) over an LCM log file: the event reader
// (arbiter/lcm_log_events.h), the bounded decoding of every event, the
// announcement and its effective configuration, the proposals' admission.
//
// The input's last byte picks the options: bit 0 --compare, bit 1 a run key
// (a fixed one, as with --key-file: every event is verified, LogAuth).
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
  const uint8_t mode = size > 0 ? data[size - 1] : 0;
  options.compare = (mode & 1) != 0;
  if ((mode & 2) != 0) {
    hbf::RunKey key{};
    for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i);
    options.key = key;
  }
  std::ostringstream out, err;
  try {
    hbf::ReplayLcmLog(options, out, err);
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
