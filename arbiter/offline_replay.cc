#include "arbiter/offline_replay.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Eigen/Core>

#include "arbiter/decision_csv_writer.h"
#include "arbiter/lcm_log_events.h"
#include "arbiter/proposal_csv_reader.h"
#include "arbiter/strategy.h"
#include "common/channels.h"
#include "hbf/final_action_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "run/joined_run.h"
#include "run/proposal_slots.h"

namespace hbf {
namespace {

// A logged proposal for step s still counts while no message of the run for
// step s + kReorderWindow or later has been read.
constexpr int64_t kReorderWindow = 64;

// Bounds given on the command line, checked against the action width.
Eigen::VectorXd Bounds(const std::string& option,
                       const std::vector<double>& values, int action_dim) {
  if (static_cast<int>(values.size()) != action_dim) {
    throw std::invalid_argument("--" + option + ": " +
                                std::to_string(values.size()) +
                                " values given, the action has " +
                                std::to_string(action_dim) + " dimensions");
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), action_dim);
}

bool SameBits(float a, float b) {
  return std::memcmp(&a, &b, sizeof(float)) == 0;
}

// Totals over a replay, for the summary line.
struct ReplayTotals {
  int64_t steps = 0;
  int64_t safe = 0;
  int64_t invalid = 0;
  int64_t missing = 0;
  int64_t clipped = 0;

  void Add(const Decision& d) {
    ++steps;
    safe += d.safe ? 1 : 0;
    invalid += d.num_invalid;
    missing += d.num_missing;
    clipped += d.num_clipped;
  }
};

// What the first passes over a log learn about the chosen run.
struct LogScan {
  JoinedRun run;
  std::vector<int64_t> steps;           // decided steps, increasing
  std::vector<uint8_t> test;            // per step
  bool has_online = false;              // steps come from HBF_ACTION
  std::vector<float> online_action;     // steps × k
  std::vector<int8_t> online_received;  // steps × N
};

// The announcement of the run to replay, read as the online arbiter reads
// it.
JoinedRun FindRun(const std::string& path, std::optional<int64_t> run_id,
                  const RunKey* key) {
  run_announce_t announce{};
  bool found = false;
  LogAuth auth;
  auth.key = key;
  const LogExtent extent = ForEachLogEvent(
      path,
      [&](const lcm::LogEvent& e) {
        if (e.channel != kRunChannel) return true;
        run_announce_t msg{};
        DecodeLogEvent(path, e, &msg);
        if (run_id && msg.run_id != *run_id) return true;
        announce = msg;
        found = true;
        return false;
      },
      &auth);
  if (!found) {
    RequireSomeVerified(path, auth);
    throw std::runtime_error(
        path + ": no " + (key != nullptr ? "authenticated " : "") +
        "HBF_RUN announcement" +
        (run_id ? " for run " + std::to_string(*run_id) : std::string()) +
        (extent.cut() ? " (" + CutWarning(path, extent) + ")" : "") +
        (key != nullptr ? " (" + DescribeLogAuth(auth) + ")" : ""));
  }
  const std::string which =
      path + ": HBF_RUN of run " + std::to_string(announce.run_id);
  if (announce.config_text.empty()) {
    throw std::runtime_error(which +
                             " carries no configuration (config_text is "
                             "empty); the replay needs the effective "
                             "configuration that hbf-sim announces");
  }
  try {
    return ReadAnnouncement(announce);
  } catch (const std::exception& e) {
    throw std::runtime_error(which + ": " + e.what());
  }
}

LogScan ScanLog(const std::string& path, std::optional<int64_t> run_id,
                const RunKey* key) {
  LogScan scan;
  scan.run = FindRun(path, run_id, key);
  const int64_t id = scan.run.announce.run_id;
  const int n = scan.run.num_members;
  const int k = scan.run.action_dim;

  // Online actions by step (first one kept), and proposal steps as a
  // fallback for logs without HBF_ACTION.
  std::map<int64_t, size_t> action_index;
  std::vector<final_action_t> actions;
  std::map<int64_t, bool> proposal_steps;
  LogAuth auth;
  auth.key = key;
  ForEachLogEvent(
      path,
      [&](const lcm::LogEvent& e) {
        if (e.channel == kActionChannel) {
          final_action_t msg{};
          DecodeLogEvent(path, e, &msg);
          if (msg.run_id != id || action_index.count(msg.step)) return true;
          action_index[msg.step] = actions.size();
          actions.push_back(std::move(msg));
        } else if (IsProposalChannel(e.channel)) {
          proposal_t msg{};
          DecodeLogEvent(path, e, &msg);
          if (msg.run_id == id && !proposal_steps.count(msg.step)) {
            proposal_steps[msg.step] = msg.test;
          }
        }
        return true;
      },
      &auth);

  if (!actions.empty()) {
    scan.has_online = true;
    for (const auto& [step, idx] : action_index) {
      const final_action_t& a = actions[idx];
      scan.steps.push_back(step);
      scan.test.push_back(a.test ? 1 : 0);
      for (int l = 0; l < k; ++l) {
        scan.online_action.push_back(
            l < static_cast<int>(a.action.size()) ? a.action[l] : NAN);
      }
      for (int i = 0; i < n; ++i) {
        scan.online_received.push_back(
            i < static_cast<int>(a.received.size()) ? a.received[i] : 0);
      }
    }
  } else {
    for (const auto& [step, test] : proposal_steps) {
      scan.steps.push_back(step);
      scan.test.push_back(test ? 1 : 0);
    }
  }
  return scan;
}

// Counters for logged proposals that were not used.
struct LogIgnored {
  int64_t other_run = 0;
  int64_t undecided_step = 0;
  int64_t late = 0;
  int64_t duplicate = 0;
  int64_t bad_member = 0;
  int64_t offline_presence = 0;
};

}  // namespace

