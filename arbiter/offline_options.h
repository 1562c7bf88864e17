#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "arbiter/offline_replay.h"

namespace hbf {

/// The command line of hbf-arbiter-offline (docs/strategies.md, "Offline
/// mode").
struct OfflineToolOptions {
  bool help = false;
  bool count_channels = false;  // log mode: count the events per channel
  std::string format;    // "csv" or "lcmlog"; from the extension if not given
  std::string key_file;  // --key-file: the run key, read into replay.key
  OfflineReplayOptions replay;
};

/// Parses the arguments `args` (without the program name). Throws
/// boost::program_options::error for an unknown or malformed option and
/// std::invalid_argument naming the option for a bad value.
OfflineToolOptions ParseOfflineToolOptions(
    const std::vector<std::string>& args);

/// Runs the offline re-arbitration tool (hbf-arbiter-offline) with the
/// command-line arguments `args` (without the program name). Writes the
/// decisions to --output (default stdout), the summary and errors to `err`.
/// Returns the exit code: 0 done, 1 --compare found a differing step, 2 bad
/// input or arguments (with --key-file: also a log not one event of which
/// verifies), 3 (kExitEventsRefused) done, but --key-file refused events of
/// the log, which were left out.
int RunOfflineTool(const std::vector<std::string>& args, std::ostream& err);

}  // namespace hbf
