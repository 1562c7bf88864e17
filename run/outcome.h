#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "common/process_main.h"
#include "hbf/run_end_t.hpp"

namespace hbf {

/// How a run, or one process's part in it, ended: the one place where an
/// outcome turns into a run_end_t status, an exit code and the words of a
/// status file or summary.
struct Outcome {
  enum class Kind : int8_t {
    kCompleted = run_end_t::COMPLETED,
    kStopped = run_end_t::STOPPED,
    kFailed = run_end_t::FAILED,
  };

  Kind kind = Kind::kCompleted;
  // "completed", or for a completed run with incidents "completed, but ..."
  // (members lost for a while, ticks skipped): the words of its status.
  std::string reason = "completed";
  // Completed, but not done as asked: the learners still end normally on
  // the run end, but the sim exits kExitMembersLost (4).
  bool not_as_asked = false;

  static Outcome Completed() { return {Kind::kCompleted, "completed"}; }
  /// Completed, but with the incidents `why` ("members 3 were lost for 80
  /// steps (...); 66 ticks were skipped (...)"); `not_as_asked` makes the
  /// exit code 4.
  static Outcome CompletedBut(const std::string& why, bool not_as_asked) {
    return {Kind::kCompleted, "completed, but " + why, not_as_asked};
  }
  /// Completed without some members for part of the run; `why` says which
  /// and for how long (MemberAbsence::Describe()).
  static Outcome CompletedWithoutMembers(const std::string& why) {
    return CompletedBut(why, true);
  }
  /// Stopped by the signal `signal` (SIGINT, SIGTERM).
  static Outcome StoppedBySignal(int signal) {
    return {Kind::kStopped, "stopped by signal " + std::to_string(signal)};
  }
  static Outcome Failed(std::string why) {
    return {Kind::kFailed, std::move(why)};
  }

  bool completed() const { return kind == Kind::kCompleted; }
  /// Completed, but something happened that the status names.
  bool incidents() const { return completed() && reason != "completed"; }

  /// The status field of run_end_t.
  int8_t run_end_status() const { return static_cast<int8_t>(kind); }

  /// The process exit code (ExitCode).
  int exit_code() const {
    switch (kind) {
      case Kind::kCompleted:
        return not_as_asked ? kExitMembersLost : kExitOk;
      case Kind::kStopped:
        return kExitStopped;
      case Kind::kFailed:
        return kExitFailure;
    }
    return kExitFailure;
  }

  /// The line of a run folder's status file: "completed", "completed, but
  /// ...", "stopped: ...", "failed: ...".
  std::string status_line() const {
    switch (kind) {
      case Kind::kCompleted:
        return reason;
      case Kind::kStopped:
        return "stopped: " + reason;
      case Kind::kFailed:
        return "failed: " + reason;
    }
    return "failed: " + reason;
  }
};

}  // namespace hbf
