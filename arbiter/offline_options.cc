#include "arbiter/offline_options.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <boost/program_options.hpp>

#include "arbiter/lcm_log_events.h"
#include "common/channels.h"
#include "common/key_file.h"

namespace hbf {
namespace {

namespace po = boost::program_options;

const char kUsage[] =
    "usage: hbf-arbiter-offline --input FILE [--format csv|lcmlog]\n"
    "         [--strategy NAME] [--center K] [--score K] [--alpha X]\n"
    "         [--percentile X] [--select K] [--radius X] [--dcr-delta X]\n"
    "         [--action-min A,B,..] [--action-max A,B,..] [--members N]\n"
    "         [--run-id ID] [--online-presence] [--compare] [--output FILE]\n"
    "         [--key-file FILE]\n"
    "       hbf-arbiter-offline --input FILE.lcmlog --count-channels\n"
    "         [--key-file FILE]\n"
    "Replays recorded proposals through an ensemble strategy and writes\n"
    "step,test,a0..,safe,active,ma_0.. per decided step (docs/strategies.md).\n"
    "With --key-file, only the log events that authenticate with the run key\n"
    "are read (docs/security.md).\n"
    "Exit codes: 0 done, 1 --compare found a difference, 2 bad input (or no\n"
    "event verifies with --key-file), 3 done, but --key-file refused events\n"
    "(left out, counted in the summary).\n";

// "A,B,.." as finite numbers ("" = not given). Local number parsing: a
// shared parser for hbf is planned and replaces this spot.
std::vector<double> ParseBounds(const std::string& option,
                                const std::string& text) {
  std::vector<double> values;
  if (text.empty()) return values;
  std::vector<std::string> fields;
  std::istringstream in(text);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (text.back() == ',') fields.emplace_back();
  for (const std::string& f : fields) {
    const size_t b = f.find_first_not_of(" \t");
    const std::string t = b == std::string::npos
                              ? ""
                              : f.substr(b, f.find_last_not_of(" \t") - b + 1);
    char* end = nullptr;
    const double v = t.empty() ? NAN : std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v)) {
      throw std::invalid_argument("--" + option + ": '" + f +
                                  "' is not a finite number");
    }
    values.push_back(v);
  }
  return values;
}

// The stage options, in the order of StrategyConfig, and their keys.
const char* const kStageOptions[] = {
    "center", "score", "alpha", "percentile", "select", "radius", "dcr-delta"};
const char* const kStageKeys[] = {"center", "score",  "alpha",    "percentile",
                                  "select", "radius", "dcr_delta"};
constexpr size_t kNumStageOptions = sizeof(kStageKeys) / sizeof(kStageKeys[0]);

// Where program_options stores the values before they are checked.
struct RawOptions {
  OfflineToolOptions parsed;
  std::string stage[kNumStageOptions];
  int64_t run_id = 0;
  std::string action_min, action_max;
};

po::options_description MakeOptions(RawOptions* raw) {
  OfflineToolOptions& o = raw->parsed;
  OfflineReplayOptions& r = o.replay;
  po::options_description desc("options");
  auto add = desc.add_options();
  add("help", "print this help");
  add("input", po::value(&r.input), "proposals: FILE.csv or an LCM log");
  add("format", po::value(&o.format),
      "csv or lcmlog (default: from the extension, .csv means csv)");
  add("output", po::value(&r.output), "decisions CSV (default: stdout)");
  add("strategy", po::value(&r.strategy),
      "preset name, e.g. DC-ED-DC (log mode: instead of the logged one)");
  const char* const help[kNumStageOptions] = {
      "none|mean|data_center|density",
      "none|ed|density|dcr",
      "moving-average rate in (0, 1]",
      "kept fraction in (0, 1]",
      "best|mean|data_center|density",
      "density radius (normalised units)",
      "DCR weight step"};
  for (size_t i = 0; i < kNumStageOptions; ++i) {
    add(kStageOptions[i], po::value(&raw->stage[i]), help[i]);
  }
  add("action-min", po::value(&raw->action_min), "lower bounds, a0,a1,...");
  add("action-max", po::value(&raw->action_max), "upper bounds, a0,a1,...");
  add("members", po::value(&r.members), "ensemble size N");
  add("run-id", po::value(&raw->run_id),
      "log mode: the run to replay (default: the first announced)");
  add("online-presence", po::bool_switch(&r.online_presence),
      "log mode: drop proposals the online arbiter reported missing");
  add("compare", po::bool_switch(&r.compare),
      "log mode: compare with the online HBF_ACTION, exit 1 on a "
      "difference");
  add("key-file", po::value(&o.key_file),
      "log mode: the run key (hbf-keygen); verify every event's MAC and "
      "sequence and leave out those that fail");
  add("count-channels", po::bool_switch(&o.count_channels),
      "log mode: print 'CHANNEL EVENTS' for every channel of the log (its "
      "whole events) and nothing else");
  return desc;
}

