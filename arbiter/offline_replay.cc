#include "arbiter/offline_replay.h"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <boost/program_options.hpp>
#include <lcm/lcm-cpp.hpp>

#include "hbf/final_action_t.hpp"
#include "hbf/proposal_t.hpp"
#include "hbf/run_announce_t.hpp"

namespace hbf {
namespace {

constexpr int kMaxMembers = 64;
// A logged proposal for step s still counts while no message of the run for
// step s + kReorderWindow or later has been read.
constexpr int64_t kReorderWindow = 64;

const char kProposalPrefix[] = "HBF_PROPOSAL_";
const char kRunChannel[] = "HBF_RUN";
const char kActionChannel[] = "HBF_ACTION";

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool ParseInt(const std::string& text, int64_t* value) {
  const std::string t = Trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (errno == ERANGE || end != t.c_str() + t.size()) return false;
  *value = v;
  return true;
}

bool ParseDouble(const std::string& text, double* value) {
  const std::string t = Trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return false;
  *value = v;
  return true;
}

std::string FormatDouble(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

std::string FormatFloat(float x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(x));
  return buf;
}

bool SameBits(float a, float b) {
  uint32_t ua, ub;
  std::memcpy(&ua, &a, sizeof(ua));
  std::memcpy(&ub, &b, sizeof(ub));
  return ua == ub;
}

Eigen::VectorXd ParseBounds(const std::string& option, const std::string& text,
                            int action_dim) {
  std::vector<double> values;
  for (const std::string& f : SplitCsv(text)) {
    double v;
    if (!ParseDouble(f, &v) || !std::isfinite(v)) {
      throw std::invalid_argument("--" + option + ": '" + f +
                                  "' is not a finite number");
    }
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != action_dim) {
    throw std::invalid_argument("--" + option + ": " +
                                std::to_string(values.size()) +
                                " values given, the action has " +
                                std::to_string(action_dim) + " dimensions");
  }
  return Eigen::Map<Eigen::VectorXd>(values.data(), action_dim);
}

// Writes the decisions as CSV: step,test,a0..,safe,active,ma_0..ma_{N-1}.
class DecisionCsvWriter {
 public:
  DecisionCsvWriter(const std::string& path, std::ostream& fallback, int n,
                    int k)
      : n_(n), k_(k) {
    if (path.empty() || path == "-") {
      out_ = &fallback;
    } else {
      file_.open(path);
      if (!file_) throw std::runtime_error(path + ": cannot open for writing");
      out_ = &file_;
    }
    *out_ << "step,test";
    for (int l = 0; l < k_; ++l) *out_ << ",a" << l;
    *out_ << ",safe,active";
    for (int i = 0; i < n_; ++i) *out_ << ",ma_" << i;
    *out_ << '\n';
  }

  // `as_float`: print the action as the float32 the online arbiter sends.
  void Write(int64_t step, const Decision& d, bool as_float) {
    std::string line = std::to_string(step) + (d.test ? ",1" : ",0");
    for (int l = 0; l < k_; ++l) {
      line += ',';
      line += as_float ? FormatFloat(static_cast<float>(d.action[l]))
                       : FormatDouble(d.action[l]);
    }
    line += d.safe ? ",1," : ",0,";
    for (size_t j = 0; j < d.active.size(); ++j) {
      if (j > 0) line += ' ';
      line += std::to_string(d.active[j]);
    }
    for (int i = 0; i < n_; ++i) {
      line += ',';
      line += FormatDouble(d.moving_average[i]);
    }
    *out_ << line << '\n';
  }

  void Finish() {
    out_->flush();
    if (!*out_) throw std::runtime_error("writing the output failed");
  }

