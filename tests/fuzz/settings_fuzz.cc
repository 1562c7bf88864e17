// Fuzz target settings: the INI reader (common/settings.h) with every
// configuration key of a run. Input: one mode byte, then INI text. Even
// modes parse it as an announced effective configuration, as every learner
// and the arbiter parse run_announce_t.config_text from the network
// (ParseEffectiveConfig: Settings::ParseIniText, then every key validated);
// odd modes read it as an INI file (Settings::ParseIniFile, includes and
// all) and validate it as hbf-sim does (ResolveRunConfig).
//
// Checked: bad input ends in ConfigError (std::invalid_argument) or
// std::runtime_error, never another exception or a crash.
#include <stdexcept>
#include <string>

#include "common/settings.h"
#include "run/run_config.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > (1 << 16)) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    if (data[0] % 2 == 0) {
      hbf::ParseEffectiveConfig(text);
    } else {
      const std::string path = hbf::fuzz::InputFile(data + 1, size - 1, ".ini");
      hbf::Settings settings = hbf::MakeRunSettings();
      settings.ParseIniFile(path);
      hbf::ResolveRunConfig(&settings);
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