StrategyConfig ResolveReplayStrategy(const OfflineReplayOptions& o,
                                     const StrategyConfig* logged) {
  StrategyConfig config;
  if (!o.strategy.empty()) {
    config = StrategyPreset(o.strategy);
  } else if (logged != nullptr) {
    config = *logged;
  } else if (o.strategy_keys.empty()) {
    throw std::invalid_argument(
        "no strategy: give --strategy NAME or stage keys (--center --score "
        "--alpha --percentile --select --radius --dcr-delta)");
  }
  for (const auto& [key, value] : o.strategy_keys) {
    SetStrategyKey(key, value, &config);
  }
  ValidateStrategyConfig(config);
  return config;
}

int ReplayProposalCsv(const OfflineReplayOptions& o, std::ostream& out,
                      std::ostream& err) {
  if (o.action_min.empty() || o.action_max.empty()) {
    throw std::invalid_argument(
        "CSV mode needs --action-min and --action-max (comma-separated, one "
        "value per action dimension)");
  }
  if (o.compare) {
    throw std::invalid_argument("--compare needs an LCM log (--format lcmlog)");
  }
  const int n = o.members > 0 ? o.members : CountCsvMembers(o.input);
  ProposalCsvReader reader(o.input, n);
  const int k = reader.action_dim();
  const Eigen::VectorXd lo = Bounds("action-min", o.action_min, k);
  const Eigen::VectorXd hi = Bounds("action-max", o.action_max, k);
  Strategy strategy(ResolveReplayStrategy(o, nullptr), n, lo, hi);
  DecisionCsvWriter writer(o.output, out, n, k);
  RecordedStep step;
  ReplayTotals totals;
  while (reader.Next(&step)) {
    const Decision& d = strategy.Decide(step.proposals, step.status, step.test);
    writer.Write(step.step, d, /*as_float=*/false);
    totals.Add(d);
  }
  writer.Finish();
  err << "hbf-arbiter-offline: " << DescribeStrategy(strategy.config()) << "; "
      << n << " members, " << k << " action dims; " << totals.steps
      << " steps decided (safe " << totals.safe << ", invalid proposals "
      << totals.invalid << ", missing " << totals.missing << ", clipped "
      << totals.clipped << ")\n";
  return 0;
}