 private:
  int n_, k_;
  std::ofstream file_;
  std::ostream* out_;
};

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

// ---------------------------------------------------------------- LCM log

// Calls `visit` for every event of the log at `path` in order; stops early
// when it returns false. Throws std::runtime_error when the file cannot be
// read or does not consist of whole events (a truncated or corrupt log).
void ForEachLogEvent(const std::string& path,
                     const std::function<bool(const lcm::LogEvent&)>& visit) {
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr) throw std::runtime_error(path + ": cannot open");
  std::fseek(probe, 0, SEEK_END);
  const long file_size = std::ftell(probe);
  std::fclose(probe);

  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": not a readable LCM log");
  // An event on disk: sync word, event number, timestamp, two lengths, the
  // channel and the payload.
  long consumed = 0;
  int64_t index = 0;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    consumed += 4 + 8 + 8 + 4 + 4 + static_cast<long>(event->channel.size()) +
                event->datalen;
    ++index;
    if (!visit(*event)) return;
  }
  if (consumed != file_size) {
    throw std::runtime_error(
        path + ": truncated or corrupt LCM log: " + std::to_string(index) +
        " whole events end at byte " + std::to_string(consumed) + " of " +
        std::to_string(file_size));
  }
}

template <typename Message>
void DecodeOrThrow(const std::string& path, const lcm::LogEvent& event,
                   Message* msg) {
  if (msg->decode(event.data, 0, event.datalen) < 0) {
    throw std::runtime_error(
        path + ": event " + std::to_string(event.eventnum) + " on " +
        event.channel + ": cannot decode as " + Message::getTypeName());
  }
}

bool IsProposalChannel(const std::string& channel) {
  return channel.compare(0, sizeof(kProposalPrefix) - 1, kProposalPrefix) == 0;
}

// What the first pass learns about the chosen run.
struct LogScan {
  run_announce_t run{};
  std::vector<int64_t> steps;           // decided steps, increasing
  std::vector<uint8_t> test;            // per step
  bool has_online = false;              // steps come from HBF_ACTION
  std::vector<float> online_action;     // steps × k
  std::vector<int8_t> online_received;  // steps × N
};

