#include "monitor/monitor_state.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "common/channels.h"
#include "run/joined_run.h"

namespace hbf {
namespace {

// Weight of a new proposal latency in the smoothed one.
constexpr double kLatencySmoothing = 0.2;

std::string EndText(const run_end_t& msg) {
  std::string text = msg.status == run_end_t::COMPLETED ? "completed"
                     : msg.status == run_end_t::STOPPED ? "stopped"
                                                        : "failed";
  if (msg.reason.rfind(text, 0) == 0) return msg.reason;  // says it already
  if (!msg.reason.empty()) text += ": " + msg.reason;
  return text;
}

}  // namespace

bool MonitorState::Ours(int64_t run_id, int64_t now_us) {
  if (view_.phase == MonitorView::Phase::kWaiting || run_id != view_.run_id) {
    view_.ignored++;
    return false;
  }
  last_message_us_ = now_us;
  return true;
}

void MonitorState::Join(const run_announce_t& msg) {
  const JoinedRun run = ReadAnnouncement(msg);  // throws when inconsistent
  view_ = MonitorView{};
  view_.phase = MonitorView::Phase::kStarting;
  view_.run_id = msg.run_id;
  view_.env = msg.env;
  view_.strategy = msg.strategy;
  view_.num_members = run.num_members;
  view_.budget_steps = run.config.steps;
  members_.assign(static_cast<size_t>(run.num_members), Member{});
  for (int m = 0; m < run.num_members; ++m) {
    members_[static_cast<size_t>(m)].row.member = m;
  }
  arbiter_heard_us_ = 0;
  learning_decided_ = 0;
  learning_offset_ = 0;
  rate_samples_.clear();
}

void MonitorState::OnAnnounce(const run_announce_t& msg, int64_t now_us) {
  const bool free =
      view_.phase == MonitorView::Phase::kWaiting ||
      (view_.phase == MonitorView::Phase::kEnded &&
       msg.run_id != view_.run_id && msg.phase != run_announce_t::ENDING);
  if (free && (wanted_run_ == 0 || msg.run_id == wanted_run_)) {
    const int64_t ignored = view_.ignored;
    try {
      Join(msg);
    } catch (const std::exception& e) {
      view_.ignored = ignored + 1;
      view_.problem = "run " + std::to_string(msg.run_id) +
                      ": bad announcement, not followed: " + e.what();
      return;
    }
    view_.ignored = ignored;
  }
  if (!Ours(msg.run_id, now_us)) return;
  if (view_.phase == MonitorView::Phase::kStarting &&
      (msg.phase == run_announce_t::RUNNING ||
       msg.phase == run_announce_t::STOPPING)) {
    view_.phase = MonitorView::Phase::kRunning;
  }
  if (msg.phase == run_announce_t::STOPPING) view_.stopping = true;
  NoteLearningSteps(msg.steps_done, now_us);
}

MonitorState::Member* MonitorState::MemberOf(int member, int64_t run_id) {
  if (member < 0 || member >= static_cast<int>(members_.size())) {
    view_.ignored++;
    view_.problem = "run " + std::to_string(run_id) + ": a message of member " +
                    std::to_string(member) + ", outside 0.." +
                    std::to_string(members_.size() - 1);
    return nullptr;
  }
  return &members_[static_cast<size_t>(member)];
}

void MonitorState::NoteLearningSteps(int64_t reported, int64_t now_us) {
  learning_offset_ = std::max(learning_offset_, reported - learning_decided_);
  view_.learning_steps = learning_decided_ + learning_offset_;
  rate_samples_.emplace_back(now_us, view_.learning_steps);
  while (rate_samples_.size() > 2 &&
         rate_samples_[1].first <= now_us - kRateWindowUs) {
    rate_samples_.pop_front();
  }
}

void MonitorState::OnAction(const final_action_t& msg, int64_t now_us) {
  if (!Ours(msg.run_id, now_us)) return;
  const size_t n = members_.size();
  if (msg.num_members != static_cast<int>(n) || msg.received.size() != n ||
      msg.moving_average.size() != n ||
      msg.active.size() != static_cast<size_t>(msg.num_active)) {
    view_.ignored++;
    view_.problem = "HBF_ACTION of step " + std::to_string(msg.step) +
                    ": widths do not match the run's " + std::to_string(n) +
                    " members";
    return;
  }
  if (msg.step <= view_.last_step) return;  // a repeated decision
  if (view_.phase == MonitorView::Phase::kStarting) {
    view_.phase = MonitorView::Phase::kRunning;
  }
  view_.last_step = msg.step;
  if (!msg.test) learning_decided_++;
  for (size_t m = 0; m < n; ++m) {
    MemberRow& row = members_[m].row;
    if (std::isfinite(msg.moving_average[m])) {
      row.score = msg.moving_average[m];
    } else {
      row.score.reset();
    }
    row.active_now = false;
    if (msg.received[m] == final_action_t::MISSING) row.missing++;
    if (msg.received[m] == final_action_t::INVALID) row.invalid++;
  }
  for (int id : msg.active) {
    if (id < 0 || id >= static_cast<int>(n)) continue;
    Member& member = members_[static_cast<size_t>(id)];
    member.row.active_now = true;
    if (!msg.test) member.active_learning++;
  }
  NoteLearningSteps(0, now_us);
}

void MonitorState::OnProposal(const proposal_t& msg, int64_t now_us) {
  if (!Ours(msg.run_id, now_us)) return;
  Member* member = MemberOf(msg.member, msg.run_id);
  if (member == nullptr || msg.compute_us < 0) return;
  const double us = msg.compute_us;
  MemberRow& row = member->row;
  row.latency_us = row.latency_us ? *row.latency_us + kLatencySmoothing *
                                                          (us - *row.latency_us)
                                  : us;
}

void MonitorState::OnReady(const ready_t& msg, int64_t now_us) {
  // Claims (role 3) and the arbiter's ready message name no member's
  // process: a refused duplicate claims but never says ready.
  if (msg.role != ready_t::ROLE_LEARNER || !Ours(msg.run_id, now_us)) return;
  Member* member = MemberOf(msg.member, msg.run_id);
  if (member == nullptr) return;
  member->processes.insert({msg.host, msg.pid});
}

void MonitorState::OnLearnerStatus(const learner_status_t& msg,
                                   int64_t now_us) {
  if (!Ours(msg.run_id, now_us)) return;
  Member* member = MemberOf(msg.member, msg.run_id);
  if (member == nullptr) return;
  MemberRow& row = member->row;
  row.heard = true;
  row.state = msg.state;
  member->last_heard_us = now_us;
  row.replay_size = msg.replay_size;
  row.nonfinite = msg.nonfinite;
  if (msg.transitions > 0) {
    row.updates_per_step =
        static_cast<double>(msg.updates) / static_cast<double>(msg.transitions);
  }
  // Diverged: it saw a non-finite value and stores transitions without
  // training on them any more (DdpgAgent stops training then).
  if (msg.nonfinite > 0 && member->last_transitions >= 0 &&
      msg.transitions > member->last_transitions &&
      msg.updates == member->last_updates) {
    row.diverged = true;
  }
  member->last_updates = msg.updates;
  member->last_transitions = msg.transitions;
}

void MonitorState::OnArbiterStatus(const arbiter_status_t& msg,
                                   int64_t now_us) {
  if (!Ours(msg.run_id, now_us)) return;
  view_.arbiter_heard = true;
  arbiter_heard_us_ = now_us;
  view_.arbiter_decided = msg.steps_decided;
  view_.arbiter_missing = msg.missing;
  view_.arbiter_invalid = msg.invalid;
  view_.arbiter_safe = msg.safe_actions;
  const size_t n = std::min(members_.size(), msg.live.size());
  for (size_t m = 0; m < n; ++m) members_[m].row.waited = msg.live[m] != 0;
  const size_t k = std::min(members_.size(), msg.late.size());
  for (size_t m = 0; m < k; ++m) members_[m].row.late = msg.late[m];
}

void MonitorState::OnEpisode(const episode_result_t& msg, int64_t now_us) {
  if (!Ours(msg.run_id, now_us)) return;
  // The sim sends each result three times; they are equal.
  view_.episodes = std::max(view_.episodes, msg.episode + 1);
  if (msg.test && std::isfinite(msg.episode_return)) {
    view_.last_test_return = msg.episode_return;
  }
  NoteLearningSteps(msg.learning_steps, now_us);
}

void MonitorState::OnRunEnd(const run_end_t& msg, int64_t now_us) {
  if (!Ours(msg.run_id, now_us)) return;
  if (view_.phase == MonitorView::Phase::kEnded) return;  // a repeat
  view_.phase = MonitorView::Phase::kEnded;
  view_.end_text = EndText(msg);
  NoteLearningSteps(msg.learning_steps, now_us);
}

MonitorView MonitorState::View(int64_t now_us) const {
  MonitorView view = view_;
  if (last_message_us_ >= 0) {
    view.silent_s = (now_us - last_message_us_) * 1e-6;
  }
  view.arbiter_alive =
      view.arbiter_heard && now_us - arbiter_heard_us_ <= kAliveTimeoutUs;
  if (rate_samples_.size() >= 2 && view.phase == MonitorView::Phase::kRunning) {
    const auto& [t0, s0] = rate_samples_.front();
    const auto& [t1, s1] = rate_samples_.back();
    if (t1 - t0 >= 500000) {
      const double rate = (s1 - s0) / ((t1 - t0) * 1e-6);
      view.steps_per_s = rate;
      const int64_t left = view.budget_steps - view.learning_steps;
      if (rate > 0) view.eta_s = std::max<int64_t>(left, 0) / rate;
    }
  }
  const int64_t learning = learning_decided_;
  for (const Member& m : members_) {
    MemberRow row = m.row;
    row.alive = row.heard && now_us - m.last_heard_us <= kAliveTimeoutUs;
    row.processes = static_cast<int>(m.processes.size());
    if (learning > 0) {
      row.active_share = static_cast<double>(m.active_learning) /
                         static_cast<double>(learning);
    }
    view.members.push_back(row);
  }
  std::stable_sort(view.members.begin(), view.members.end(),
                   [](const MemberRow& a, const MemberRow& b) {
                     if (a.score.has_value() != b.score.has_value()) {
                       return a.score.has_value();
                     }
                     if (a.score && *a.score != *b.score) {
                       return *a.score > *b.score;
                     }
                     return a.member < b.member;
                   });
  return view;
}

}  // namespace hbf