int ReplayLcmLog(const OfflineReplayOptions& o, std::ostream& out,
                 std::ostream& err) {
  const RunKey* key = o.key ? &*o.key : nullptr;
  const LogScan scan = ScanLog(o.input, o.run_id, key);
  const int64_t run_id = scan.run.announce.run_id;
  const int n = scan.run.num_members;
  const int k = scan.run.action_dim;
  if (o.members > 0 && o.members != n) {
    throw std::invalid_argument("--members " + std::to_string(o.members) +
                                " differs from the log's " + std::to_string(n));
  }
  if (o.compare && !scan.has_online) {
    throw std::runtime_error(o.input +
                             ": --compare needs HBF_ACTION messages "
                             "of run " +
                             std::to_string(run_id));
  }
  if (o.online_presence && !scan.has_online) {
    throw std::runtime_error(o.input +
                             ": --online-presence needs HBF_ACTION "
                             "messages of run " +
                             std::to_string(run_id));
  }
  // The run as logged, with what the options override: the same
  // construction as the online arbiter's.
  JoinedRun replayed = scan.run;
  if (!o.action_min.empty()) {
    replayed.action_min = Bounds("action-min", o.action_min, k);
  }
  if (!o.action_max.empty()) {
    replayed.action_max = Bounds("action-max", o.action_max, k);
  }
  replayed.config.strategy =
      ResolveReplayStrategy(o, &scan.run.config.strategy);
  const std::unique_ptr<Strategy> strategy = MakeRunStrategy(replayed);
  DecisionCsvWriter writer(o.output, out, n, k);

  const std::vector<int64_t>& steps = scan.steps;
  std::map<size_t, ProposalSlots> pending;  // by index into `steps`
  size_t next = 0;
  int64_t progress = INT64_MIN;
  ReplayTotals totals;
  LogIgnored ignored;
  int64_t matching = 0;
  int64_t first_mismatch = -1;
  std::string mismatch_detail;
  ActionMatrix proposals = ActionMatrix::Zero(n, k);
  std::vector<ProposalStatus> status(static_cast<size_t>(n));

  auto decide_next = [&]() {
    const bool test = scan.test[next] != 0;
    auto it = pending.find(next);
    if (it != pending.end()) {
      it->second.Fill(test, &proposals, &status);
    } else {
      proposals.setZero();
      status.assign(static_cast<size_t>(n), ProposalStatus::kMissing);
    }
    if (o.online_presence) {
      for (int i = 0; i < n; ++i) {
        if (scan.online_received[next * n + i] == 0 &&
            status[i] != ProposalStatus::kMissing) {
          status[i] = ProposalStatus::kMissing;
          proposals.row(i).setZero();
          ++ignored.offline_presence;
        }
      }
    }
    const Decision& d = strategy->Decide(proposals, status, test);
    writer.Write(steps[next], d, /*as_float=*/true);
    totals.Add(d);
    if (o.compare) {
      bool same = true;
      for (int l = 0; l < k; ++l) {
        if (!SameBits(static_cast<float>(d.action[l]),
                      scan.online_action[next * k + l])) {
          same = false;
        }
      }
      if (same) {
        ++matching;
      } else if (first_mismatch < 0) {
        first_mismatch = steps[next];
        std::ostringstream detail;
        detail << "online";
        for (int l = 0; l < k; ++l) {
          detail << ' ' << FormatFloat32(scan.online_action[next * k + l]);
        }
        detail << ", offline";
        for (int l = 0; l < k; ++l) {
          detail << ' ' << FormatFloat32(static_cast<float>(d.action[l]));
        }
        mismatch_detail = detail.str();
      }
    }
    if (it != pending.end()) pending.erase(it);
    ++next;
  };

  LogAuth auth;
  auth.key = key;
  const LogExtent extent = ForEachLogEvent(
      o.input,
      [&](const lcm::LogEvent& e) {
        int64_t event_step;
        if (e.channel == kActionChannel) {
          final_action_t msg{};
          DecodeLogEvent(o.input, e, &msg);
          if (msg.run_id != run_id) return true;
          event_step = msg.step;
        } else if (IsProposalChannel(e.channel)) {
          proposal_t msg{};
          DecodeLogEvent(o.input, e, &msg);
          if (msg.run_id != run_id) {
            ++ignored.other_run;
            return true;
          }
          event_step = msg.step;
          // The offline rules first (which step, in time, which member), then
          // the online arbiter's (ProposalSlots: duplicates, width, test flag).
          const auto pos =
              std::lower_bound(steps.begin(), steps.end(), msg.step);
          const size_t idx = static_cast<size_t>(pos - steps.begin());
          if (pos == steps.end() || *pos != msg.step) {
            ++ignored.undecided_step;
          } else if (idx < next) {
            ++ignored.late;
          } else if (msg.member < 0 || msg.member >= n) {
            ++ignored.bad_member;
          } else {
            auto slot = pending.find(idx);
            if (slot == pending.end()) {
              slot = pending.emplace(idx, ProposalSlots(n, k)).first;
            }
            if (!slot->second.Admit(msg.member, msg.test, msg.action)) {
              ++ignored.duplicate;
            }
          }
        } else {
          return true;
        }
        progress = std::max(progress, event_step);
        while (next < steps.size() &&
               steps[next] <= progress - kReorderWindow) {
          decide_next();
        }
        return true;
      },
      &auth);
  while (next < steps.size()) decide_next();
  writer.Finish();

  if (extent.cut()) {
    err << "hbf-arbiter-offline: warning: " << CutWarning(o.input, extent)
        << "\n";
  }
  err << "hbf-arbiter-offline: run " << run_id << ", "
      << DescribeStrategy(strategy->config()) << "; " << n << " members, " << k
      << " action dims; " << totals.steps << " steps decided (safe "
      << totals.safe << ", invalid proposals " << totals.invalid << ", missing "
      << totals.missing << ", clipped " << totals.clipped
      << "); proposals ignored: other run " << ignored.other_run
      << ", undecided step " << ignored.undecided_step << ", late "
      << ignored.late << ", duplicate " << ignored.duplicate << ", bad member "
      << ignored.bad_member << ", missing online " << ignored.offline_presence
      << "\n";
  PrintLogAuth(auth, err);
  if (o.compare) {
    err << "compare: " << matching << " of " << totals.steps
        << " steps match the online HBF_ACTION bit-for-bit (float32)\n";
    if (matching != totals.steps) {
      err << "compare: first differing step " << first_mismatch << ": "
          << mismatch_detail << "\n";
      return 1;
    }
  }
  return auth.refused() > 0 ? kExitEventsRefused : 0;
}

void PrintLogAuth(const LogAuth& auth, std::ostream& err) {
  const std::string text = DescribeLogAuth(auth);
  if (text.empty()) return;
  if (auth.key != nullptr) {
    err << "hbf-arbiter-offline: " << text;
    if (auth.refused() > 0) {
      err << " (refused events are left out, as the run's processes leave "
             "them out; exit code "
          << kExitEventsRefused << ")";
    }
    err << "\n";
  } else {
    err << "hbf-arbiter-offline: note: " << text
        << ": forged or replayed messages in the log would be read as the "
           "run's; give the run's key (--key-file FILE) to verify them\n";
  }
}

}  // namespace hbf