LogScan ScanLog(const std::string& path, std::optional<int64_t> run_id) {
  LogScan scan;
  bool found = false;
  ForEachLogEvent(path, [&](const lcm::LogEvent& e) {
    if (e.channel != kRunChannel) return true;
    run_announce_t msg{};
    DecodeOrThrow(path, e, &msg);
    if (run_id && msg.run_id != *run_id) return true;
    scan.run = msg;
    found = true;
    return false;
  });
  if (!found) {
    throw std::runtime_error(
        path + ": no HBF_RUN announcement" +
        (run_id ? " for run " + std::to_string(*run_id) : std::string()));
  }
  const run_announce_t& run = scan.run;
  if (run.num_members < 1 || run.num_members > kMaxMembers ||
      run.action_dim < 1 ||
      static_cast<int>(run.action_min.size()) != run.action_dim ||
      static_cast<int>(run.action_max.size()) != run.action_dim) {
    throw std::runtime_error(
        path + ": HBF_RUN of run " + std::to_string(run.run_id) +
        " has an unusable shape (members " + std::to_string(run.num_members) +
        ", action_dim " + std::to_string(run.action_dim) + ")");
  }
  const int n = run.num_members;
  const int k = run.action_dim;

  // Online actions by step (first one kept), and proposal steps as a
  // fallback for logs without HBF_ACTION.
  std::map<int64_t, size_t> action_index;
  std::vector<final_action_t> actions;
  std::map<int64_t, bool> proposal_steps;
  ForEachLogEvent(path, [&](const lcm::LogEvent& e) {
    if (e.channel == kActionChannel) {
      final_action_t msg{};
      DecodeOrThrow(path, e, &msg);
      if (msg.run_id != run.run_id || action_index.count(msg.step)) return true;
      action_index[msg.step] = actions.size();
      actions.push_back(std::move(msg));
    } else if (IsProposalChannel(e.channel)) {
      proposal_t msg{};
      DecodeOrThrow(path, e, &msg);
      if (msg.run_id == run.run_id && !proposal_steps.count(msg.step)) {
        proposal_steps[msg.step] = msg.test;
      }
    }
    return true;
  });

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

// Counters for logged messages that were not used.
struct LogIgnored {
  int64_t other_run = 0;
  int64_t undecided_step = 0;
  int64_t late = 0;
  int64_t duplicate = 0;
  int64_t bad_member = 0;
  int64_t offline_presence = 0;
};

// ------------------------------------------------------------ the tool

struct ToolOptions {
  std::string input;
  std::string format;
  std::string output;
  std::string strategy;
  std::vector<std::pair<std::string, std::string>> keys;
  std::string action_min, action_max;
  int members = 0;
  std::optional<int64_t> run_id;
  bool compare = false;
  bool online_presence = false;
};

StrategyConfig ResolveStrategy(const ToolOptions& o,
                               const std::string& announced) {
  StrategyConfig config;
  if (!o.strategy.empty()) {
    config = StrategyPreset(o.strategy);
  } else if (!announced.empty()) {
    try {
      config = StrategyPreset(announced);
    } catch (const std::invalid_argument&) {
      if (o.keys.empty()) {
        throw std::invalid_argument("the log announces strategy '" + announced +
                                    "', which is not a preset; give "
                                    "--strategy or the stage keys");
      }
    }
  } else if (o.keys.empty()) {
    throw std::invalid_argument(
        "no strategy: give --strategy NAME or stage keys (--center --score "
        "--alpha --percentile --select --radius --dcr-delta)");
  }
  for (const auto& [key, value] : o.keys) SetStrategyKey(key, value, &config);
  ValidateStrategyConfig(config);
  return config;
}

int ReplayCsv(const ToolOptions& o, std::ostream& err) {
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
  const Eigen::VectorXd lo = ParseBounds("action-min", o.action_min, k);
  const Eigen::VectorXd hi = ParseBounds("action-max", o.action_max, k);
  Strategy strategy(ResolveStrategy(o, ""), n, lo, hi);
  DecisionCsvWriter writer(o.output, std::cout, n, k);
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

int ReplayLog(const ToolOptions& o, std::ostream& err) {
  LogScan scan = ScanLog(o.input, o.run_id);
  const run_announce_t& run = scan.run;
  const int n = run.num_members;
  const int k = run.action_dim;
  if (o.members > 0 && o.members != n) {
    throw std::invalid_argument("--members " + std::to_string(o.members) +
                                " differs from the log's " + std::to_string(n));
  }
  if (o.compare && !scan.has_online) {
    throw std::runtime_error(o.input +
                             ": --compare needs HBF_ACTION messages "
                             "of run " +
                             std::to_string(run.run_id));
  }
  if (o.online_presence && !scan.has_online) {
    throw std::runtime_error(o.input +
                             ": --online-presence needs HBF_ACTION "
                             "messages of run " +
                             std::to_string(run.run_id));
  }
  Eigen::VectorXd lo =
      Eigen::Map<const Eigen::VectorXd>(run.action_min.data(), k);
  Eigen::VectorXd hi =
      Eigen::Map<const Eigen::VectorXd>(run.action_max.data(), k);
  if (!o.action_min.empty()) lo = ParseBounds("action-min", o.action_min, k);
  if (!o.action_max.empty()) hi = ParseBounds("action-max", o.action_max, k);
  Strategy strategy(ResolveStrategy(o, run.strategy), n, lo, hi);
  DecisionCsvWriter writer(o.output, std::cout, n, k);

  const std::vector<int64_t>& steps = scan.steps;
  std::map<size_t, RecordedStep> pending;  // by index into `steps`
  size_t next = 0;
  int64_t progress = INT64_MIN;
  ReplayTotals totals;
  LogIgnored ignored;
  int64_t matching = 0;
  int64_t first_mismatch = -1;
  std::string mismatch_detail;

  auto decide_next = [&]() {
    RecordedStep empty;
    auto it = pending.find(next);
    RecordedStep& step = it != pending.end() ? it->second : empty;
    if (it == pending.end()) {
      step.proposals = ActionMatrix::Zero(n, k);
      step.status.assign(n, ProposalStatus::kMissing);
    }
    if (o.online_presence) {
      for (int i = 0; i < n; ++i) {
        if (scan.online_received[next * n + i] == 0 &&
            step.status[i] != ProposalStatus::kMissing) {
          step.status[i] = ProposalStatus::kMissing;
          ++ignored.offline_presence;
        }
      }
    }
    const Decision& d =
        strategy.Decide(step.proposals, step.status, scan.test[next] != 0);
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
          detail << ' ' << FormatFloat(scan.online_action[next * k + l]);
        }
        detail << ", offline";
        for (int l = 0; l < k; ++l) {
          detail << ' ' << FormatFloat(static_cast<float>(d.action[l]));
        }
        mismatch_detail = detail.str();
      }
    }
    if (it != pending.end()) pending.erase(it);
    ++next;
  };

  ForEachLogEvent(o.input, [&](const lcm::LogEvent& e) {
    int64_t event_step;
    if (e.channel == kActionChannel) {
      final_action_t msg{};
      DecodeOrThrow(o.input, e, &msg);
      if (msg.run_id != run.run_id) return true;
      event_step = msg.step;
    } else if (IsProposalChannel(e.channel)) {
      proposal_t msg{};
      DecodeOrThrow(o.input, e, &msg);
      if (msg.run_id != run.run_id) {
        ++ignored.other_run;
        return true;
      }
      event_step = msg.step;
      const auto pos = std::lower_bound(steps.begin(), steps.end(), msg.step);
      if (pos == steps.end() || *pos != msg.step) {
        ++ignored.undecided_step;
      } else if (static_cast<size_t>(pos - steps.begin()) < next) {
        ++ignored.late;
      } else if (msg.member < 0 || msg.member >= n) {
        ++ignored.bad_member;
      } else {
        const size_t idx = pos - steps.begin();
        RecordedStep& step = pending[idx];
        if (step.status.empty()) {
          step.step = msg.step;
          step.proposals = ActionMatrix::Zero(n, k);
          step.status.assign(n, ProposalStatus::kMissing);
        }
        if (step.status[msg.member] != ProposalStatus::kMissing) {
          ++ignored.duplicate;
        } else if (msg.action_dim != k ||
                   static_cast<int>(msg.action.size()) != k) {
          step.status[msg.member] = ProposalStatus::kInvalid;
        } else {
          // Exactly what the online arbiter does: float32 widened to double.
          for (int l = 0; l < k; ++l) {
            step.proposals(msg.member, l) = static_cast<double>(msg.action[l]);
          }
          step.status[msg.member] = ProposalStatus::kUsable;
        }
      }
    } else {
      return true;
    }
    progress = std::max(progress, event_step);
    while (next < steps.size() && steps[next] <= progress - kReorderWindow) {
      decide_next();
    }
    return true;
  });
  while (next < steps.size()) decide_next();
  writer.Finish();

  err << "hbf-arbiter-offline: run " << run.run_id << ", "
      << DescribeStrategy(strategy.config()) << "; " << n << " members, " << k
      << " action dims; " << totals.steps << " steps decided (safe "
      << totals.safe << ", invalid proposals " << totals.invalid << ", missing "
      << totals.missing << ", clipped " << totals.clipped
      << "); proposals ignored: other run " << ignored.other_run
      << ", undecided step " << ignored.undecided_step << ", late "
      << ignored.late << ", duplicate " << ignored.duplicate << ", bad member "
      << ignored.bad_member << ", missing online " << ignored.offline_presence
      << "\n";
  if (o.compare) {
    err << "compare: " << matching << " of " << totals.steps
        << " steps match the online HBF_ACTION bit-for-bit (float32)\n";
    if (matching != totals.steps) {
      err << "compare: first differing step " << first_mismatch << ": "
          << mismatch_detail << "\n";
      return 1;
    }
  }
  return 0;
}

