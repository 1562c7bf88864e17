#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "arbiter/strategy_config.h"
#include "common/key_file.h"

namespace hbf {

/// What hbf-arbiter-offline replays and how: its command line, parsed
/// (arbiter/offline_options.h), checked against the input here.
struct OfflineReplayOptions {
  std::string input;     // proposals CSV or LCM log
  std::string output;    // decisions CSV; "" or "-" = the `out` stream
  std::string strategy;  // --strategy: a preset name, "" = not given
  /// The stage keys given (center, score, alpha, percentile, select, radius,
  /// dcr_delta), in the order given, as SetStrategyKey takes them.
  std::vector<std::pair<std::string, std::string>> strategy_keys;
  std::vector<double> action_min, action_max;  // empty = not given
  int members = 0;                             // 0 = not given
  std::optional<int64_t> run_id;               // log mode: the run to replay
  bool compare = false;          // log mode: check against HBF_ACTION
  bool online_presence = false;  // log mode: drop what the arbiter missed
  /// Log mode: the run key; every event must authenticate with it
  /// (LogAuth, arbiter/lcm_log_events.h), the others are left out.
  std::optional<RunKey> key;
};

/// ReplayLcmLog()'s return value when it replayed the log but left out
/// events that did not authenticate with the key.
inline constexpr int kExitEventsRefused = 3;

/// The strategy of a replay. Precedence, lowest first: `logged` (log mode:
/// the announced run's configuration, every arbiter.* key; null in CSV
/// mode), replaced as a whole by the preset `options.strategy` when given,
/// then each stage key of `options.strategy_keys` on top. With neither
/// `logged` nor a preset, the keys start from StrategyConfig's defaults.
/// Throws std::invalid_argument when there is no strategy at all, a name or
/// key is unknown, or the result is not a valid composition.
StrategyConfig ResolveReplayStrategy(const OfflineReplayOptions& options,
                                     const StrategyConfig* logged);

/// CSV mode: replays the proposals CSV `options.input`
/// (arbiter/proposal_csv_reader.h) through the resolved strategy with the
/// bounds `options.action_min/max` (required) and writes every decision
/// (arbiter/decision_csv_writer.h), actions as doubles. Writes the summary
/// to `err`. Returns 0; throws on bad input.
int ReplayProposalCsv(const OfflineReplayOptions& options, std::ostream& out,
                      std::ostream& err);

/// Log mode: re-arbitrates the run announced in the LCM log
/// `options.input` (the first HBF_RUN, or that of `options.run_id`). The
/// announcement is checked and its effective configuration read as the
/// online arbiter reads it (ReadAnnouncement), and the strategy built as it
/// builds it (MakeRunStrategy): the logged arbiter.* keys and bounds, unless
/// the options override them (ResolveReplayStrategy). Proposals are
/// admitted per step through ProposalSlots, the online arbiter's rules,
/// plus the offline ones (docs/strategies.md, "Offline mode"). Writes the
/// decisions, actions as float32; with `options.compare` checks each
/// against the logged HBF_ACTION bit for bit. With `options.key`, only the
/// events that authenticate are read (as LcmBus reads received messages),
/// and the summary counts the refused ones; without a key, a log whose
/// events carry trailers is read as it is and the summary says that
/// nothing was verified. Returns 0; 1 when `compare` found a differing
/// step; else kExitEventsRefused when the key refused events. Throws on bad
/// input, and when not one event verifies with the key.
int ReplayLcmLog(const OfflineReplayOptions& options, std::ostream& out,
                 std::ostream& err);

struct LogAuth;

/// Writes what `auth` found to `err` (DescribeLogAuth()): with a key the
/// authentication counts, without one a note when events carried trailers
/// that were not verified; nothing for a log without trailers read without
/// a key.
void PrintLogAuth(const LogAuth& auth, std::ostream& err);

}  // namespace hbf
