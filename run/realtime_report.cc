#include "run/realtime_report.h"

#include <algorithm>
#include <cstdio>

#include "common/check.h"

namespace hbf {

const char* ActionSourceName(ActionSource source) {
  switch (source) {
    case ActionSource::kFinal:
      return "final";
    case ActionSource::kHeld:
      return "held";
    case ActionSource::kSafe:
      return "safe";
  }
  return "?";
}

double AchievedUpdateShare(int64_t updates, int64_t owed) {
  return owed > 0 ? static_cast<double>(updates) / static_cast<double>(owed)
                  : 1.0;
}

int64_t OwedUpdates(int64_t transitions, int64_t observation_steps,
                    int64_t replay_steps, int64_t batch_size) {
  HBF_CHECK(batch_size > 0);
  const int64_t since_warmup =
      std::max<int64_t>(0, transitions - observation_steps + 1);
  return (since_warmup * replay_steps + batch_size - 1) / batch_size;
}

RealtimeReport::RealtimeReport(const std::string& folder, int num_members,
                               bool append)
    : n_(num_members), episode_start_(static_cast<size_t>(num_members)) {
  const CsvWriter::Mode mode =
      append ? CsvWriter::Mode::kAppend : CsvWriter::Mode::kTruncate;
  ticks_csv_ = std::make_unique<CsvWriter>(
      folder + "/ticks.csv",
      std::vector<std::string>{"step", "episode", "test", "tick_late_us",
                               "latency_us", "source", "published_us",
                               "monitor_ran", "wakeup_lead_us"},
      mode);
  episodes_csv_ = std::make_unique<CsvWriter>(
      folder + "/realtime.csv",
      std::vector<std::string>{
          "episode", "test", "ticks", "tick_late_p50_us", "tick_late_p99_us",
          "tick_late_max_us", "latency_p50_us", "latency_p99_us",
          "latency_max_us", "missed", "late_actions", "skipped_ticks",
          "late_proposals", "update_share_min", "update_share_mean"},
      mode);
}

void RealtimeReport::OnTick(const TickRecord& tick) {
  ticks_++;
  episode_lateness_.Add(tick.lateness_us);
  run_lateness_.Add(tick.lateness_us);
  if (tick.monitor_ran) after_monitor_ticks_++;
  if (tick.latency_us >= 0) {
    episode_latency_.Add(tick.latency_us);
    run_latency_.Add(tick.latency_us);
    (tick.monitor_ran ? after_monitor_latency_ : other_latency_)
        .Add(tick.latency_us);
    if (recent_latency_.size() < kRecentTicks) {
      recent_latency_.push_back(tick.latency_us);
    } else {
      recent_latency_[recent_next_] = tick.latency_us;
      recent_next_ = (recent_next_ + 1) % kRecentTicks;
    }
  } else {
    episode_missed_++;
    missed_++;
  }
  ticks_of_episode_.push_back(tick);
}

void RealtimeReport::EndEpisode(int64_t episode, bool test,
                                const std::vector<MemberTiming>& members,
                                int64_t skipped_ticks) {
  HBF_CHECK(static_cast<int>(members.size()) == n_);
  std::vector<std::vector<std::string>> rows;
  rows.reserve(ticks_of_episode_.size());
  for (const TickRecord& t : ticks_of_episode_) {
    rows.push_back({std::to_string(t.step), std::to_string(t.episode),
                    t.test ? "1" : "0", std::to_string(t.lateness_us),
                    std::to_string(t.latency_us), ActionSourceName(t.source),
                    std::to_string(t.published_us), t.monitor_ran ? "1" : "0",
                    std::to_string(t.wakeup_lead_us)});
  }
  ticks_csv_->WriteRows(rows);
  ticks_of_episode_.clear();
  int64_t late = 0;
  double share_min = n_ > 0 ? 1e300 : 1.0, share_sum = 0;
  for (int m = 0; m < n_; ++m) {
    const MemberTiming& now = members[static_cast<size_t>(m)];
    const MemberTiming& then = episode_start_[static_cast<size_t>(m)];
    late += now.late_proposals - then.late_proposals;
    const double share = AchievedUpdateShare(
        now.updates - then.updates, now.owed_updates - then.owed_updates);
    share_min = std::min(share_min, share);
    share_sum += share;
  }
  const LatencyRecord::Summary lateness = episode_lateness_.Summarize();
  const LatencyRecord::Summary latency = episode_latency_.Summarize();
  episodes_csv_->WriteRow(
      {std::to_string(episode), test ? "1" : "0",
       std::to_string(lateness.count), std::to_string(lateness.p50_us),
       std::to_string(lateness.p99_us), std::to_string(lateness.max_us),
       std::to_string(latency.p50_us), std::to_string(latency.p99_us),
       std::to_string(latency.max_us), std::to_string(episode_missed_),
       std::to_string(episode_late_actions_), std::to_string(skipped_ticks),
       std::to_string(late), FormatShort(share_min, 4),
       FormatShort(n_ > 0 ? share_sum / n_ : 1.0, 4)});
  episode_lateness_.Clear();
  episode_latency_.Clear();
  episode_missed_ = 0;
  episode_late_actions_ = 0;
  episode_start_ = members;
}

int64_t RealtimeReport::RecentLatencyP99() const {
  LatencyRecord recent;
  for (const int64_t us : recent_latency_) recent.Add(us);
  return recent.Quantile(0.99);
}

std::string RealtimeReport::Summary(const std::vector<MemberTiming>& members,
                                    int64_t skipped_ticks,
                                    int64_t late_actions) const {
  char text[512];
  std::string out;
  std::snprintf(text, sizeof(text),
                "[sim] real time: %lld ticks, %lld missed deadlines (%.3f%%), "
                "%lld late final actions, %lld ticks skipped\n",
                static_cast<long long>(ticks_), static_cast<long long>(missed_),
                ticks_ > 0 ? 100.0 * missed_ / ticks_ : 0.0,
                static_cast<long long>(late_actions),
                static_cast<long long>(skipped_ticks));
  out += text;
  out += "[sim] tick lateness: " + DescribeLatency(run_lateness_.Summarize()) +
         "\n";
  out += "[sim] observation-to-action latency: " +
         DescribeLatency(run_latency_.Summarize()) + "\n";
  if (after_monitor_ticks_ > 0) {
    // docs/real-time.md, "The machine's memory monitor".
    std::snprintf(text, sizeof(text),
                  "[sim] the %lld ticks right after the machine's memory "
                  "monitor ran: ",
                  static_cast<long long>(after_monitor_ticks_));
    out += text + DescribeLatency(after_monitor_latency_.Summarize()) +
           "; the other ticks: " + DescribeLatency(other_latency_.Summarize()) +
           "\n";
  }
  std::string late = "[sim] late proposals per member:";
  std::string share =
      "[sim] achieved share of the configured updates per "
      "member:";
  double share_min = 1;
  for (const MemberTiming& m : members) {
    late += " " + std::to_string(m.late_proposals);
    const double s = AchievedUpdateShare(m.updates, m.owed_updates);
    share_min = std::min(share_min, s);
    std::snprintf(text, sizeof(text), " %.0f%%", 100 * s);
    share += text;
  }
  out += late + "\n" + share + "\n";
  if (share_min < 0.95) {
    std::snprintf(text, sizeof(text),
                  "[sim] the machine could not keep up with training: a "
                  "member achieved only %.0f%% of its configured updates "
                  "(docs/real-time.md, \"An overloaded machine\")\n",
                  100 * share_min);
    out += text;
  }
  return out;
}

}  // namespace hbf