const char kUsage[] =
    "usage: hbf-arbiter-offline --input FILE [--format csv|lcmlog]\n"
    "         [--strategy NAME] [--center K] [--score K] [--alpha X]\n"
    "         [--percentile X] [--select K] [--radius X] [--dcr-delta X]\n"
    "         [--action-min A,B,..] [--action-max A,B,..] [--members N]\n"
    "         [--run-id ID] [--online-presence] [--compare] [--output FILE]\n"
    "Replays recorded proposals through an ensemble strategy and writes\n"
    "step,test,a0..,safe,active,ma_0.. per decided step (docs/strategies.md).\n"
    "Exit codes: 0 done, 1 --compare found a difference, 2 bad input.\n";

}  // namespace

// ------------------------------------------------------------ CSV reader

ProposalCsvReader::ProposalCsvReader(const std::string& path, int num_members)
    : path_(path), in_(path), num_members_(num_members) {
  if (!in_) throw std::runtime_error(path + ": cannot open");
  if (num_members < 1 || num_members > kMaxMembers) {
    throw std::runtime_error(path + ": ensemble size " +
                             std::to_string(num_members) +
                             " is outside 1 .. 64");
  }
  std::string header;
  while (std::getline(in_, header)) {
    ++line_;
    if (!header.empty() && header.back() == '\r') header.pop_back();
    if (!Trim(header).empty()) break;
    header.clear();
  }
  const std::vector<std::string> fields = SplitCsv(header);
  bool ok = fields.size() >= 4 && Trim(fields[0]) == "step" &&
            Trim(fields[1]) == "member" && Trim(fields[2]) == "test";
  for (size_t i = 3; ok && i < fields.size(); ++i) {
    ok = Trim(fields[i]) == "a" + std::to_string(i - 3);
  }
  if (!ok) {
    Fail(line_,
         "header must be step,member,test,a0,a1,... (got '" + header + "')");
  }
  action_dim_ = static_cast<int>(fields.size()) - 3;
}