// Prints "CHANNEL EVENTS" per channel of the log at `path`, by name (with
// `key`: of the events that authenticate).
int CountLogChannels(const std::string& path, const RunKey* key,
                     std::ostream& out, std::ostream& err) {
  std::map<std::string, int64_t> counts;
  LogAuth auth;
  auth.key = key;
  const LogExtent extent = ForEachLogEvent(
      path,
      [&](const lcm::LogEvent& e) {
        counts[e.channel]++;
        return true;
      },
      &auth);
  RequireSomeVerified(path, auth);
  if (extent.cut()) {
    err << "hbf-arbiter-offline: warning: " << CutWarning(path, extent) << "\n";
  }
  for (const auto& [channel, events] : counts) {
    out << channel << ' ' << events << '\n';
  }
  err << "hbf-arbiter-offline: " << path << ": " << extent.events
      << " events on " << counts.size() << " channels\n";
  PrintLogAuth(auth, err);
  return auth.refused() > 0 ? kExitEventsRefused : 0;
}

std::string Usage() {
  RawOptions unused;
  std::ostringstream text;
  text << kUsage << MakeOptions(&unused);
  return text.str();
}

}  // namespace

OfflineToolOptions ParseOfflineToolOptions(
    const std::vector<std::string>& args) {
  RawOptions raw;
  const po::options_description desc = MakeOptions(&raw);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(desc).run(), vm);
  po::notify(vm);
  OfflineToolOptions o = raw.parsed;
  if (vm.count("help")) {
    o.help = true;
    return o;
  }
  OfflineReplayOptions& r = o.replay;
  if (r.input.empty()) throw std::invalid_argument("--input is required");
  if (vm.count("run-id")) r.run_id = raw.run_id;
  if (vm.count("members") && (r.members < 1 || r.members > kMaxMembers)) {
    throw std::invalid_argument("--members must lie in 1 .. 64");
  }
  for (size_t i = 0; i < kNumStageOptions; ++i) {
    if (vm.count(kStageOptions[i])) {
      r.strategy_keys.emplace_back(kStageKeys[i], raw.stage[i]);
    }
  }
  r.action_min = ParseBounds("action-min", raw.action_min);
  r.action_max = ParseBounds("action-max", raw.action_max);
  if (o.format.empty()) {
    const bool csv = r.input.size() >= 4 &&
                     r.input.compare(r.input.size() - 4, 4, ".csv") == 0;
    o.format = csv ? "csv" : "lcmlog";
  }
  if (o.format != "csv" && o.format != "lcmlog") {
    throw std::invalid_argument("--format '" + o.format +
                                "' is not one of csv, lcmlog");
  }
  if (vm.count("key-file")) {
    if (o.format != "lcmlog") {
      throw std::invalid_argument(
          "--key-file verifies an LCM log; a proposals CSV carries no "
          "authentication");
    }
    o.replay.key = ReadKeyFile(o.key_file);
  }
  return o;
}

int RunOfflineTool(const std::vector<std::string>& args, std::ostream& err) {
  try {
    const OfflineToolOptions o = ParseOfflineToolOptions(args);
    if (o.help) {
      err << Usage();
      return 0;
    }
    if (o.count_channels) {
      if (o.format != "lcmlog") {
        throw std::invalid_argument(
            "--count-channels reads an LCM log, not "
            "a CSV file");
      }
      return CountLogChannels(o.replay.input,
                              o.replay.key ? &*o.replay.key : nullptr,
                              std::cout, err);
    }
    if (o.format == "csv") return ReplayProposalCsv(o.replay, std::cout, err);
    return ReplayLcmLog(o.replay, std::cout, err);
  } catch (const po::error& e) {
    err << "hbf-arbiter-offline: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    err << "hbf-arbiter-offline: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace hbf
