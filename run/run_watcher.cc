#include "run/run_watcher.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "common/channels.h"
#include "common/clock.h"
#include "common/files.h"
#include "common/signals.h"
#include "hbf/run_end_t.hpp"

namespace hbf {

RunWatcher::RunWatcher(LcmBus* bus, int64_t run_id)
    : bus_(bus), wanted_run_id_(run_id) {
  bus_->Subscribe<run_announce_t>(
      kRunChannel,
      [this](const run_announce_t& msg, const std::string&) {
        if (wanted_run_id_ != 0 && msg.run_id != wanted_run_id_) return;
        if (announce_ && msg.run_id != announce_->run_id) return;
        const bool ending = msg.phase == run_announce_t::ENDING;
        if (!announce_) {
          if (ending) {
            // Nothing to join; the run given by id will not come back.
            if (wanted_run_id_ != 0) ending_before_join_ = true;
            return;
          }
          announce_ = msg;
        }
        if (ending) run_ending_ = true;
        // Sticky: the run ends after this episode.
        if (msg.phase == run_announce_t::STOPPING) sim_stopping_ = true;
        Heard();
      },
      /*filter_run=*/false);
  if (wanted_run_id_ == 0) return;
  // The run may end before it was ever announced (a plant that never
  // joined): then there is nothing to wait for.
  bus_->Subscribe<run_end_t>(
      kRunEndChannel,
      [this](const run_end_t& msg, const std::string&) {
        if (msg.run_id == wanted_run_id_ && !announce_) {
          ended_before_start_ = msg.reason.empty() ? "no reason" : msg.reason;
        }
      },
      /*filter_run=*/false);
}

void RunWatcher::Heard() { last_heard_us_ = MonotonicMicros(); }

bool RunWatcher::StopNow(const std::string& who) {
  const StopSignals signals = ReadStopSignals();
  if (stop_rule_.StopNow(signals, sim_stopping_, polled_us_)) return true;
  if (signals.requested && sim_stopping_ && !said_following_) {
    said_following_ = true;
    std::fprintf(stderr,
                 "[%s] stop (signal %d): the sim ends the run at the end of "
                 "this episode, after a whole-run set; going on until then "
                 "(stop again to stop at once)\n",
                 who.c_str(), StopSignal());
  }
  return false;
}

Outcome RunWatcher::AfterTheRun(Outcome outcome) {
  if (!StopRequested() || !outcome.completed()) return outcome;
  Outcome stopped = Outcome::StoppedBySignal(StopSignal());
  stopped.reason += ", with the run";
  return stopped;
}

bool RunWatcher::WaitForRun(double timeout_s, const std::string& who) {
  std::fprintf(stderr, "[%s] waiting for a run on %s\n", who.c_str(),
               bus_->url().c_str());
  const int64_t deadline =
      timeout_s > 0 ? MonotonicMicros() + static_cast<int64_t>(timeout_s * 1e6)
                    : INT64_MAX;
  while (!announce_ && !StopRequested()) {
    bus_->HandleTimeout(100);
    if (!ended_before_start_.empty()) {
      throw std::runtime_error(
          "run " + std::to_string(wanted_run_id_) +
          " ended before it started: " + ended_before_start_);
    }
    if (ending_before_join_) {
      throw std::runtime_error("run " + std::to_string(wanted_run_id_) +
                               " is ending: nothing to join");
    }
    if (MonotonicMicros() > deadline) {
      throw std::runtime_error("no run announced within " +
                               FormatShort(timeout_s) + " s");
    }
  }
  return announce_.has_value();
}

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

ready_t MakeReady(int64_t run_id, int8_t role, int32_t member) {
  ready_t ready{};
  ready.utime = WallMicros();
  ready.run_id = run_id;
  ready.role = role;
  ready.member = member;
  ready.pid = static_cast<int32_t>(::getpid());
  ready.host = HostName();
  return ready;
}

}  // namespace hbf