void ProposalCsvReader::Fail(int line, const std::string& what) const {
  throw std::runtime_error(path_ + ":" + std::to_string(line) + ": " + what);
}

bool ProposalCsvReader::ReadRow(Row* row) {
  std::string text;
  while (std::getline(in_, text)) {
    ++line_;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (Trim(text).empty()) continue;
    const std::vector<std::string> fields = SplitCsv(text);
    if (static_cast<int>(fields.size()) != 3 + action_dim_) {
      Fail(line_, "expected " + std::to_string(3 + action_dim_) +
                      " fields (step,member,test,a0..a" +
                      std::to_string(action_dim_ - 1) + "), got " +
                      std::to_string(fields.size()));
    }
    int64_t step, member, test;
    if (!ParseInt(fields[0], &step)) {
      Fail(line_, "step '" + fields[0] + "' is not an integer");
    }
    if (!ParseInt(fields[1], &member)) {
      Fail(line_, "member '" + fields[1] + "' is not an integer");
    }
    if (member < 0 || member >= num_members_) {
      Fail(line_, "member " + std::to_string(member) + " is outside 0 .. " +
                      std::to_string(num_members_ - 1));
    }
    if (!ParseInt(fields[2], &test) || (test != 0 && test != 1)) {
      Fail(line_, "test '" + fields[2] + "' is not 0 or 1");
    }
    row->step = step;
    row->member = static_cast<int>(member);
    row->test = test == 1;
    row->line = line_;
    row->action.resize(action_dim_);
    for (int l = 0; l < action_dim_; ++l) {
      if (!ParseDouble(fields[3 + l], &row->action[l])) {
        Fail(line_, "a" + std::to_string(l) + " '" + fields[3 + l] +
                        "' is not a number");
      }
    }
    return true;
  }
  if (in_.bad()) Fail(line_, "read error");
  return false;
}

bool ProposalCsvReader::Next(RecordedStep* step) {
  if (!has_pending_) {
    if (!ReadRow(&pending_)) return false;
    has_pending_ = true;
  }
  const Row first = pending_;
  if (has_previous_step_ && first.step <= previous_step_) {
    Fail(first.line, "steps are not in increasing order (step " +
                         std::to_string(first.step) + " after step " +
                         std::to_string(previous_step_) + ")");
  }
  step->step = first.step;
  step->test = first.test;
  step->proposals.setZero(num_members_, action_dim_);
  step->status.assign(num_members_, ProposalStatus::kMissing);
  Row row = first;
  while (true) {
    if (row.test != first.test) {
      Fail(row.line, "test flag differs from the step's first row (line " +
                         std::to_string(first.line) + ")");
    }
    if (step->status[row.member] != ProposalStatus::kMissing) {
      Fail(row.line, "member " + std::to_string(row.member) +
                         " appears twice in step " +
                         std::to_string(first.step));
    }
    for (int l = 0; l < action_dim_; ++l) {
      step->proposals(row.member, l) = row.action[l];
    }
    step->status[row.member] = ProposalStatus::kUsable;
    if (!ReadRow(&row)) {
      has_pending_ = false;
      break;
    }
    if (row.step != first.step) {
      pending_ = row;
      break;
    }
  }
  has_previous_step_ = true;
  previous_step_ = first.step;
  return true;
}

int CountCsvMembers(const std::string& path) {
  ProposalCsvReader reader(path, kMaxMembers);
  RecordedStep step;
  int count = 0;
  while (reader.Next(&step)) {
    for (int i = 0; i < kMaxMembers; ++i) {
      if (step.status[i] != ProposalStatus::kMissing)
        count = std::max(count, i + 1);
    }
  }
  if (count == 0) throw std::runtime_error(path + ": no proposal rows");
  return count;
}

int RunOfflineTool(const std::vector<std::string>& args, std::ostream& err) {
  namespace po = boost::program_options;
  ToolOptions o;
  std::string center, score, alpha, percentile, select, radius, dcr_delta;
  int64_t run_id = 0;
  po::options_description desc("options");
  desc.add_options()("help", "print this help")(
      "input", po::value(&o.input), "proposals: FILE.csv or an LCM log")(
      "format", po::value(&o.format),
      "csv or lcmlog (default: from the "
      "extension, .csv means csv)")("output", po::value(&o.output),
                                    "decisions CSV (default: stdout)")(
      "strategy", po::value(&o.strategy), "preset name, e.g. DC-ED-DC")(
      "center", po::value(&center), "none|mean|data_center|density")(
      "score", po::value(&score), "none|ed|density|dcr")(
      "alpha", po::value(&alpha), "moving-average rate in (0, 1]")(
      "percentile", po::value(&percentile), "kept fraction in (0, 1]")(
      "select", po::value(&select), "best|mean|data_center|density")(
      "radius", po::value(&radius), "density radius (normalised units)")(
      "dcr-delta", po::value(&dcr_delta), "DCR weight step")(
      "action-min", po::value(&o.action_min), "lower bounds, a0,a1,...")(
      "action-max", po::value(&o.action_max), "upper bounds, a0,a1,...")(
      "members", po::value(&o.members), "ensemble size N")(
      "run-id", po::value(&run_id),
      "log mode: the run to replay "
      "(default: the first announced)")(
      "online-presence", po::bool_switch(&o.online_presence),
      "log mode: drop proposals the online arbiter reported missing")(
      "compare", po::bool_switch(&o.compare),
      "log mode: compare with the online HBF_ACTION, exit 1 on a "
      "difference");
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(args).options(desc).run(), vm);
    po::notify(vm);
    if (vm.count("help")) {
      err << kUsage << desc;
      return 0;
    }
    if (o.input.empty()) throw std::invalid_argument("--input is required");
    if (vm.count("run-id")) o.run_id = run_id;
    if (vm.count("members") && (o.members < 1 || o.members > kMaxMembers)) {
      throw std::invalid_argument("--members must lie in 1 .. 64");
    }
    const std::pair<const char*, const std::string*> keys[] = {
        {"center", &center},         {"score", &score},   {"alpha", &alpha},
        {"percentile", &percentile}, {"select", &select}, {"radius", &radius},
        {"dcr_delta", &dcr_delta}};
    for (const auto& [key, value] : keys) {
      const std::string option =
          std::string(key) == "dcr_delta" ? "dcr-delta" : key;
      if (vm.count(option)) o.keys.emplace_back(key, *value);
    }
    if (o.format.empty()) {
      const bool csv = o.input.size() >= 4 &&
                       o.input.compare(o.input.size() - 4, 4, ".csv") == 0;
      o.format = csv ? "csv" : "lcmlog";
    }
    if (o.format == "csv") return ReplayCsv(o, err);
    if (o.format == "lcmlog") return ReplayLog(o, err);
    throw std::invalid_argument("--format '" + o.format +
                                "' is not one of csv, lcmlog");
  } catch (const po::error& e) {
    err << "hbf-arbiter-offline: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    err << "hbf-arbiter-offline: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace hbf
